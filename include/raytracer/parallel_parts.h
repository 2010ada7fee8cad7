#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace rt {

// How many parts to split n items of a scene's preparation into: one per processor (at most
// 8), and one for fewer than minPerPart items each, where a thread would cost more than it saves.
inline int preparationParts(size_t n, size_t minPerPart = 65536) {
    if (n < 2 * minPerPart) return 1;  // without asking the system (a file read) for a small scene
    const size_t processors = std::clamp<size_t>(std::thread::hardware_concurrency(), 1, 8);
    return static_cast<int>(std::clamp<size_t>(n / minPerPart, 1, processors));
}

// Calls work(part) for part 0..parts-1, each on a thread of its own but part 0, which runs on
// this one; returns when all are done, rethrowing the first exception. If a thread cannot be
// started, its part runs here.
template <typename Work>
void runParts(int parts, const Work& work) {
    std::vector<std::thread> threads;
    std::vector<std::exception_ptr> failures(static_cast<size_t>(parts));
    auto guarded = [&](int part) {
        try {
            work(part);
        } catch (...) {
            failures[static_cast<size_t>(part)] = std::current_exception();
        }
    };
    std::vector<int> here{0};
    for (int part = 1; part < parts; ++part) {
        try {
            threads.emplace_back(guarded, part);
        } catch (const std::system_error&) {
            here.push_back(part);
        }
    }
    for (const int part : here) guarded(part);
    for (auto& t : threads) t.join();
    for (const auto& failure : failures)
        if (failure) std::rethrow_exception(failure);
}

// The items of part p of n split into parts nearly equal runs: [begin, end).
inline size_t partBegin(size_t n, int parts, int part) {
    return n / static_cast<size_t>(parts) * static_cast<size_t>(part) +
           std::min(n % static_cast<size_t>(parts), static_cast<size_t>(part));
}

}  // namespace rt
