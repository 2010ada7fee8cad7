#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace rt {

// Points ordered along the Morton (Z-order) curve of a box: the bits of their cell's
// coordinates in a grid of 2^14 cells an axis, interleaved into one 42-bit key. Nearby points
// get nearby keys, and a key's leading bits name a cube of the box: a range of sorted keys
// that share them is the set of points in that cube (Lauterbach et al., "Fast BVH
// Construction on GPUs", 2009, build a hierarchy from that in linear time).
struct MortonKeys {
    static constexpr int kBitsPerAxis = 14;
    // A key above every point's (for what is to be sorted last), within the sort's 44 bits.
    static constexpr uint64_t kAfterAll = (uint64_t{1} << 44) - 1;
    // The key of p in the box from lo with scale[a] = 2^14 / its extent along axis a (0: one
    // cell); points outside are clamped to it.
    static uint64_t keyOf(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& scale);
};

// The indices 0..n-1 of keys (n < 2^32, each at most MortonKeys::kAfterAll) ordered by key,
// equal keys in index order: a stable least-significant-digit radix sort, 11 bits a pass
// (a table of 2048 counts stays in the first-level cache), a pass whose digit every key
// shares skipped, each pass's counting and scatter split over parts threads
// (parallel_parts.h). keys is sorted along with them.
std::vector<uint32_t> mortonOrder(std::vector<uint64_t>& keys, int parts);

}  // namespace rt
