#pragma once

#include <vector>

namespace rt {

// Empties v and gives its memory back, where a large build frees what it no longer needs.
// (`v = {}` does not: it assigns an empty initializer list, which keeps the capacity.)
template <typename T>
void releaseMemory(std::vector<T>& v) {
    std::vector<T>().swap(v);
}

}  // namespace rt
