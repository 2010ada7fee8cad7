// The plane grid's shape on scenes that used to make it quadratic: every disc covering every
// cell (a stack along the view axis, nearly concentric shells), all discs in one cell. What
// the group answers with it is checked against every sphere in group_test.cpp.
#include <gtest/gtest.h>

#include <deque>
#include <random>
#include <vector>

#include "raytracer/intersection_method.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/plane_grid.h"
#include "raytracer/sphere.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::red;

std::vector<FlatPrimitive> flat(const std::deque<Sphere>& spheres) {
    std::vector<FlatPrimitive> primitives;
    for (const Sphere& s : spheres)
        primitives.push_back({const_cast<Sphere*>(&s), &s, static_cast<uint32_t>(primitives.size())});
    return primitives;
}

size_t cellsOf(const PlaneGrid& grid) { return static_cast<size_t>(grid.nu) * static_cast<size_t>(grid.nv); }

size_t longestList(const PlaneGrid& grid) {
    size_t longest = 0;
    for (size_t c = 0; c < cellsOf(grid); ++c) longest = std::max<size_t>(longest, grid.cellStart[c + 1] - grid.cellStart[c]);
    return longest;
}

// The scene: 46,341 unit spheres along the axis of a camera of size 1. Every disc
// covers every cell; the first sphere hides all but the next in each, so each cell lists at
// most two (it was 46,341 each, 4.3e9 entries in all, past 32-bit counts).
TEST(PlaneGrid, StackedSpheresHideEachOther) {
    std::deque<Sphere> spheres;
    for (int k = 0; k < 46341; ++k) spheres.emplace_back(glm::dvec3(0, 0, -k), 1.0, &red);
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 1.0);
    const auto grid = buildPlaneGrid(flat(spheres), camera.context());
    EXPECT_TRUE(grid->leavesOutHidden);
    EXPECT_FALSE(grid->truncated);
    EXPECT_LE(longestList(*grid), 2u);
    EXPECT_EQ(grid->cellStart.back(), grid->cellDiscs.size());
    EXPECT_TRUE(grid->tree.empty());
}

// The same stack for a method that is not exact: nothing may be left out as hidden, so the
// lists fill up to their cap and end in the tree, and memory stays linear.
TEST(PlaneGrid, StackedSpheresForAnInexactMethodEndInTheTree) {
    std::deque<Sphere> spheres;
    for (int k = 0; k < 20000; ++k) spheres.emplace_back(glm::dvec3(0, 0, -k), 1.0, &red);
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 1.0);
    camera.setArithmetic(arithmeticOf(IntersectionMethod::FloatAlgebraic));
    const auto grid = buildPlaneGrid(flat(spheres), camera.context());
    EXPECT_FALSE(grid->leavesOutHidden);
    EXPECT_TRUE(grid->truncated);
    EXPECT_LE(longestList(*grid), 65u);  // 64 discs and the entry that leads to the tree
    EXPECT_LE(grid->cellDiscs.size(), 8 * spheres.size() + 6 * cellsOf(*grid));
    EXPECT_EQ(grid->treeDiscs.size(), spheres.size());
}

// Nearly concentric shells: every disc covers every cell, none hides the next everywhere.
TEST(PlaneGrid, ShellsStayWithinTheBudget) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
    std::deque<Sphere> spheres;
    const int n = 20000;
    for (int k = 0; k < n; ++k)
        spheres.emplace_back(glm::dvec3(jitter(rng), jitter(rng), jitter(rng)), 2.0 - double(k) / n, &red);
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 1.0);
    const auto grid = buildPlaneGrid(flat(spheres), camera.context());
    EXPECT_TRUE(grid->truncated);
    EXPECT_LE(longestList(*grid), 65u);
    EXPECT_LE(grid->cellDiscs.size(), 8 * spheres.size() + 6 * cellsOf(*grid));
    EXPECT_EQ(grid->treeDiscs.size(), spheres.size());
    EXPECT_EQ(grid->cellStart.back(), grid->cellDiscs.size());
}

// An ordinary scene keeps its lists whole: no tree, nothing sent elsewhere.
TEST(PlaneGrid, ScatteredSpheresKeepTheirListsWhole) {
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> coord(-10.0, 10.0);
    std::deque<Sphere> spheres;
    for (int k = 0; k < 5000; ++k) spheres.emplace_back(glm::dvec3(coord(rng), coord(rng), coord(rng)), 0.2, &red);
    OrthographicCamera camera({0, 0, 30}, {0, 0, -1}, {0, 1, 0}, 20.0);
    const auto grid = buildPlaneGrid(flat(spheres), camera.context());
    EXPECT_FALSE(grid->truncated);
    EXPECT_TRUE(grid->tree.empty());
    EXPECT_GE(cellsOf(*grid), 2 * spheres.size() - 100);  // about two cells per disc, as before
}

}  // namespace
}  // namespace rt
