// The triangle's double filter (triangle.cpp's edgeFunction bound): a ray exactly on a shared
// edge whose corners are decimals no double holds, where the rounded edge function comes out
// a hair off zero, is left to the exact test, which sees both triangles (closed edges).
#include <gtest/gtest.h>

#include "raytracer/orthographic_camera.h"
#include "raytracer/triangle.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::kNoTMin;
using test::number;

SceneVec3 vec(const char* x, const char* y, const char* z) { return SceneVec3(number(x), number(y), number(z)); }

TEST(TriangleFilter, RaysOnASharedDecimalEdgeHitBothTriangles) {
    // The edge from (0.1, 0.35) to (0.7, 0.95) lies on y = x + 0.25, through the dyadic
    // points (s, s + 0.25) where the camera's rays start; the z are decimals too.
    const OrthographicCamera camera(vec("0", "0", "10"), vec("0", "0", "-1"), vec("0", "1", "0"), number("2"));
    Triangle above(vec("0.1", "0.35", "0.3"), vec("0.7", "0.95", "0.7"), vec("0.1", "0.9", "0.1"), &test::red);
    Triangle below(vec("0.7", "0.95", "0.7"), vec("0.1", "0.35", "0.3"), vec("0.7", "0.4", "0.9"), &test::green);
    // Rays beside the edge, one side each, as a check that the rays are where they should be.
    int onEdge = 0;
    for (int64_t k = 1; k <= 4; ++k) {
        // s = k / 8: the sample (s + 1) / 2 * den across, (s + 1.25) / 2 * den up, den = 16.
        const int64_t x = k + 8, y = k + 10;
        Hit h1, h2;
        EXPECT_TRUE(above.intersect(camera.generateRay(ScreenSample{x, y, 16}), h1, kNoTMin)) << k;
        EXPECT_TRUE(below.intersect(camera.generateRay(ScreenSample{x, y, 16}), h2, kNoTMin)) << k;
        ++onEdge;
        const int64_t den = int64_t{1} << 40;
        const int64_t step = den / 16;
        Hit h3, h4;
        EXPECT_TRUE(above.intersect(camera.generateRay(ScreenSample{x * step, y * step + 1, den}), h3, kNoTMin));
        EXPECT_FALSE(below.intersect(camera.generateRay(ScreenSample{x * step, y * step + 1, den}), h4, kNoTMin));
    }
    EXPECT_EQ(onEdge, 4);
}

}  // namespace
}  // namespace rt
