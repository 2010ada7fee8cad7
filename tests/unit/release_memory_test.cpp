#include "raytracer/release_memory.h"

#include <vector>

#include <gtest/gtest.h>

namespace rt {
namespace {

TEST(ReleaseMemory, GivesTheCapacityBack) {
    std::vector<double> v(1000, 1.0);
    releaseMemory(v);
    EXPECT_TRUE(v.empty());
    EXPECT_EQ(v.capacity(), 0u);
    // What it replaces: assigning {} empties the vector but keeps its memory.
    std::vector<double> kept(1000, 1.0);
    kept = {};
    EXPECT_TRUE(kept.empty());
    EXPECT_GE(kept.capacity(), 1000u);
}

}  // namespace
}  // namespace rt
