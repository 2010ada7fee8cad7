// Plane and Triangle (plane.h, triangle.h): where they are hit, closed edges and vertices, the
// earlier of two triangles on a shared edge, rays parallel to them, degenerate triangles, and
// their exact t agreeing with the double one.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "raytracer/group.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/plane.h"
#include "raytracer/triangle.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::kNoTMin;
using test::number;

SceneVec3 vec(const char* x, const char* y, const char* z) { return SceneVec3(number(x), number(y), number(z)); }

// A camera 10 above the xy plane looking down -z over [-1, 1]^2; screen sample (x, y) starts
// at (2x - 1, 2y - 1, 10), exactly.
OrthographicCamera downCamera() { return OrthographicCamera(vec("0", "0", "10"), vec("0", "0", "-1"), vec("0", "1", "0"), number("2")); }

Ray rayAt(const OrthographicCamera& camera, int64_t x, int64_t y, int64_t den) {
    return camera.generateRay(ScreenSample{x, y, den});
}

TEST(Plane, OffsetIsTheDistanceAlongTheNormalisedNormal) {
    // normal (0, 0, 2), offset 3: the plane z = 3, hit at t = 7 from z = 10.
    Plane plane(vec("0", "0", "2"), number("3"), &test::red);
    const OrthographicCamera camera = downCamera();
    Hit h;
    ASSERT_TRUE(plane.intersect(rayAt(camera, 1, 1, 2), h, kNoTMin));
    EXPECT_DOUBLE_EQ(h.getT(), 7.0);
    EXPECT_EQ(h.getObject(), &plane);
    const glm::dvec3 n = plane.normalAt(rayAt(camera, 1, 1, 2), h, kNoTMin);
    EXPECT_EQ(n, glm::dvec3(0, 0, 1));
}

TEST(Plane, BehindTheCameraCountsForTheOrthographicCamera) {
    Plane plane(vec("0", "0", "1"), number("12"), &test::red);  // z = 12, behind z = 10
    const OrthographicCamera camera = downCamera();
    Hit h;
    ASSERT_TRUE(plane.intersect(rayAt(camera, 1, 1, 2), h, kNoTMin));
    EXPECT_DOUBLE_EQ(h.getT(), -2.0);
    Hit clipped;
    EXPECT_FALSE(plane.intersect(rayAt(camera, 1, 1, 2), clipped, 0.0f));  // t >= 0 only
}

TEST(Plane, AParallelRayMissesEvenInThePlane) {
    Plane plane(vec("1", "0", "0"), number("0"), &test::red);  // x = 0: contains the ray at x = 0
    const OrthographicCamera camera = downCamera();
    Hit h;
    EXPECT_FALSE(plane.intersect(rayAt(camera, 1, 1, 2), h, kNoTMin));
    EXPECT_FALSE(plane.intersect(rayAt(camera, 1, 3, 4), h, kNoTMin));
}

TEST(Plane, ZeroNormalIsRefused) {
    EXPECT_THROW(Plane(vec("0", "0", "0"), number("1"), &test::red), std::invalid_argument);
}

TEST(Plane, ExactDepthEqualsTheComputedOneOnAnIrrationalNormal) {
    // normal (1, 1, 1), offset 1: x + y + z = sqrt(3); on the axis t = 10 - sqrt(3).
    Plane plane(vec("1", "1", "1"), number("1"), &test::red);
    const OrthographicCamera camera = downCamera();
    const ScreenSample s{1, 1, 2};
    Hit h;
    ASSERT_TRUE(plane.intersect(camera.generateRay(s), h, kNoTMin));
    EXPECT_NEAR(h.getT(), 10 - std::sqrt(3.0), 1e-14);
    const exact::ExactRay ray = camera.exactRay(s);
    const auto depth = plane.exactDepth(ray, kNoTMin);
    ASSERT_TRUE(depth);
    // 10 - sqrt(3) lies strictly between 8.267 and 8.268.
    EXPECT_GT(exact::compare(ray, *depth, exact::Rational(8267, 1000)), 0);
    EXPECT_LT(exact::compare(ray, *depth, exact::Rational(8268, 1000)), 0);
}

TEST(Triangle, HitInsideMissOutside) {
    Triangle t(vec("-1", "-1", "0"), vec("1", "-1", "0"), vec("0", "1", "0"), &test::red);
    const OrthographicCamera camera = downCamera();
    Hit h;
    ASSERT_TRUE(t.intersect(rayAt(camera, 1, 1, 2), h, kNoTMin));  // (0, 0)
    EXPECT_DOUBLE_EQ(h.getT(), 10.0);
    Hit miss;
    EXPECT_FALSE(t.intersect(rayAt(camera, 7, 7, 8), miss, kNoTMin));  // (0.75, 0.75)
}

TEST(Triangle, EdgesAndVerticesAreClosed) {
    Triangle t(vec("0", "0", "0"), vec("1", "0", "0"), vec("0", "1", "0"), &test::red);
    const OrthographicCamera camera = downCamera();
    // (0, 0) a vertex, (0.5, 0) on an edge, (0.5, 0.5) on the hypotenuse: all hits.
    for (const ScreenSample& s : {ScreenSample{1, 1, 2}, ScreenSample{3, 2, 4}, ScreenSample{3, 3, 4}}) {
        Hit h;
        EXPECT_TRUE(t.intersect(camera.generateRay(s), h, kNoTMin)) << s.xNumerator << "/" << s.denominator;
    }
    // Just outside the hypotenuse, by 2^-40 of the screen.
    Hit h;
    const int64_t den = int64_t{1} << 42;
    EXPECT_FALSE(t.intersect(camera.generateRay(ScreenSample{den / 4 * 3 + 1, den / 4 * 3, den}), h, kNoTMin));
}

TEST(Triangle, OnASharedEdgeTheEarlierOneIsSeen) {
    // Two triangles sharing the edge x = 0; rays exactly on it hit both at the same t.
    Triangle left(vec("0", "-1", "0"), vec("0", "1", "0"), vec("-1", "0", "0"), &test::red);
    Triangle right(vec("0", "1", "0"), vec("0", "-1", "0"), vec("1", "0", "0"), &test::green);
    const OrthographicCamera camera = downCamera();
    for (int order = 0; order < 2; ++order) {
        Group g(2);
        g.addObject(0, order == 0 ? static_cast<Object3D*>(&left) : &right);
        g.addObject(1, order == 0 ? static_cast<Object3D*>(&right) : &left);
        for (int64_t y = 1; y < 8; ++y) {
            Hit h;
            ASSERT_TRUE(g.intersect(rayAt(camera, 4, y, 8), h, kNoTMin));
            EXPECT_EQ(h.getObject(), order == 0 ? static_cast<const Object3D*>(&left) : &right);
        }
    }
}

TEST(Triangle, ParallelRaysAndDegenerateTrianglesMiss) {
    const OrthographicCamera camera = downCamera();
    Triangle edgeOn(vec("0", "-1", "-1"), vec("0", "1", "-1"), vec("0", "0", "1"), &test::red);  // in x = 0
    Hit h;
    EXPECT_FALSE(edgeOn.intersect(rayAt(camera, 1, 1, 2), h, kNoTMin));
    Triangle line(vec("-1", "0", "0"), vec("0", "0", "0"), vec("1", "0", "0"), &test::red);
    EXPECT_TRUE(line.degenerate());
    EXPECT_FALSE(line.intersect(rayAt(camera, 1, 1, 2), h, kNoTMin));
}

TEST(Triangle, NormalFollowsTheVertexOrder) {
    const OrthographicCamera camera = downCamera();
    Triangle ccw(vec("-1", "-1", "0"), vec("1", "-1", "0"), vec("0", "1", "0"), &test::red);
    Triangle cw(vec("-1", "-1", "0"), vec("0", "1", "0"), vec("1", "-1", "0"), &test::red);
    Hit h;
    const Ray r = rayAt(camera, 1, 1, 2);
    EXPECT_EQ(ccw.normalAt(r, h, kNoTMin), glm::dvec3(0, 0, 1));
    EXPECT_EQ(cw.normalAt(r, h, kNoTMin), glm::dvec3(0, 0, -1));
}

}  // namespace
}  // namespace rt
