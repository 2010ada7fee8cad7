// nearestFirstOrder: the order of a stable sort by depth, for few depths and for many (where it
// is a radix sort), with ties, zeros of both signs, negative depths and wide magnitudes.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "raytracer/nearest_first.h"

namespace rt {
namespace {

std::vector<uint32_t> stableOrder(const std::vector<double>& depths) {
    std::vector<uint32_t> order(depths.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return depths[a] < depths[b]; });
    return order;
}

TEST(NearestFirstOrder, IsTheOrderOfAStableSort) {
    std::mt19937_64 rng(6837);
    for (const size_t n : {size_t{0}, size_t{1}, size_t{7}, size_t{1000}, size_t{20000}, size_t{300000}}) {
        std::vector<double> depths(n);
        for (double& d : depths) {
            switch (rng() % 5) {
                case 0: d = static_cast<double>(rng() % 16) - 8; break;  // many ties
                case 1: d = rng() % 2 ? 0.0 : -0.0; break;
                case 2: d = std::ldexp(static_cast<double>(rng() % 1000) - 500, static_cast<int>(rng() % 200) - 100); break;
                default: d = (static_cast<double>(rng()) / 1.8e19 - 0.5) * 40; break;
            }
        }
        EXPECT_EQ(nearestFirstOrder(depths), stableOrder(depths)) << n;
    }
    // All keys alike in their high bits: the skipped passes must not reorder.
    std::vector<double> close(50000);
    for (size_t i = 0; i < close.size(); ++i) close[i] = 1.0 + static_cast<double>((i * 7919) % 1000) * 0x1p-52;
    EXPECT_EQ(nearestFirstOrder(close), stableOrder(close));
}

}  // namespace
}  // namespace rt
