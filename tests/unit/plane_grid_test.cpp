// The plane grid's shape on scenes that used to make it quadratic: every disc covering every
// cell (a stack along the view axis, nearly concentric shells), all discs in one cell. What
// the group answers with it is checked against every sphere in group_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
        primitives.push_back({const_cast<Sphere*>(&s), static_cast<uint32_t>(primitives.size()), true});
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

// Whether entry a comes before entry b in a list: nearer first, equal depths in depth-first
// order.
bool listedBefore(const std::vector<FlatPrimitive>& primitives, const PlaneGrid::Entry& a, const PlaneGrid::Entry& b) {
    if (a.tNear != b.tNear) return a.tNear < b.tNear;
    return primitives[a.primitive].order < primitives[b.primitive].order;
}

// Every list of a grid: strictly in list order (so no disc twice), each disc's bounding
// square over its cell, each disc in its centre's cell, and every disc listed.
void expectWholeListsInOrder(const PlaneGrid& grid, const std::vector<FlatPrimitive>& primitives) {
    ASSERT_FALSE(grid.truncated);
    const double cell = 1.0 / grid.invCell;
    std::vector<bool> inCentreCell(grid.discs.size(), false);
    for (int iv = 0; iv < grid.nv; ++iv)
        for (int iu = 0; iu < grid.nu; ++iu) {
            const size_t c = static_cast<size_t>(iv) * grid.nu + iu;
            for (uint64_t k = grid.cellStart[c]; k < grid.cellStart[c + 1]; ++k) {
                const PlaneGrid::Entry& e = grid.cellEntry(k);
                if (k > grid.cellStart[c]) {
                    EXPECT_TRUE(listedBefore(primitives, grid.cellEntry(k - 1), e)) << "cell " << c << " place " << k;
                }
                const double du = std::max({grid.u0 + iu * cell - e.u, e.u - (grid.u0 + (iu + 1) * cell), 0.0});
                const double dv = std::max({grid.v0 + iv * cell - e.v, e.v - (grid.v0 + (iv + 1) * cell), 0.0});
                // (Listed in the cells of its bounding square.)
                EXPECT_LE(std::max(du, dv), std::sqrt(e.reach2) * (1 + 1e-9) + 1e-12);
                size_t centre;
                if (grid.cellOf(e.u, e.v, centre) && centre == c) inCentreCell[grid.cellDiscs[k]] = true;
            }
        }
    for (size_t j = 0; j < grid.discs.size(); ++j) {
        size_t centre;
        if (grid.cellOf(grid.discs[j].u, grid.discs[j].v, centre)) {
            EXPECT_TRUE(inCentreCell[j]) << "disc " << j;
        }
    }
}

// Lists are filled in the order the discs are stored in and then sorted: each must still be
// nearest first with ties in depth-first order, for scenes large enough to be stored by cell,
// with many equal depths (layers of equal spheres), in depth-first order or not.
TEST(PlaneGrid, ListsAreNearestFirstWithTiesInDepthFirstOrder) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> coord(-10.0, 10.0);
    std::uniform_int_distribution<int> layer(0, 7);
    std::deque<Sphere> spheres;
    for (int k = 0; k < 20000; ++k)
        spheres.emplace_back(glm::dvec3(coord(rng), coord(rng), layer(rng)), 0.05 * (1 + layer(rng) % 3), &red);
    OrthographicCamera camera({0, 0, 30}, {0, 0, -1}, {0, 1, 0}, 20.0);
    camera.setArithmetic(arithmeticOf(IntersectionMethod::FloatAlgebraic));
    std::vector<FlatPrimitive> primitives = flat(spheres);
    {
        const auto grid = buildPlaneGrid(primitives, camera.context());
        expectWholeListsInOrder(*grid, primitives);
    }
    // Depth-first order backwards: ties now go to the later primitive.
    for (FlatPrimitive& p : primitives) p.order = static_cast<uint32_t>(primitives.size() - 1 - p.order);
    const auto grid = buildPlaneGrid(primitives, camera.context());
    expectWholeListsInOrder(*grid, primitives);
}

// A list cut at its cap keeps the nearest 64 in list order, whatever the order they were
// stored in: here 100 stacks of 100 equal spheres each, primitives in depth-first order
// backwards, so each cell over a stack lists the last 64 of its primitives, last first, and
// the entry that leads to the tree starts where they do.
TEST(PlaneGrid, ListsCutAtTheirCapKeepTheNearestInOrder) {
    std::deque<Sphere> spheres;
    for (int g = 0; g < 100; ++g)
        for (int k = 0; k < 100; ++k) spheres.emplace_back(glm::dvec3(2 * (g % 10) - 9, 2 * (g / 10) - 9, 0), 0.05, &red);
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 20.0);
    camera.setArithmetic(arithmeticOf(IntersectionMethod::FloatAlgebraic));
    std::vector<FlatPrimitive> primitives = flat(spheres);
    for (FlatPrimitive& p : primitives) p.order = static_cast<uint32_t>(primitives.size() - 1 - p.order);
    const auto grid = buildPlaneGrid(primitives, camera.context());
    ASSERT_TRUE(grid->truncated);
    size_t cut = 0;
    for (size_t c = 0; c < cellsOf(*grid); ++c) {
        const uint32_t begin = grid->cellStart[c], length = grid->cellStart[c + 1] - begin;
        if (length == 0) continue;
        ASSERT_EQ(length, 65u) << "cell " << c;
        ++cut;
        const uint32_t last = grid->cellEntry(begin).primitive;
        EXPECT_EQ(last % 100, 99u);
        for (uint32_t k = 0; k < 64; ++k) EXPECT_EQ(grid->cellEntry(begin + k).primitive, last - k) << "cell " << c;
        const PlaneGrid::Entry& next = grid->cellEntry(begin + 64);
        EXPECT_EQ(next.primitive, PlaneGrid::kContinueInTree);
        EXPECT_EQ(next.tNear, grid->cellEntry(begin).tNear);
    }
    EXPECT_GE(cut, 100u);
}
}  // namespace
}  // namespace rt
