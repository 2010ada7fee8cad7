// The plane grid's triangle kernel (triangle_in_plane.h) against each triangle's own code: the
// same hit, the same nearest triangle, ties on shared edges and between duplicates to the
// earlier one, for rays through vertices and along edges of decimal corners, under an axis
// camera and an oblique one, and for a triangle seen edge-on.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <memory>
#include <random>
#include <vector>

#include "raytracer/image_plane_grid.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/triangle.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::kNoTMin;
using test::number;

SceneNumber decimal(int64_t significand, int32_t exponent) {
    return SceneNumber(static_cast<double>(significand) * std::pow(10.0, exponent), ExactValue::fromDecimal(significand, exponent));
}

// An n x n grid of quads on [-1, 1]^2 (n divides 20), corners at multiples of 0.1 (decimals no double holds)
// with z from {0, 0.1, -0.1, 0.25}, each quad split along alternating diagonals; then the same
// triangles again (every hit ties with its duplicate).
std::deque<Triangle> gridMesh(int n, const Material* first, const Material* second) {
    // The triangles' vertices outlive them: kept for the whole test program.
    static std::deque<TriangleVertices> keptVertices;
    TriangleVertices* vertices = &keptVertices.emplace_back();
    std::mt19937 rng(5);
    const int64_t zs[] = {0, 1, -1, 25};
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const int64_t z = zs[rng() % 4];
            vertices->add(SceneVec3(decimal(-10 + 20 * i / n, -1), decimal(-10 + 20 * j / n, -1), decimal(z, z == 25 ? -2 : -1)));
        }
    std::deque<Triangle> triangles;
    auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
    for (const Material* material : {first, second})
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
                if ((i + j) % 2) {
                    triangles.emplace_back(*vertices, a, b, c, material);
                    triangles.emplace_back(*vertices, a, c, d, material);
                } else {
                    triangles.emplace_back(*vertices, a, b, d, material);
                    triangles.emplace_back(*vertices, b, c, d, material);
                }
            }
    return triangles;
}

FlatPrimitives flat(std::deque<Triangle>& triangles) {
    FlatPrimitives primitives;
    for (Triangle& t : triangles) {
        primitives.list.push_back({&t, static_cast<uint32_t>(primitives.list.size()), false});
        primitives.bounds.extend(t.boundingBox());
    }
    return primitives;
}

// Every ray of an n x n screen (samples i / n, so that they fall on the grid's corners and
// edges under the axis camera) against each triangle in turn; returns how many hit.
int expectGridAgreesWithEachTriangle(std::deque<Triangle>& triangles, const OrthographicCamera& camera, int n) {
    const FlatPrimitives primitives = flat(triangles);
    const ImagePlaneGrid grid(primitives, camera.context());
    EXPECT_FALSE(grid.grid().triangles.empty());
    int hits = 0;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const ScreenSample s{i, j, n};
            const Ray ray = camera.generateRay(s);
            Hit expected;
            for (Triangle& t : triangles) t.intersect(ray, expected, kNoTMin);
            Hit actual;
            EXPECT_TRUE(grid.accepts(ray, kNoTMin));
            const bool any = grid.intersect(ray, actual, kNoTMin);
            EXPECT_EQ(any, expected.hasHit()) << i << ", " << j;
            EXPECT_EQ(actual.getObject(), expected.getObject()) << i << ", " << j;
            if (any && actual.getObject() == expected.getObject()) {
                EXPECT_LE(std::fabs(actual.getT() - expected.getT()), actual.getTError() + expected.getTError());
            }
            hits += any;
        }
    return hits;
}

TEST(TriangleInPlane, AgreesWithEachTriangleThroughVerticesAndEdges) {
    std::deque<Triangle> triangles = gridMesh(10, &test::red, &test::green);
    // Size 2 about (0, 0): sample i / 20 starts at u = i / 10 - 1, on every corner's column.
    const OrthographicCamera camera(SceneVec3(number("0"), number("0"), number("10")),
                                    SceneVec3(number("0"), number("0"), number("-1")),
                                    SceneVec3(number("0"), number("1"), number("0")), number("2"));
    const int hits = expectGridAgreesWithEachTriangle(triangles, camera, 20);
    EXPECT_EQ(hits, 21 * 21);
}

TEST(TriangleInPlane, AgreesWithEachTriangleUnderAnObliqueCamera) {
    std::deque<Triangle> triangles = gridMesh(10, &test::red, &test::green);
    const OrthographicCamera camera(SceneVec3(number("1"), number("-2"), number("3")),
                                    SceneVec3(number("-0.5"), number("1"), number("-1.5")),
                                    SceneVec3(number("0"), number("0"), number("1")), number("3"));
    EXPECT_GT(expectGridAgreesWithEachTriangle(triangles, camera, 61), 500);
}

TEST(TriangleInPlane, ATriangleSeenEdgeOnIsLeftToItsOwnCode) {
    // In the plane y = 0.1, seen along -x: every ray is parallel to it and misses; the one
    // beside it is hit.
    std::deque<Triangle> triangles;
    triangles.emplace_back(SceneVec3(number("-1"), number("0.1"), number("-1")),
                           SceneVec3(number("1"), number("0.1"), number("-1")),
                           SceneVec3(number("0"), number("0.1"), number("1")), &test::red);
    triangles.emplace_back(SceneVec3(number("-0.3"), number("-1"), number("-1")),
                           SceneVec3(number("-0.3"), number("1"), number("-1")),
                           SceneVec3(number("-0.2"), number("0"), number("1")), &test::green);
    const OrthographicCamera camera(SceneVec3(number("5"), number("0"), number("0")),
                                    SceneVec3(number("-1"), number("0"), number("0")),
                                    SceneVec3(number("0"), number("0"), number("1")), number("3"));
    const FlatPrimitives primitives = flat(triangles);
    const ImagePlaneGrid grid(primitives, camera.context());
    ASSERT_EQ(grid.grid().triangles.size(), 2u);
    int infinite = 0;
    for (const TriangleInPlane& t : grid.grid().triangles) infinite += std::isinf(t.edgeError);
    EXPECT_EQ(infinite, 1);
    EXPECT_GT(expectGridAgreesWithEachTriangle(triangles, camera, 64), 100);
}

}  // namespace
}  // namespace rt
