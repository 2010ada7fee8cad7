#pragma once

#include <cstdint>
#include <vector>

namespace rt {

// The indices 0..n-1 of depths (n < 2^32, no NaN) ordered by depth, equal depths (0 and -0
// among them) in index order: what a stable sort gives, in linear time (a least-significant-
// digit radix sort on the depths' bits, 16 bits a pass, passes whose digit all keys share
// skipped), so a million discs are ordered in a few passes over them.
std::vector<uint32_t> nearestFirstOrder(const std::vector<double>& depths);

}  // namespace rt
