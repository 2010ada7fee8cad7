// Group: the nearest hit among its children, ties to the earliest in depth-first order, the
// BVH against a brute-force loop, and the misuse it refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "raytracer/depth_origin.h"
#include "raytracer/group.h"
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
using test::green;

TEST(Group, HitsTheNearestChild) {
    Sphere far({0, 0, -5}, 1.0, &red);
    Sphere nearest({0, 0, 5}, 1.0, &green);
    Sphere middle({0, 0, 0}, 1.0, &blue);
    Group group(3);
    group.addObject(0, &far);
    group.addObject(1, &nearest);
    group.addObject(2, &middle);
    Hit h;
    EXPECT_TRUE(group.intersect(Ray({0, 0, 10}, {0, 0, -1}), h, 0.0f));
    EXPECT_EQ(h.getObject(), &nearest);
    EXPECT_EQ(h.getMaterial(), &green);
    EXPECT_EQ(h.getT(), 4.0);
    EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(0, 0, 6));
    // From the other side, the other end.
    Hit back;
    EXPECT_TRUE(group.intersect(Ray({0, 0, -10}, {0, 0, 1}), back, 0.0f));
    EXPECT_EQ(back.getObject(), &far);
    EXPECT_EQ(back.getT(), 4.0);
    // tmin = -infinity: the nearest along the whole line, behind the origin too.
    Hit all;
    EXPECT_TRUE(group.intersect(Ray({0, 0, 0}, {0, 0, -1}), all, kNoTMin));
    EXPECT_EQ(all.getObject(), &nearest);
    EXPECT_EQ(all.getT(), -6.0);
}

TEST(Group, MissesWhatNoChildHits) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Group group(1);
    group.addObject(0, &a);
    Hit h;
    EXPECT_FALSE(group.intersect(Ray({3, 0, 10}, {0, 0, -1}), h, 0.0f));
    EXPECT_FALSE(h.hasHit());
}

TEST(Group, KeepsANearerHitItWasGiven) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere b({0, 0, 0}, 1.0, &green);
    Group group(1);
    group.addObject(0, &a);
    const Ray ray({0, 0, 10}, {0, 0, -1});
    Hit h;
    EXPECT_TRUE(b.intersect(ray, h, 0.0f));
    EXPECT_FALSE(group.intersect(ray, h, 0.0f));  // the same t: the hit given came first
    EXPECT_EQ(h.getObject(), &b);
}

TEST(Group, ExactTieGoesToTheEarlierChild) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere b({0, 0, 0}, 1.0, &green);
    const Ray ray({0.25, 0.5, 10}, {0, 0, -1});
    {
        Group group(2);
        group.addObject(0, &a);
        group.addObject(1, &b);
        Hit h;
        EXPECT_TRUE(group.intersect(ray, h, 0.0f));
        EXPECT_EQ(h.getObject(), &a);
    }
    {
        Group group(2);
        group.addObject(0, &b);
        group.addObject(1, &a);
        Hit h;
        EXPECT_TRUE(group.intersect(ray, h, 0.0f));
        EXPECT_EQ(h.getObject(), &b);
    }
    {
        // Slots filled out of order: the slot decides, not the call order.
        Group group(2);
        group.addObject(1, &a);
        group.addObject(0, &b);
        Hit h;
        EXPECT_TRUE(group.intersect(ray, h, 0.0f));
        EXPECT_EQ(h.getObject(), &b);
    }
}

// Two different spheres through the same point of the ray, both entering there: radius 14
// about (1,2,17) and (7,14,7), both 14 from P = (1,2,3), which the ray from the origin along
// (1,2,3) reaches at t = sqrt(14). The tie is exact, which floating point cannot see.
TEST(Group, ExactTieBetweenDifferentSpheresGoesToTheEarlierChild) {
    OrthographicCamera camera({0, 0, 0}, {1, 2, 3}, {0, 0, 1}, 1.0);
    const Ray ray = camera.generateRay(ScreenSample{1, 1, 2});
    Sphere a({1, 2, 17}, 14.0, &red);
    Sphere b({7, 14, 7}, 14.0, &green);
    for (int order = 0; order < 2; ++order) {
        Group group(2);
        group.addObject(order, &a);
        group.addObject(1 - order, &b);
        Hit h;
        EXPECT_TRUE(group.intersect(ray, h, camera.getTMin()));
        EXPECT_EQ(h.getObject(), order == 0 ? &a : &b) << "order " << order;
        EXPECT_NEAR(h.getT(), std::sqrt(14.0), 1e-13);
    }
    // A radius 1e-20 larger is nearer by about that much, wherever it is in the group.
    Sphere bigger(SceneVec3(7, 14, 7), number("14.00000000000000000001"), &blue);
    for (int order = 0; order < 2; ++order) {
        Group group(2);
        group.addObject(order, &a);
        group.addObject(1 - order, &bigger);
        Hit h;
        EXPECT_TRUE(group.intersect(ray, h, camera.getTMin()));
        EXPECT_EQ(h.getObject(), &bigger) << "order " << order;
    }
}

TEST(Group, TieInNestedGroupsGoesToTheDepthFirstEarlier) {
    Sphere x({0, 0, 0}, 1.0, &red);
    Sphere y({0, 0, 0}, 1.0, &green);
    Sphere z({0, 0, 0}, 1.0, &blue);
    const Ray ray({0, 0, 10}, {0, 0, -1});
    {
        // { { x, y }, z } -> x
        Group inner(2);
        inner.addObject(0, &x);
        inner.addObject(1, &y);
        Group outer(2);
        outer.addObject(0, &inner);
        outer.addObject(1, &z);
        Hit h;
        EXPECT_TRUE(outer.intersect(ray, h, 0.0f));
        EXPECT_EQ(h.getObject(), &x);
    }
    {
        // { z, { x, y } } -> z
        Group inner(2);
        inner.addObject(0, &x);
        inner.addObject(1, &y);
        Group outer(2);
        outer.addObject(0, &z);
        outer.addObject(1, &inner);
        Hit h;
        EXPECT_TRUE(outer.intersect(ray, h, 0.0f));
        EXPECT_EQ(h.getObject(), &z);
    }
    {
        // { {}, { { y } }, x } -> y
        Group empty(0);
        Group deepest(1);
        deepest.addObject(0, &y);
        Group middle(1);
        middle.addObject(0, &deepest);
        Group outer(3);
        outer.addObject(0, &empty);
        outer.addObject(1, &middle);
        outer.addObject(2, &x);
        Hit h;
        EXPECT_TRUE(outer.intersect(ray, h, 0.0f));
        EXPECT_EQ(h.getObject(), &y);
    }
}

TEST(Group, NearestAcrossNestedGroups) {
    Sphere far({0, 0, 0}, 1.0, &red);
    Sphere nearest({0, 0, 3}, 1.0, &green);
    Group inner(1);
    inner.addObject(0, &nearest);
    Group outer(2);
    outer.addObject(0, &far);
    outer.addObject(1, &inner);
    Hit h;
    EXPECT_TRUE(outer.intersect(Ray({0, 0, 10}, {0, 0, -1}), h, 0.0f));
    EXPECT_EQ(h.getObject(), &nearest);
    EXPECT_EQ(h.getT(), 6.0);
}

// The BVH must find exactly what testing every sphere in order finds.
struct RandomScene {
    Material material{glm::vec3(1.0f)};
    std::deque<Sphere> spheres;
    Group group;

    RandomScene(int n, uint64_t seed) : group(n) {
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> coord(-100.0, 100.0);
        std::uniform_real_distribution<double> logRadius(-2.0, 1.0);
        for (int i = 0; i < n; ++i) {
            // Every tenth sphere duplicates an earlier one: exact ties.
            if (i % 10 == 9) {
                const Sphere& twin = spheres[static_cast<size_t>(i / 2)];
                spheres.emplace_back(twin.getCenter(), twin.getRadius(), &material);
            } else {
                spheres.emplace_back(glm::dvec3(coord(rng), coord(rng), coord(rng)),
                                     std::pow(10.0, logRadius(rng)), &material);
            }
            group.addObject(i, &spheres.back());
        }
    }

    Hit bruteForce(const Ray& ray, float tmin) {
        Hit h;
        for (Sphere& s : spheres) s.intersect(ray, h, tmin);
        return h;
    }
};

TEST(Group, BvhFindsWhatBruteForceFinds) {
    RandomScene scene(2000, 1);
    int hits = 0;
    for (int i = 0; i < 1500; ++i) {
        std::mt19937_64 rng(static_cast<uint64_t>(i));
        std::uniform_real_distribution<double> coord(-120.0, 120.0);
        std::uniform_real_distribution<double> dir(-1.0, 1.0);
        glm::dvec3 d(dir(rng), dir(rng), dir(rng));
        if (i % 7 == 0) d = glm::dvec3(0, 0, dir(rng) < 0 ? -1 : 1);  // axis-aligned: invD inf
        const Ray ray({coord(rng), coord(rng), coord(rng)}, d);
        const float tmin = i % 2 == 0 ? 0.0f : kNoTMin;
        const Hit expected = scene.bruteForce(ray, tmin);
        Hit actual;
        const bool any = scene.group.intersect(ray, actual, tmin);
        ASSERT_EQ(any, expected.hasHit()) << "ray seed " << i;
        ASSERT_EQ(actual.getObject(), expected.getObject()) << "ray seed " << i;
        ASSERT_EQ(actual.getT(), expected.getT()) << "ray seed " << i;
        hits += any;
    }
    EXPECT_GT(hits, 150);  // the test means something only if many rays hit
}

TEST(Group, BvhFindsWhatBruteForceFindsForCameraRays) {
    RandomScene scene(2000, 2);
    OrthographicCamera camera({10, -20, 300}, {-0.1, 0.2, -1}, {0, 1, 0}, 250.0);
    int hits = 0;
    for (int j = 0; j < 40; ++j) {
        for (int i = 0; i < 40; ++i) {
            const Ray ray = camera.generateRay(ScreenSample{i, j, 40});
            const Hit expected = scene.bruteForce(ray, camera.getTMin());
            Hit actual;
            const bool any = scene.group.intersect(ray, actual, camera.getTMin());
            ASSERT_EQ(any, expected.hasHit()) << "pixel " << i << ", " << j;
            ASSERT_EQ(actual.getObject(), expected.getObject()) << "pixel " << i << ", " << j;
            // The grid computes t in plane coordinates, the sphere in world coordinates: both
            // within their error bounds of the exact t.
            if (any) {
                ASSERT_LE(std::fabs(actual.getT() - expected.getT()),
                          actual.getTError() + expected.getTError())
                    << "pixel " << i << ", " << j;
            }
            hits += any;
        }
    }
    EXPECT_GT(hits, 100);
}

// The plane grid leaves discs out of a cell's list where a sphere hides them, ends long lists
// in a tree, and sends rays with a finite tmin to the BVH when it left something out; none of
// it may change a result. Each scene below is answered for a camera's rays (a square of
// (n + 3)^2 screen points reaching past the screen, so the BVH answers some) by a group and by
// every sphere tested in file order: the same object, so ties went to the same one, and t
// within both error bounds (the grid computes it in plane coordinates).
void expectGroupAgreesWithEachSphere(std::deque<Sphere>& spheres, OrthographicCamera& camera, int n,
                                     float tmin, ScreenSample from, int64_t step, int& hits) {
    Group group(static_cast<int>(spheres.size()));
    for (size_t i = 0; i < spheres.size(); ++i) group.addObject(static_cast<int>(i), &spheres[i]);
    for (int j = -1; j <= n + 1; ++j) {
        for (int i = -1; i <= n + 1; ++i) {
            const ScreenSample s{from.xNumerator + i * step, from.yNumerator + j * step, from.denominator};
            const Ray ray = camera.generateRay(s);
            Hit expected;
            for (Sphere& sphere : spheres) sphere.intersect(ray, expected, tmin);
            Hit actual;
            const bool any = group.intersect(ray, actual, tmin);
            ASSERT_EQ(any, expected.hasHit()) << "screen point " << s.xNumerator << ", " << s.yNumerator;
            ASSERT_EQ(actual.getObject(), expected.getObject())
                << "screen point " << s.xNumerator << ", " << s.yNumerator;
            if (any) {
                ASSERT_LE(std::fabs(actual.getT() - expected.getT()), actual.getTError() + expected.getTError())
                    << "screen point " << s.xNumerator << ", " << s.yNumerator;
            }
            hits += any;
        }
    }
}

const IntersectionMethod kEveryMethod[] = {
    IntersectionMethod::Exact,          IntersectionMethod::Robust,
    IntersectionMethod::DoubleGeometric, IntersectionMethod::FloatGeometric,
    IntersectionMethod::DoubleAlgebraic, IntersectionMethod::FloatAlgebraic};

// Unit spheres stacked along the view axis, each covering the whole screen middle, with an
// exact duplicate after every seventh (ties: the earlier wins), wider spheres deep in the
// stack (only they are seen between radius 1 and 1.5) and a flat sphere just behind the
// first that is nearer than it near its rim (a disc that starts behind one covering the cell
// can still be in front of it at some pixels).
std::deque<Sphere> stackedSpheres(int n) {
    std::deque<Sphere> spheres;
    for (int k = 0; k < n; ++k) {
        spheres.emplace_back(glm::dvec3(0, 0, -k), 1.0, k % 2 ? &red : &green);
        if (k % 7 == 3) spheres.emplace_back(glm::dvec3(0, 0, -k), 1.0, &blue);
        if (k % 50 == 20) spheres.emplace_back(glm::dvec3(0, 0, -k - 0.5), 1.5, &blue);
        if (k == 0) spheres.emplace_back(glm::dvec3(0, 0, -99.5), 100.0, &blue);
    }
    return spheres;
}

TEST(Group, PlaneGridAgreesWithEachSphereOnAStack) {
    std::deque<Sphere> spheres = stackedSpheres(300);
    for (IntersectionMethod method : kEveryMethod) {
        OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 4.0);
        camera.setArithmetic(arithmeticOf(method));
        int hits = 0;
        expectGroupAgreesWithEachSphere(spheres, camera, 48, camera.getTMin(), ScreenSample{0, 0, 48}, 1, hits);
        EXPECT_GT(hits, 48 * 48 / 3) << intersectionMethodName(method);
    }
}

// A sphere that covers a cell hides what starts beyond the farthest point at which it is hit
// there, not what merely starts behind its nearest point: a flat sphere (z = 0.6 near the
// axis) starts behind the unit sphere's front (z = 1) yet is nearer wherever the unit sphere
// is lower than 0.6, beyond radius 0.8. Dense rays find any cell where it was left out.
TEST(Group, PlaneGridKeepsADiscThatIsNearerAtSomePixels) {
    std::deque<Sphere> spheres;
    spheres.emplace_back(glm::dvec3(0, 0, 0), 1.0, &red);
    spheres.emplace_back(glm::dvec3(0, 0, 0.6 - 1000), 1000.0, &green);
    // More behind (the grid leaves discs out only where whole lists would not fit its budget).
    for (int k = 0; k < 8; ++k) spheres.emplace_back(glm::dvec3(0, 0, -3 - k), 1.0, &blue);
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 2.5);
    int hits = 0;
    expectGroupAgreesWithEachSphere(spheres, camera, 150, camera.getTMin(), ScreenSample{0, 0, 150}, 1, hits);
    EXPECT_EQ(hits, 153 * 153);
}

// A finite tmin inside the stack: the nearer spheres are behind it, so the ones the grid left
// out as hidden are what the rays hit (the BVH answers them).
TEST(Group, PlaneGridAgreesWithEachSphereOnAStackWithATMin) {
    std::deque<Sphere> spheres = stackedSpheres(200);
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 4.0);
    for (float tmin : {9.5f, 30.25f}) {
        int hits = 0;
        expectGroupAgreesWithEachSphere(spheres, camera, 32, tmin, ScreenSample{0, 0, 32}, 1, hits);
        EXPECT_GT(hits, 32 * 32 / 3) << "tmin " << tmin;
    }
}

// Nearly concentric spheres in random order (centres within 10^-3, radii 1 to 2): every disc
// covers every cell and none hides the next everywhere, so lists fill up and end in the tree.
TEST(Group, PlaneGridAgreesWithEachSphereOnNearlyConcentricShells) {
    std::mt19937_64 rng(10);
    std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
    std::vector<int> order(300);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::deque<Sphere> spheres;
    for (int k : order)
        spheres.emplace_back(glm::dvec3(jitter(rng), jitter(rng), jitter(rng)), 1.0 + k / 300.0,
                             k % 2 ? &red : &green);
    for (IntersectionMethod method : kEveryMethod) {
        OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 1.0);
        camera.setArithmetic(arithmeticOf(method));
        int hits = 0;
        expectGroupAgreesWithEachSphere(spheres, camera, 24, camera.getTMin(), ScreenSample{0, 0, 24}, 1, hits);
        EXPECT_EQ(hits, 27 * 27) << intersectionMethodName(method);
    }
}

// 600 spheres of radius 10^-3 within 10^-2 of one point, before a backdrop: all in one cell
// of the grid, which lists 64 and leaves the rest to the tree. The rays sample that cell.
// (In single precision a sphere this small, 10 units away, is hit where it is not and missed
// where it is, beyond the pad the grid allows for: the grid and the spheres alone disagreed on
// it before the lists could end early, too. Those methods are left out here.)
TEST(Group, PlaneGridAgreesWithEachSphereWhenAllAreInOneCell) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> near(0.0, 1e-2);
    std::uniform_real_distribution<double> depth(-5.0, 5.0);
    std::deque<Sphere> spheres;
    spheres.emplace_back(glm::dvec3(0, 0, -100), 20.0, &blue);
    for (int k = 0; k < 600; ++k)
        spheres.emplace_back(glm::dvec3(0.31 + near(rng), 0.17 + near(rng), depth(rng)), 1e-3, k % 2 ? &red : &green);
    for (IntersectionMethod method : {IntersectionMethod::Exact, IntersectionMethod::Robust,
                                      IntersectionMethod::DoubleGeometric, IntersectionMethod::DoubleAlgebraic}) {
        OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 4.0);
        camera.setArithmetic(arithmeticOf(method));
        int hits = 0;
        // Screen x = 0.5 + u / 4: u from 0.31 to 0.32 is x from 0.5775 to 0.58.
        expectGroupAgreesWithEachSphere(spheres, camera, 40, camera.getTMin(), ScreenSample{57750, 54250, 100000},
                                        6, hits);
        EXPECT_EQ(hits, 43 * 43) << intersectionMethodName(method);
    }
}

// The camera's rays are parallel: the group answers them from a grid over the image plane.
// A screen point outside (0,0)-(1,1) is still a ray the camera makes; the group must find
// what the sphere alone finds.
TEST(Group, CameraRaysOutsideTheScreenStillHit) {
    OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 2.0);
    Sphere inView({0, 0, 0}, 0.5, &red);
    Sphere beside({3, 0, 0}, 1.0, &green);  // u = 3: screen x = 2
    Group group(2);
    group.addObject(0, &inView);
    group.addObject(1, &beside);
    for (const ScreenSample& s : {ScreenSample{1, 1, 2}, ScreenSample{2, 1, 1}, ScreenSample{5, 2, 4}}) {
        const Ray ray = camera.generateRay(s);
        Hit alone;
        inView.intersect(ray, alone, camera.getTMin());
        beside.intersect(ray, alone, camera.getTMin());
        Hit h;
        EXPECT_EQ(group.intersect(ray, h, camera.getTMin()), alone.hasHit())
            << "screen point " << s.xNumerator << "/" << s.denominator << ", " << s.yNumerator << "/"
            << s.denominator;
        EXPECT_EQ(h.getObject(), alone.getObject());
    }
}

// Two cameras over one group: the second one's rays must not use the first one's grid.
TEST(Group, TwoCamerasShareAGroup) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere b({0, 5, 0}, 1.0, &green);
    Group group(2);
    group.addObject(0, &a);
    group.addObject(1, &b);
    OrthographicCamera first({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 3.0);
    OrthographicCamera second({0, 5, 10}, {0, 0, -1}, {0, 1, 0}, 3.0);
    Hit h1;
    EXPECT_TRUE(group.intersect(first.generateRay(ScreenSample{1, 1, 2}), h1, first.getTMin()));
    EXPECT_EQ(h1.getObject(), &a);
    Hit h2;
    EXPECT_TRUE(group.intersect(second.generateRay(ScreenSample{1, 1, 2}), h2, second.getTMin()));
    EXPECT_EQ(h2.getObject(), &b);
    Hit h3;  // a hand-made ray: the BVH
    EXPECT_TRUE(group.intersect(Ray({0, 5, -10}, {0, 0, 1}), h3, 0.0f));
    EXPECT_EQ(h3.getObject(), &b);
}

// The outer group flattens the inner one at its first intersect: an object added to the inner
// group afterwards must either be refused or be seen, never silently ignored.
TEST(Group, AddingToANestedGroupAfterTheOuterWasIntersected) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere nearer({0, 0, 5}, 1.0, &green);
    Group inner(2);
    inner.addObject(0, &a);
    Group outer(1);
    outer.addObject(0, &inner);
    const Ray ray({0, 0, 10}, {0, 0, -1});
    Hit h;
    EXPECT_TRUE(outer.intersect(ray, h, 0.0f));
    bool refused = false;
    try {
        inner.addObject(1, &nearer);
    } catch (const std::logic_error&) {
        refused = true;
    }
    if (!refused) {
        Hit again;
        EXPECT_TRUE(outer.intersect(ray, again, 0.0f));
        EXPECT_EQ(again.getObject(), &nearer)
            << "the sphere added to the nested group is neither refused nor seen";
    }
}

// Mitsuba's grid test through a group: four spheres on the axis of a slanted camera (|D| =
// sqrt14, so every ray origin is irrational), radii 5, 10, 13 and 25, nearest first. A ray at
// integer screen offset (u, v) hits the first sphere with u^2 + v^2 <= r^2, the silhouettes'
// lattice points such as (3, 4), (6, 8), (5, 12) and (7, 24) included: the image-plane grid
// must not cull a ray that the exact test would count as tangent.
TEST(Group, ExactSilhouettesThroughTheGroup) {
    OrthographicCamera camera({0, 0, 0}, {1, 2, 3}, {0, 0, 1}, 60.0);
    const int radii[] = {5, 10, 13, 25};
    std::deque<Sphere> spheres;
    Group group(4);
    for (int k = 0; k < 4; ++k) {
        const double a = 10.0 * (k + 1);
        spheres.emplace_back(glm::dvec3(a, 2 * a, 3 * a), radii[k], &red);
        group.addObject(k, &spheres.back());
    }
    int tangent = 0;
    for (int u = -27; u <= 27; ++u) {
        for (int v = -27; v <= 27; ++v) {
            const Ray ray = camera.generateRay(ScreenSample{u + 30, v + 30, 60});
            const Object3D* expected = nullptr;
            for (int k = 0; k < 4 && !expected; ++k)
                if (u * u + v * v <= radii[k] * radii[k]) expected = &spheres[static_cast<size_t>(k)];
            for (int r : radii) tangent += u * u + v * v == r * r;
            Hit h;
            EXPECT_EQ(group.intersect(ray, h, camera.getTMin()), expected != nullptr)
                << "u = " << u << ", v = " << v;
            EXPECT_EQ(h.getObject(), expected) << "u = " << u << ", v = " << v;
        }
    }
    EXPECT_EQ(tangent, 12 + 12 + 12 + 20);
}

// A group keeps what it built for a camera's rays; a new camera at the same address (the
// old one destroyed) is a different camera, and its rays must be answered for it.
TEST(Group, ANewCameraWhereAnOldOneWas) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere b({50, 0, 0}, 1.0, &green);
    Group group(2);
    group.addObject(0, &a);
    group.addObject(1, &b);
    std::optional<OrthographicCamera> camera;
    camera.emplace(glm::dvec3(0, 0, 10), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), 3.0);
    const RayContext* firstContext = &camera->context();
    Hit h1;
    EXPECT_TRUE(group.intersect(camera->generateRay(ScreenSample{1, 1, 2}), h1, camera->getTMin()));
    EXPECT_EQ(h1.getObject(), &a);
    camera.emplace(glm::dvec3(50, 0, 10), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), 3.0);
    ASSERT_EQ(&camera->context(), firstContext);  // the premise: the same address
    Hit h2;
    EXPECT_TRUE(group.intersect(camera->generateRay(ScreenSample{1, 1, 2}), h2, camera->getTMin()));
    EXPECT_EQ(h2.getObject(), &b);
}

// An orthographic camera moved back along its axis shifts every t by one exact constant.
// Seen from 10^18 (or 10^99) units, the hits are measured from a depth origin, and their
// offsets are as precise as from 10 units: the far hit's t0 + offset is the near hit's t
// plus the shift, within bounds of the scene's size, not of the distance's.
TEST(Group, AFarCameraSeesTheNearImageShiftedByOneExactConstant) {
    std::mt19937_64 rng(17);
    std::deque<Sphere> spheres;
    for (int k = 0; k < 40; ++k) {
        auto coordinate = [&] { return std::to_string(static_cast<int>(rng() % 8001) - 4000) + "e-3"; };
        const SceneVec3 center(number(coordinate().c_str()), number(coordinate().c_str()), number(coordinate().c_str()));
        spheres.emplace_back(center, number(("0." + std::to_string(300 + rng() % 600)).c_str()), k % 2 ? &red : &green);
    }
    const OrthographicCamera near(SceneVec3(number("0"), number("0"), number("10")), SceneVec3(0, 0, -1),
                                  SceneVec3(0, 1, 0), number("10"));
    for (const char* distance : {"1000000000000000000", "1e99"}) {
        const SceneNumber far = number(distance);
        const OrthographicCamera camera(SceneVec3(number("0"), number("0"), far), SceneVec3(0, 0, -1),
                                        SceneVec3(0, 1, 0), number("10"));
        Group group(40);  // its plane grid is for the first camera it is prepared for
        for (int k = 0; k < 40; ++k) group.addObject(k, &spheres[static_cast<size_t>(k)]);
        group.prepare(camera.context());
        const DepthOrigin* origin = group.depthOrigin(camera.context());
        ASSERT_NE(origin, nullptr) << distance;
        const exact::Rational shift = exact::toRational(far) - 10;
        const Bounded shiftFromOrigin = origin->offsetOf(shift);  // shift - t0
        int hits = 0;
        for (int i = 0; i < 48; ++i) {
            for (int j = 0; j < 48; ++j) {
                const ScreenSample sample{2 * i + 1, 2 * j + 1, 96};
                Hit hNear, hFar;
                const bool anyNear = group.intersect(near.generateRay(sample), hNear, kNoTMin);
                ASSERT_EQ(group.intersect(camera.generateRay(sample), hFar, kNoTMin), anyNear);
                ASSERT_EQ(hFar.getObject(), hNear.getObject()) << i << " " << j;
                if (!anyNear) continue;
                ++hits;
                ASSERT_EQ(hFar.getDepthOrigin(), origin);
                // offset_far = t_near + shift - t0, to within both bounds.
                const Bounded expected = Bounded{hNear.getT(), hNear.getTError()} + shiftFromOrigin;
                const Bounded offset = hFar.getDepthOffset();
                EXPECT_LE(std::fabs(offset.value - expected.value), offset.error + expected.error);
                // As precise as from near: a bound of the scene's size (about 1e-12 here; clang's
                // code for the sanitizer build rounds a few bound terms differently: 1.6e-12),
                // not of the distance's (1e6 at 1e18 in plain doubles).
                EXPECT_LT(offset.error, 1e-11) << distance;
            }
        }
        EXPECT_GT(hits, 500);
    }
}

// Concentric spheres whose radii differ by less than the doubles can tell: the largest shows
// (of equal ones the first), with no exact arithmetic per pixel; with a finite tmin, from
// inside, the smallest one's far side is the first hit after tmin, and the group still finds it.
TEST(Group, ConcentricSpheresShowTheLargestAndAFiniteTMinStillSeesInside) {
    std::deque<Sphere> spheres;
    const char* radii[] = {"1.00000000000000000001", "1.00000000000000000003", "1.00000000000000000002",
                           "1.000000000000000000030", "1"};
    const Material* materials[] = {&red, &green, &blue, &red, &blue};
    Group group(5);
    for (int k = 0; k < 5; ++k) {
        spheres.emplace_back(SceneVec3(number("0.5"), number("0"), number("0")), number(radii[k]), materials[k]);
        group.addObject(k, &spheres.back());
    }
    const OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 3.0);
    int hits = 0;
    for (int i = 0; i < 30; ++i) {
        for (int j = 0; j < 30; ++j) {
            Hit h;
            if (!group.intersect(camera.generateRay(ScreenSample{2 * i + 1, 2 * j + 1, 60}), h, kNoTMin)) continue;
            ++hits;
            EXPECT_EQ(h.getObject(), &spheres[1]) << i << " " << j;  // the largest, first of two
        }
    }
    EXPECT_GT(hits, 200);
    // A camera on the common axis, its centre ray with tmin 10.5: past the near sides (at
    // 10 - r), inside every sphere; the far sides are at 10 + r, nearest for the smallest.
    Hit inside;
    const OrthographicCamera onAxis({0.5, 0, 10}, {0, 0, -1}, {0, 1, 0}, 3.0);
    group.prepare(onAxis.context());
    EXPECT_TRUE(group.intersect(onAxis.generateRay(ScreenSample{1, 1, 2}), inside, 10.5f));
    EXPECT_EQ(inside.getObject(), &spheres[4]);
    EXPECT_EQ(inside.getT(), 11.0);
}

// Concentric shells that doubles do separate, written smallest first, and one of them not next
// to the others: the outermost shows wherever it covers, inner ones nowhere, and what lies
// outside the shells (a sphere beside them) still shows.
TEST(Group, ConcentricShellsInAnyOrderShowTheOutermost) {
    std::deque<Sphere> spheres;
    Group group(6);
    const char* radii[] = {"1", "1.5", "2.0", "2.5"};
    for (int k = 0; k < 4; ++k) {
        spheres.emplace_back(SceneVec3(number("0"), number("0"), number("-1")), number(radii[k]), k % 2 ? &red : &green);
        group.addObject(k, &spheres.back());
    }
    spheres.emplace_back(SceneVec3(number("4"), number("0"), number("0")), number("1"), &blue);
    group.addObject(4, &spheres.back());
    spheres.emplace_back(SceneVec3(number("0.0"), number("-0"), number("-1e0")), number("2.25"), &blue);  // inner, last
    group.addObject(5, &spheres.back());
    const OrthographicCamera camera({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 12.0);
    int outer = 0, beside = 0;
    for (int i = 0; i < 40; ++i) {
        for (int j = 0; j < 40; ++j) {
            const ScreenSample sample{2 * i + 1, 2 * j + 1, 80};
            const double u = (sample.xNumerator / 80.0 - 0.5) * 12, v = (sample.yNumerator / 80.0 - 0.5) * 12;
            Hit h;
            const bool any = group.intersect(camera.generateRay(sample), h, kNoTMin);
            const Object3D* expected = u * u + v * v <= 6.25 ? &spheres[3]
                                       : (u - 4) * (u - 4) + v * v <= 1 ? &spheres[4]
                                                                         : nullptr;
            EXPECT_EQ(any, expected != nullptr);
            EXPECT_EQ(h.getObject(), expected) << u << " " << v;
            outer += expected == &spheres[3];
            beside += expected == &spheres[4];
        }
    }
    EXPECT_GT(outer, 200);
    EXPECT_GT(beside, 20);
    // From inside with a finite tmin the innermost's far side is the first hit after it.
    Hit inside;
    EXPECT_TRUE(group.intersect(camera.generateRay(ScreenSample{1, 1, 2}), inside, 10.5f));
    EXPECT_EQ(inside.getObject(), &spheres[0]);
    EXPECT_EQ(inside.getT(), 12.0);
}

TEST(Group, AddObjectOutOfRangeThrows) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Group group(2);
    for (int index : {2, -1, 1000}) {
        try {
            group.addObject(index, &a);
            ADD_FAILURE() << "index " << index << " accepted";
        } catch (const std::out_of_range& e) {
            EXPECT_EQ(std::string(e.what()), "group index " + std::to_string(index) + " out of range");
        }
    }
    EXPECT_EQ(group.getNumFilled(), 0);
    Group none(0);
    EXPECT_THROW(none.addObject(0, &a), std::out_of_range);
}

TEST(Group, AddObjectsFillsConsecutiveSlotsOnce) {
    std::deque<Sphere> spheres;
    for (int k = 0; k < 3; ++k) spheres.emplace_back(glm::dvec3(k, 0, 0), 1.0, &red);
    Group group(5);
    group.addObject(1, &spheres[0]);
    group.addObjects(1, spheres);  // slot 1 again: counted once
    EXPECT_EQ(group.getNumFilled(), 3);
    EXPECT_EQ(group.getObject(0), nullptr);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(group.getObject(1 + k), &spheres[static_cast<size_t>(k)]) << k;
    EXPECT_EQ(group.getObject(4), nullptr);
    // Past the last slot, or before the first: nothing is added.
    try {
        group.addObjects(3, spheres);
        ADD_FAILURE() << "slots 3 to 5 of 5 accepted";
    } catch (const std::out_of_range& e) {
        EXPECT_EQ(std::string(e.what()), "3 objects from group index 3 out of range");
    }
    EXPECT_THROW(group.addObjects(-1, spheres), std::out_of_range);
    EXPECT_EQ(group.getNumFilled(), 3);
    EXPECT_EQ(group.getObject(4), nullptr);
}

TEST(Group, RefusesNullObjectsAndNegativeSizes) {
    Group group(1);
    try {
        group.addObject(0, static_cast<Object3D*>(nullptr));
        ADD_FAILURE() << "null accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "cannot add a null object to a group");
    }
    try {
        Group bad(-1);
        ADD_FAILURE() << "negative size accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "a group cannot have a negative size");
    }
}

TEST(Group, AddingAfterIntersectThrows) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere b({0, 0, 3}, 1.0, &green);
    Group group(2);
    group.addObject(0, &a);
    Hit h;
    group.intersect(Ray({0, 0, 10}, {0, 0, -1}), h, 0.0f);
    try {
        group.addObject(1, &b);
        ADD_FAILURE() << "added after intersect";
    } catch (const std::logic_error& e) {
        EXPECT_STREQ(e.what(), "cannot add objects to a group after it was intersected");
    }
    Group built(1);
    built.build();
    EXPECT_THROW(built.addObject(0, &a), std::logic_error);
}

TEST(Group, EmptyGroupNeverHits) {
    Group empty(0);
    Hit h;
    EXPECT_FALSE(empty.intersect(Ray({0, 0, 0}, {0, 0, -1}), h, kNoTMin));
    EXPECT_FALSE(h.hasHit());
    Group unfilled(3);
    EXPECT_FALSE(unfilled.intersect(Ray({0, 0, 0}, {0, 0, -1}), h, kNoTMin));
    EXPECT_FALSE(h.hasHit());
    EXPECT_TRUE(empty.boundingBox().empty());
    Group ofEmpties(2);
    Group e1(0), e2(0);
    ofEmpties.addObject(0, &e1);
    ofEmpties.addObject(1, &e2);
    EXPECT_FALSE(ofEmpties.intersect(Ray({0, 0, 0}, {0, 0, -1}), h, kNoTMin));
}

TEST(Group, SlotsAndCounts) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Group group(3);
    EXPECT_EQ(group.getNumObjects(), 3);
    EXPECT_EQ(group.getNumFilled(), 0);
    EXPECT_EQ(group.getObject(0), nullptr);
    group.addObject(2, &a);
    EXPECT_EQ(group.getNumFilled(), 1);
    EXPECT_EQ(group.getObject(2), &a);
    EXPECT_EQ(group.getObject(0), nullptr);
    EXPECT_EQ(group.getObject(3), nullptr);
    EXPECT_EQ(group.getObject(-1), nullptr);
    group.addObject(2, &a);  // refilling a slot does not count twice
    EXPECT_EQ(group.getNumFilled(), 1);
}

// A count from an untrusted file must not be allocated up front.
TEST(Group, HugeCountWithFewObjectsIsCheap) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Group group(2'000'000'000);
    group.addObject(0, &a);
    group.addObject(5, &a);
    EXPECT_EQ(group.getNumFilled(), 2);
    Hit h;
    EXPECT_TRUE(group.intersect(Ray({0, 0, 10}, {0, 0, -1}), h, 0.0f));
    EXPECT_EQ(h.getT(), 9.0);
}

TEST(Group, OwnsObjectsGivenByUniquePtr) {
    Group group(1);
    group.addObject(0, std::make_unique<Sphere>(glm::dvec3(0, 0, 0), 1.0, &red));
    Hit h;
    EXPECT_TRUE(group.intersect(Ray({0, 0, 10}, {0, 0, -1}), h, 0.0f));
    EXPECT_EQ(h.getObject(), group.getObject(0));
    EXPECT_EQ(h.getMaterial(), &red);
}

TEST(Group, BoundingBoxHoldsEveryChild) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere b({5, -3, 2}, 2.0, &green);
    Group group(2);
    group.addObject(0, &a);
    group.addObject(1, &b);
    const BoundingBox box = group.boundingBox();
    EXPECT_LE(box.min.x, -1.0);
    EXPECT_LE(box.min.y, -5.0);
    EXPECT_LE(box.min.z, -1.0);
    EXPECT_GE(box.max.x, 7.0);
    EXPECT_GE(box.max.y, 1.0);
    EXPECT_GE(box.max.z, 4.0);
}

// A built group of primitives alone keeps its slots in its flat list (m_objects freed): what
// it answers about them is unchanged, and nested in another group afterwards it still
// flattens into all of them.
TEST(Group, SlotsReadTheSameOnceBuilt) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere b({5, -3, 2}, 2.0, &green);
    Group inner(3);  // the third slot stays empty
    inner.addObject(0, &a);
    inner.addObject(1, &b);
    Group full(2);  // every slot filled: its flat list is its slots
    full.addObject(0, &a);
    full.addObject(1, &b);
    const BoundingBox before = full.boundingBox();
    for (Group* g : {&inner, &full}) {
        g->build();
        EXPECT_EQ(g->getObject(0), &a);
        EXPECT_EQ(g->getObject(1), &b);
        EXPECT_EQ(g->getObject(2), nullptr);
        EXPECT_EQ(g->getObject(-1), nullptr);
    }
    const BoundingBox after = full.boundingBox();
    EXPECT_EQ(after.min, before.min);
    EXPECT_EQ(after.max, before.max);
    Sphere c({0, 0, 5}, 1.0, &blue);
    Group outer(2);
    outer.addObject(0, &full);
    outer.addObject(1, &c);
    Hit h;
    EXPECT_TRUE(outer.intersect(Ray({5, -3, -10}, {0, 0, 1}), h, 0.0f));
    EXPECT_EQ(h.getObject(), &b);
    Hit front;
    EXPECT_TRUE(outer.intersect(Ray({0, 0, 10}, {0, 0, -1}), front, 0.0f));
    EXPECT_EQ(front.getObject(), &c);
    EXPECT_EQ(full.getObject(1), &b);
}

}  // namespace
}  // namespace rt
