// The BVH build's Morton order (morton_order.h): a stable sort by key in one or several parts,
// and keys that interleave the cells' bits.
#include "raytracer/morton_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace rt {
namespace {

void expectStableOrder(size_t n, uint64_t keyRange, int parts) {
    std::mt19937_64 rng(n * 31 + static_cast<uint64_t>(parts));
    std::uniform_int_distribution<uint64_t> key(0, keyRange);
    std::vector<uint64_t> keys(n);
    for (uint64_t& k : keys) k = key(rng);
    if (n > 10) keys[n / 2] = MortonKeys::kAfterAll;  // sorted last, as the BVH's unbounded ones
    std::vector<uint32_t> expected(n);
    std::iota(expected.begin(), expected.end(), 0u);
    std::stable_sort(expected.begin(), expected.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
    std::vector<uint64_t> sorted = keys;
    const std::vector<uint32_t> order = mortonOrder(sorted, parts);
    ASSERT_EQ(order, expected) << n << " keys, " << parts << " parts";
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], keys[order[i]]);
}

TEST(MortonOrder, IsAStableSortByKey) {
    for (int parts : {1, 2, 3})
        for (size_t n : {size_t{0}, size_t{1}, size_t{100}, size_t{5000}, size_t{70000}}) {
            expectStableOrder(n, MortonKeys::kAfterAll - 1, parts);
            expectStableOrder(n, 7, parts);  // mostly equal keys: ties in index order
        }
}

TEST(MortonOrder, KeysInterleaveTheCellBits) {
    const glm::dvec3 lo(0.0), scale(1.0);  // cell = coordinate
    EXPECT_EQ(MortonKeys::keyOf(glm::dvec3(0, 0, 0), lo, scale), 0u);
    EXPECT_EQ(MortonKeys::keyOf(glm::dvec3(1, 0, 0), lo, scale), 4u);  // x the highest of each triple
    EXPECT_EQ(MortonKeys::keyOf(glm::dvec3(0, 1, 0), lo, scale), 2u);
    EXPECT_EQ(MortonKeys::keyOf(glm::dvec3(0, 0, 1), lo, scale), 1u);
    EXPECT_EQ(MortonKeys::keyOf(glm::dvec3(3, 0, 0), lo, scale), 4u + 32u);
    // Clamped to the grid, NaN to its first cell; the largest key stays below kAfterAll.
    const uint64_t last = MortonKeys::keyOf(glm::dvec3(1e300, 1e300, 1e300), lo, scale);
    EXPECT_EQ(last, (uint64_t{1} << (3 * MortonKeys::kBitsPerAxis)) - 1);
    EXPECT_LT(last, MortonKeys::kAfterAll);
    EXPECT_EQ(MortonKeys::keyOf(glm::dvec3(-5, std::nan(""), 0), lo, scale), 0u);
}

}  // namespace
}  // namespace rt
