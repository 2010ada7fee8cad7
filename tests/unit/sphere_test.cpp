// Sphere::intersect: hits, misses and every boundary (tangent rays, origins inside, behind,
// negative t), each intersection method, and the exact method where floating point fails.
#include <gtest/gtest.h>

#include <gmpxx.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <glm/geometric.hpp>

#include "raytracer/intersection_method.h"
#include "raytracer/material.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/sphere.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::blue;
using test::kNoTMin;
using test::number;
using test::red;

TEST(Sphere, RayThroughTheCentreHitsTheNearSide) {
    Sphere sphere({0, 0, 0}, 1.0, &red);
    const Ray ray({0, 0, 5}, {0, 0, -1});
    Hit h;
    EXPECT_TRUE(sphere.intersect(ray, h, 0.0f));
    EXPECT_EQ(h.getT(), 4.0);
    EXPECT_EQ(h.getTError(), 0.0);
    EXPECT_EQ(h.getMaterial(), &red);
    EXPECT_EQ(h.getObject(), &sphere);
    EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(0, 0, 1));
}

TEST(Sphere, UnnormalisedDirectionScalesT) {
    Sphere sphere({0, 0, 0}, 1.0, &red);
    Hit h;
    EXPECT_TRUE(sphere.intersect(Ray({0, 0, 5}, {0, 0, -2}), h, 0.0f));
    EXPECT_EQ(h.getT(), 2.0);
    EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(0, 0, 1));
}

TEST(Sphere, RayPastTheSphereMisses) {
    Sphere sphere({0, 0, 0}, 1.0, &red);
    Hit h;
    EXPECT_FALSE(sphere.intersect(Ray({2, 0, 5}, {0, 0, -1}), h, 0.0f));
    EXPECT_FALSE(h.hasHit());
    EXPECT_EQ(h.getT(), std::numeric_limits<double>::infinity());
    // One ulp outside the silhouette still misses.
    EXPECT_FALSE(sphere.intersect(Ray({std::nextafter(1.0, 2.0), 0, 5}, {0, 0, -1}), h, kNoTMin));
    EXPECT_FALSE(h.hasHit());
}

TEST(Sphere, TangentRayHits) {
    Sphere sphere({0, 0, 0}, 1.0, &red);
    Hit h;
    EXPECT_TRUE(sphere.intersect(Ray({1, 0, 5}, {0, 0, -1}), h, 0.0f));
    EXPECT_EQ(h.getT(), 5.0);
    EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(1, 0, 0));
    Hit h2;
    EXPECT_TRUE(sphere.intersect(Ray({0, -1, 5}, {0, 0, -2}), h2, 0.0f));
    EXPECT_EQ(h2.getT(), 2.5);
    // Origin exactly at the tangent point: b' = 0 and the discriminant 0 (q = 0).
    Hit h3;
    EXPECT_TRUE(sphere.intersect(Ray({1, 0, 0}, {0, 0, -1}), h3, kNoTMin));
    EXPECT_EQ(h3.getT(), 0.0);
    EXPECT_FALSE(std::isnan(h3.getIntersectionPoint().x));
}

TEST(Sphere, TangentCameraRayHitsWithTheExactMethod) {
    OrthographicCamera camera({0, 0, 5}, {0, 0, -1}, {0, 1, 0}, 2.0);
    Sphere sphere({0, 0, 0}, 1.0, &red);
    for (const ScreenSample& s : {ScreenSample{2, 1, 2}, ScreenSample{0, 1, 2}, ScreenSample{1, 2, 2},
                                  ScreenSample{1, 0, 2}}) {
        Hit h;
        const Ray ray = camera.generateRay(s);
        EXPECT_TRUE(sphere.intersect(ray, h, camera.getTMin()))
            << s.xNumerator << "/" << s.denominator << ", " << s.yNumerator << "/" << s.denominator;
        EXPECT_NEAR(h.getT(), 5.0, 1e-12);
        EXPECT_LE(std::fabs(h.getT() - 5.0), h.getTError());
    }
    // The corner (1, 1) is sqrt2 from the axis: a miss.
    Hit h;
    EXPECT_FALSE(sphere.intersect(camera.generateRay(ScreenSample{1, 1, 1}), h, camera.getTMin()));
}

TEST(Sphere, CameraInsideSeesTheNearRootAtNegativeT) {
    Sphere sphere({0, 0, 0}, 1.0, &red);
    Hit h;
    EXPECT_TRUE(sphere.intersect(Ray({0, 0, 0}, {0, 0, -1}), h, kNoTMin));
    EXPECT_EQ(h.getT(), -1.0);
    EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(0, 0, 1));

    OrthographicCamera camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.0);
    Hit hc;
    EXPECT_TRUE(sphere.intersect(camera.generateRay(ScreenSample{1, 1, 2}), hc, camera.getTMin()));
    EXPECT_EQ(hc.getT(), -1.0);
}

TEST(Sphere, SphereBehindTheRay) {
    Sphere sphere({0, 0, 0}, 1.0, &red);
    const Ray away({0, 0, 5}, {0, 0, 1});
    Hit h;
    EXPECT_FALSE(sphere.intersect(away, h, 0.0f));
    EXPECT_FALSE(h.hasHit());
    // With tmin = -infinity what lies behind counts: the nearer root is t = -6.
    EXPECT_TRUE(sphere.intersect(away, h, kNoTMin));
    EXPECT_EQ(h.getT(), -6.0);
    EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(0, 0, -1));

    OrthographicCamera camera({0, 0, 5}, {0, 0, 1}, {0, 1, 0}, 1.0);
    const Ray ray = camera.generateRay(ScreenSample{1, 1, 2});
    Hit hc;
    EXPECT_FALSE(sphere.intersect(ray, hc, 0.0f));
    EXPECT_TRUE(sphere.intersect(ray, hc, camera.getTMin()));
    EXPECT_EQ(hc.getT(), -6.0);
}

TEST(Sphere, TMinZeroPicksTheFarRootFromInside) {
    Sphere sphere({0, 0, 0}, 1.0, &red);
    Hit h;
    EXPECT_TRUE(sphere.intersect(Ray({0, 0, 0}, {0, 0, -1}), h, 0.0f));
    EXPECT_EQ(h.getT(), 1.0);
    EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(0, 0, -1));

    OrthographicCamera camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.0);
    Hit hc;
    EXPECT_TRUE(sphere.intersect(camera.generateRay(ScreenSample{1, 1, 2}), hc, 0.0f));
    EXPECT_EQ(hc.getT(), 1.0);
}

// tmin exactly at a root: the closed bound counts it.
TEST(Sphere, TMinExactlyAtARootCountsIt) {
    Sphere sphere({0, 0, 0}, 1.0, &red);
    Hit h;
    EXPECT_TRUE(sphere.intersect(Ray({0, 0, 5}, {0, 0, -1}), h, 4.0f));
    EXPECT_EQ(h.getT(), 4.0);
    Hit far;
    EXPECT_TRUE(sphere.intersect(Ray({0, 0, 5}, {0, 0, -1}), far, 4.5f));
    EXPECT_EQ(far.getT(), 6.0);
    Hit none;
    EXPECT_FALSE(sphere.intersect(Ray({0, 0, 5}, {0, 0, -1}), none, 6.5f));

    OrthographicCamera camera({0, 0, 5}, {0, 0, -1}, {0, 1, 0}, 1.0);
    const Ray ray = camera.generateRay(ScreenSample{1, 1, 2});
    Hit hc;
    EXPECT_TRUE(sphere.intersect(ray, hc, 6.0f));
    EXPECT_EQ(hc.getT(), 6.0);
    Hit hn;
    EXPECT_FALSE(sphere.intersect(ray, hn, std::nextafter(6.0f, 7.0f)));
}

TEST(Sphere, HitKeepsAnEarlierEqualT) {
    Sphere first({0, 0, 0}, 1.0, &red);
    Sphere second({0, 0, 0}, 1.0, &blue);
    const Ray ray({0, 0, 5}, {0, 0, -1});
    Hit h;
    EXPECT_TRUE(first.intersect(ray, h, 0.0f));
    EXPECT_FALSE(second.intersect(ray, h, 0.0f));  // equal t: strictly nearer only
    EXPECT_EQ(h.getObject(), &first);
    EXPECT_EQ(h.getMaterial(), &red);
    // A strictly nearer one replaces it, a farther one does not.
    Sphere nearer({0, 0, 1}, 1.0, &blue);
    EXPECT_TRUE(nearer.intersect(ray, h, 0.0f));
    EXPECT_EQ(h.getObject(), &nearer);
    EXPECT_EQ(h.getT(), 3.0);
    EXPECT_FALSE(first.intersect(ray, h, 0.0f));
    EXPECT_EQ(h.getObject(), &nearer);
}

TEST(Sphere, HitKeepsAnEarlierEqualTWithTheExactMethod) {
    OrthographicCamera camera({0, 0, 10}, {1, 2, 3}, {0, 1, 0}, 1.0);
    Sphere first({3, 6, 19}, 2.0, &red);
    Sphere second({3, 6, 19}, 2.0, &blue);
    const Ray ray = camera.generateRay(ScreenSample{1, 1, 2});
    Hit h;
    EXPECT_TRUE(first.intersect(ray, h, camera.getTMin()));
    EXPECT_FALSE(second.intersect(ray, h, camera.getTMin()));
    EXPECT_EQ(h.getObject(), &first);
}

// An orthographic camera's exact rays carry their plane frame, and a sphere's exact depth
// is then computed in plane coordinates; without the frame, in space. The two must be the
// same numbers, for cameras whose field is Q, Q(sqrt(lambda)) and Q(sqrt(delta), sqrt(lambda)).
TEST(Sphere, ExactDepthInThePlaneEqualsTheOneInSpace) {
    const OrthographicCamera cameras[] = {
        {{0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 5.0},       // delta = lambda = 1
        {{10, 5, 10}, {-1, -0.5, -1}, {0, 1, 0}, 5.0},  // delta = 9/4, lambda = 8/9
        {{10, 10, 10}, {-1, -1, -1}, {0, 1, 0}, 5.0},   // delta = 3, lambda = 2/3
    };
    const int expectedLevels[] = {0, 1, 2};
    const Sphere spheres[] = {Sphere({0, 0, 0}, 1.0, &red), Sphere({1, 1, 1}, 0.75, &red),
                              Sphere(SceneVec3(number("0.3"), number("-1.1"), number("0.7")),
                                     number("1.25"), &red)};
    for (int c = 0; c < 3; ++c) {
        for (int64_t i = 0; i <= 8; ++i) {
            for (int64_t j = 0; j <= 8; ++j) {
                const exact::ExactRay inPlane = cameras[c].exactRay(ScreenSample{i, j, 8});
                ASSERT_NE(inPlane.plane, nullptr);
                EXPECT_EQ(inPlane.field.levels(), expectedLevels[c]);
                const exact::ExactRay inSpace(inPlane.field, inPlane.origin(), inPlane.direction());
                ASSERT_EQ(inSpace.plane, nullptr);
                for (const Sphere& sphere : spheres) {
                    const auto a = sphere.exactDepth(inPlane, kNoTMin);
                    const auto b = sphere.exactDepth(inSpace, kNoTMin);
                    ASSERT_EQ(a.has_value(), b.has_value()) << c << " " << i << " " << j;
                    if (!a) continue;
                    const exact::Tower& K = inPlane.field;
                    EXPECT_EQ(K.sign(K.sub(a->radicand, b->radicand)), 0);
                    EXPECT_EQ(K.sign(K.sub(a->base, b->base)), 0);
                    EXPECT_EQ(exact::compare(inPlane, *a, *b), 0);
                }
            }
        }
    }
}

// A sphere keeps its exact plane coordinates for the first camera frame that asks. Other
// frames, and a new camera where an old one was (same address, other basis), must still get
// their own: compared against a sphere that never saw another camera.
TEST(Sphere, ExactDepthIsRightAcrossCameras) {
    const Sphere shared({1, 1, 1}, 0.75, &red);
    const SceneVec3 directions[] = {{0, 0, -1}, {-1, -1, -1}, {-1, -0.5, -1}, {0, 0, -1}};
    for (int round = 0; round < 2; ++round) {
        for (const SceneVec3& direction : directions) {
            const OrthographicCamera camera(SceneVec3(10, 10, 10), direction, SceneVec3(0, 1, 0), number("5"));
            for (int64_t i = 0; i <= 8; i += 2) {
                const exact::ExactRay ray = camera.exactRay(ScreenSample{i, 8 - i, 8});
                const Sphere fresh({1, 1, 1}, 0.75, &red);
                const auto a = shared.exactDepth(ray, kNoTMin);
                const auto b = fresh.exactDepth(ray, kNoTMin);
                ASSERT_EQ(a.has_value(), b.has_value());
                if (!a) continue;
                EXPECT_EQ(ray.field.sign(ray.field.sub(a->radicand, b->radicand)), 0);
                EXPECT_EQ(exact::compare(ray, *a, *b), 0);
            }
        }
    }
}

const IntersectionMethod kAllMethods[] = {
    IntersectionMethod::FloatAlgebraic, IntersectionMethod::DoubleAlgebraic,
    IntersectionMethod::FloatGeometric, IntersectionMethod::DoubleGeometric,
    IntersectionMethod::Robust,         IntersectionMethod::Exact,
};

TEST(Sphere, EveryMethodAgreesOnAnEasyCase) {
    // Offset 3 from the axis of a radius-5 sphere 10 away: t = 10 - 4, exact in every method.
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 10.0);
    Sphere sphere({0, 0, 0}, 5.0, &red);
    for (IntersectionMethod method : kAllMethods) {
        SCOPED_TRACE(std::string(intersectionMethodName(method)));
        camera.setArithmetic(arithmeticOf(method));
        Hit h;
        EXPECT_TRUE(sphere.intersect(camera.generateRay(ScreenSample{8, 5, 10}), h, camera.getTMin()));
        EXPECT_EQ(h.getT(), 6.0);
        EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(3, 0, 4));
        Hit inside;  // from inside, tmin = 0: the far root
        EXPECT_TRUE(sphere.intersect(camera.generateRay(ScreenSample{8, 5, 10}), inside, 0.0f));
        EXPECT_EQ(inside.getT(), 6.0);
        Hit miss;
        EXPECT_FALSE(sphere.intersect(camera.generateRay(ScreenSample{1, 1, 1}), miss, camera.getTMin()));
        EXPECT_FALSE(miss.hasHit());
    }
}

// Mitsuba's test03_ray_intersect_transform, orthographically: parallel rays at integer offsets
// (u, v) from the axis of a radius-5 sphere hit iff u^2 + v^2 <= 25, (3, 4) and (5, 0) exactly on
// the silhouette included.
void expectExactSilhouette(OrthographicCamera& camera, Sphere& sphere, int radius) {
    // size 20: screen point ((u + 10) / 20, (v + 10) / 20) is offset (u, v).
    int hits = 0;
    for (int u = -radius - 2; u <= radius + 2; ++u) {
        for (int v = -radius - 2; v <= radius + 2; ++v) {
            const Ray ray = camera.generateRay(ScreenSample{u + 10, v + 10, 20});
            Hit h;
            const bool hit = sphere.intersect(ray, h, camera.getTMin());
            EXPECT_EQ(hit, u * u + v * v <= radius * radius) << "u = " << u << ", v = " << v;
            hits += hit;
        }
    }
    EXPECT_EQ(hits, 81);  // lattice points in a disc of radius 5
}

TEST(Sphere, GridOfParallelRaysHitsExactlyInsideTheSilhouette) {
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 20.0);
    Sphere sphere({0, 0, 0}, 5.0, &red);
    expectExactSilhouette(camera, sphere, 5);
}

// The same with an irrational basis (|direction| = sqrt14): every origin on the silhouette
// has irrational coordinates, so only the exact fallback can say "tangent".
TEST(Sphere, GridOfParallelRaysWithASlantedCamera) {
    OrthographicCamera camera({-3, -6, -9}, {1, 2, 3}, {0, 0, 1}, 20.0);
    Sphere sphere({0, 0, 0}, 5.0, &red);
    expectExactSilhouette(camera, sphere, 5);
}

// And with decimal inputs no double represents: the sphere at (0.1, 0.2, 0.3), the camera
// centred on its axis at (0.1, 0.2, 10.3).
TEST(Sphere, GridOfParallelRaysWithDecimalCoordinates) {
    OrthographicCamera camera(SceneVec3(number("0.1"), number("0.2"), number("10.3")),
                              SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), number("20"));
    Sphere sphere(SceneVec3(number("0.1"), number("0.2"), number("0.3")), number("5"), &red);
    expectExactSilhouette(camera, sphere, 5);
}

// A sphere of radius 1e-2 seen from 1e7 away. The textbook b^2 - 4ac in single precision
// cancels to zero (b^2 and 4ac are both 4e14), so a ray 2e-2 off the axis, twice the radius,
// "hits"; the exact method says miss, and hits what it should.
TEST(Sphere, FarSmallSphereDefeatsFloatAlgebraicNotExact) {
    OrthographicCamera camera({0, 0, 1e7}, {0, 0, -1}, {0, 1, 0}, 0.1);
    Sphere sphere({0, 0, 0}, 1e-2, &red);
    const ScreenSample outside{7, 5, 10};  // u = 0.2 * 0.1 = 0.02
    const ScreenSample inside{11, 10, 20};  // u = 0.05 * 0.1 = 0.005

    camera.setArithmetic(arithmeticOf(IntersectionMethod::FloatAlgebraic));
    Hit wrong;
    EXPECT_TRUE(sphere.intersect(camera.generateRay(outside), wrong, camera.getTMin()))
        << "float-algebraic no longer fails here: pick a harder case";

    camera.setArithmetic(arithmeticOf(IntersectionMethod::Exact));
    Hit h;
    EXPECT_FALSE(sphere.intersect(camera.generateRay(outside), h, camera.getTMin()));
    EXPECT_FALSE(h.hasHit());
    Hit hit;
    const Ray ray = camera.generateRay(inside);
    EXPECT_TRUE(sphere.intersect(ray, hit, camera.getTMin()));
    const double u = ray.getOrigin().x;
    const double expected = 1e7 - std::sqrt(1e-4 - u * u);
    EXPECT_NEAR(hit.getT(), expected, 4e-9);
    EXPECT_LE(std::fabs(hit.getT() - expected), hit.getTError() + 4e-9);
    EXPECT_LT(hit.getTError(), 1e-6);
}

// Exactly tangent at that distance: "0.04" and "0.01" are decimals, the ray at x = 3/4 is
// (3/4 - 1/2) 0.04 = 0.01 off the axis exactly.
TEST(Sphere, FarSmallSphereExactlyTangent) {
    OrthographicCamera camera(SceneVec3(0, 0, 1e7), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0),
                              number("0.04"));
    Sphere sphere(SceneVec3(0, 0, 0), number("0.01"), &red);
    Hit h;
    EXPECT_TRUE(sphere.intersect(camera.generateRay(ScreenSample{3, 2, 4}), h, camera.getTMin()));
    EXPECT_NEAR(h.getT(), 1e7, 4e-9);
    Hit justOutside;
    Sphere smaller(SceneVec3(0, 0, 0), number("0.00999999999999999999999"), &red);
    EXPECT_FALSE(smaller.intersect(camera.generateRay(ScreenSample{3, 2, 4}), justOutside,
                                   camera.getTMin()));
    Hit justInside;
    Sphere larger(SceneVec3(0, 0, 0), number("0.01000000000000000000001"), &red);
    EXPECT_TRUE(larger.intersect(camera.generateRay(ScreenSample{3, 2, 4}), justInside,
                                 camera.getTMin()));
}

// boundedDiscriminant (sphere.h) against exact rational evaluation, pbrt-style: a generator
// seeded per iteration (the seed printed on failure), magnitudes from 1e-8 to 1e8, rays that
// pass near the silhouette as often as not. The exact ray has a rational unit direction
// (2s, 2t, 1 - s^2 - t^2) / (1 + s^2 + t^2) within directionError of the double one, an
// origin within originError; the exact centre and radius are within a rounding of theirs.
using Q = mpq_class;

Q exactOf(double d) {
    Q q;
    mpq_set_d(q.get_mpq_t(), d);
    return q;
}

Q absQ(const Q& q) { return q < 0 ? Q(-q) : q; }

TEST(Sphere, BoundedDiscriminantHoldsAgainstExactArithmetic) {
    constexpr double u = 0x1p-53;
    constexpr int64_t kSteps = 1 << 16;
    int nearSilhouette = 0;
    for (int i = 0; i < 5000; ++i) {
        std::mt19937_64 rng(static_cast<uint64_t>(i));
        auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
        auto fraction = [&] {  // k / kSteps in [-1, 1], the ends included
            return Q(std::uniform_int_distribution<int64_t>(-kSteps, kSteps)(rng), kSteps);
        };
        const double scale = std::pow(10.0, std::floor(uniform(-8, 8)));

        // The exact unit direction and the double one near it.
        const Q s(std::uniform_int_distribution<int64_t>(-1000, 1000)(rng), 997);
        const Q t(std::uniform_int_distribution<int64_t>(-1000, 1000)(rng), 991);
        const Q n = 1 + s * s + t * t;
        const Q dExact[3] = {2 * s / n, 2 * t / n, (1 - s * s - t * t) / n};
        const double perturb = std::uniform_int_distribution<int>(0, 2)(rng) == 0 ? 0.0 : std::ldexp(1.0, -std::uniform_int_distribution<int>(20, 52)(rng));
        const double directionError = perturb + 0x1p-52;
        glm::dvec3 d;
        for (int k = 0; k < 3; ++k) d[k] = dExact[k].get_d() + perturb / 2 * uniform(-1, 1);

        // The origin, exact within originError of the double.
        const glm::dvec3 o(scale * uniform(-10, 10), scale * uniform(-10, 10), scale * uniform(-10, 10));
        const double originError = std::uniform_int_distribution<int>(0, 2)(rng) == 0
                                       ? 0.0
                                       : scale * std::ldexp(1.0, -std::uniform_int_distribution<int>(10, 52)(rng));
        Q oExact[3];
        for (int k = 0; k < 3; ++k) oExact[k] = exactOf(o[k]) + exactOf(originError) * fraction();

        // A sphere ahead of (or behind) the origin, its radius about its distance from the ray.
        const double radius = scale * std::pow(10.0, uniform(-3, 1));
        const glm::dvec3 side(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
        const double sideLength = glm::length(side);
        const double offset = radius * (i % 2 == 0 ? 1 + uniform(-1e-6, 1e-6) : uniform(0, 2));
        glm::dvec3 c = o + uniform(-100, 100) * scale * d;
        if (sideLength > 0) c += side * (offset / sideLength);
        Q cExact[3];
        for (int k = 0; k < 3; ++k) cExact[k] = exactOf(c[k]) * (1 + exactOf(u) * fraction());
        const Q rExact = exactOf(radius) * (1 + exactOf(u) * fraction());

        // Exactly: f = o - c, b = f.d, g = r^2 - |f - b d|^2.
        Q f[3];
        for (int k = 0; k < 3; ++k) f[k] = oExact[k] - cExact[k];
        const Q b = f[0] * dExact[0] + f[1] * dExact[1] + f[2] * dExact[2];
        Q pp = 0;
        for (int k = 0; k < 3; ++k) {
            const Q p = f[k] - b * dExact[k];
            pp += p * p;
        }
        const Q g = rExact * rExact - pp;

        const SphereDiscriminant disc = boundedDiscriminant(o, originError, d, directionError, c, radius);
        ASSERT_LE(absQ(exactOf(disc.g.value) - g), exactOf(disc.g.error))
            << "seed " << i << ": g = " << disc.g.value << " +- " << disc.g.error << ", exact " << g.get_d();
        ASSERT_LE(absQ(exactOf(disc.b.value) - b), exactOf(disc.b.error))
            << "seed " << i << ": b = " << disc.b.value << " +- " << disc.b.error << ", exact " << b.get_d();
        nearSilhouette += !disc.g.certainlyPositive() && !disc.g.certainlyNegative();
    }
    EXPECT_GT(nearSilhouette, 25);  // the uncertain cases were exercised
}

TEST(Sphere, BoundingBoxHoldsTheSphere) {
    Sphere sphere({1, -2, 3}, 0.5, &red);
    const BoundingBox box = sphere.boundingBox();
    EXPECT_LE(box.min.x, 0.5);
    EXPECT_LE(box.min.y, -2.5);
    EXPECT_LE(box.min.z, 2.5);
    EXPECT_GE(box.max.x, 1.5);
    EXPECT_GE(box.max.y, -1.5);
    EXPECT_GE(box.max.z, 3.5);
    EXPECT_NEAR(box.min.x, 0.5, 1e-14);
    EXPECT_NEAR(box.max.z, 3.5, 1e-14);
}

TEST(Sphere, RefusesABadRadiusOrCentre) {
    for (double r : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity(), 2e100, 9e-101}) {
        try {
            Sphere sphere({0, 0, 0}, r, &red);
            ADD_FAILURE() << "radius " << r << " accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_STREQ(e.what(), "sphere radius must be positive, from 1e-100 to 1e100");
        }
    }
    for (double c : {std::numeric_limits<double>::infinity(), std::nan(""), 2e100, -1e-101}) {
        try {
            Sphere sphere({0, c, 0}, 1.0, &red);
            ADD_FAILURE() << "centre coordinate " << c << " accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_STREQ(e.what(), "sphere center coordinates must be 0 or of magnitude 1e-100 to 1e100");
        }
    }
    Sphere atLimits({1e100, -1e-100, 0}, 1e-100, &red);
    EXPECT_EQ(atLimits.getRadius(), 1e-100);
}

// The camera's double basis from a cancelling Gram-Schmidt (see camera_test.cpp) may be far
// off; its measured error bounds must make the exact method right regardless: the grid test
// again, with a direction (1,1,0) and up (1, 1 + 2^-52, 0), whose exact up' is (-1,1,0)/sqrt2.
TEST(Sphere, ExactMethodSurvivesAPoorDoubleBasis) {
    OrthographicCamera camera({0, 0, 0}, {1, 1, 0}, {1, 1 + 0x1p-52, 0}, 20.0);
    Sphere sphere({30, 30, 0}, 5.0, &red);
    expectExactSilhouette(camera, sphere, 5);
}

// A sphere keeps its centre and radius as written without storing them: short decimals come
// back from their doubles, numbers made from doubles are those doubles, anything else is kept.
TEST(Sphere, KeepsTheExactValuesAsWritten) {
    const Sphere written({number("0.1"), number("-2.5e-3"), number("0")}, number("0.0106238"), &red);
    EXPECT_EQ(written.exactCenter().x.exact, number("0.1").exact);
    EXPECT_EQ(written.exactCenter().y.exact, number("-0.0025").exact);
    EXPECT_EQ(written.exactCenter().z.exact, number("0").exact);
    EXPECT_EQ(written.exactRadius().exact, number("0.0106238").exact);
    const Sphere fromDoubles(glm::dvec3(0.1, -2.5e-3, 0), 0.0106238, &red);
    EXPECT_EQ(fromDoubles.exactCenter().x.exact, SceneNumber(0.1).exact);
    EXPECT_FALSE(fromDoubles.exactCenter().x.exact == number("0.1").exact);
    EXPECT_EQ(fromDoubles.exactRadius().exact, SceneNumber(0.0106238).exact);
    // Same doubles, different values: not the same geometry.
    EXPECT_FALSE(written.hasSameExactCenter(fromDoubles));
    EXPECT_NE(written.compareExactRadius(fromDoubles), 0);
    // 17 and 40 significant digits are kept as given, and told apart from their doubles.
    const SceneNumber long17 = number("0.10000000000000001");
    const SceneNumber long40 = number("1.000000000000000000000000000000000000001");
    const Sphere longer({long17, number("1"), number("2")}, long40, &red);
    EXPECT_EQ(longer.exactCenter().x.exact, long17.exact);
    EXPECT_EQ(longer.exactRadius().exact, long40.exact);
    EXPECT_EQ(longer.compareExactRadius(Sphere({number("0"), number("1"), number("2")}, number("1"), &red)), 1);
    const Sphere same({number("1e-1"), number("-0.00250"), number("-0")}, number("106238e-7"), &red);
    EXPECT_TRUE(written.hasSameExactGeometry(same));
    EXPECT_TRUE(written.hasSameExactGeometry(written));
    EXPECT_TRUE(longer.hasSameExactGeometry(longer));
}

}  // namespace
}  // namespace rt
