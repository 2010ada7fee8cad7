// A cylinder's or cone's box and bounding sphere hold every point of the solid, and the box is
// the convex hull's (its end discs'), not the axis padded by the radius; the normal and its
// error bound that shading asks for after a hit (from the filter's remembered verdict) are the
// ones a fresh run of the filter gives.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "raytracer/cone.h"
#include "raytracer/cylinder.h"
#include "raytracer/hit.h"

namespace rt {
namespace {

glm::dvec3 randomVector(std::mt19937_64& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    return {u(rng), u(rng), u(rng)};
}

// Two unit vectors perpendicular to the axis a and to each other.
void across(const glm::dvec3& a, glm::dvec3& e1, glm::dvec3& e2) {
    const glm::dvec3 unit = glm::normalize(a);
    const glm::dvec3 other = std::fabs(unit.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    e1 = glm::normalize(glm::cross(unit, other));
    e2 = glm::cross(unit, e1);
}

bool inBox(const BoundingBox& box, const glm::dvec3& p) {
    for (int i = 0; i < 3; ++i)
        if (!(p[i] >= box.min[i] && p[i] <= box.max[i])) return false;
    return true;
}

TEST(CappedQuadricBounds, BoxAndSphereHoldTheRimsAndTheApex) {
    std::mt19937_64 rng(11);
    for (int k = 0; k < 400; ++k) {
        const glm::dvec3 base = randomVector(rng, 10), axis = randomVector(rng, 0.2);
        const double radius = 0.01 + 0.05 * std::uniform_real_distribution<double>(0, 1)(rng);
        const SceneVec3 b(base.x, base.y, base.z), e(base.x + axis.x, base.y + axis.y, base.z + axis.z);
        const bool cone = k % 2 == 1;
        std::unique_ptr<CappedQuadric> solid;
        if (cone)
            solid = std::make_unique<Cone>(b, e, radius, nullptr);
        else
            solid = std::make_unique<Cylinder>(b, e, radius, nullptr);
        const glm::dvec3 end(e.x.value, e.y.value, e.z.value);
        const BoundingBox box = solid->boundingBox();
        const auto sphere = solid->boundingSphere();
        ASSERT_TRUE(sphere.has_value());
        glm::dvec3 e1, e2;
        across(end - base, e1, e2);
        // The rims (the points of a disc farthest along each coordinate lie on them), shrunk by
        // a hair for the roundings of this test's own arithmetic.
        for (int step = 0; step < 64; ++step) {
            const double angle = step * (2 * M_PI / 64);
            const glm::dvec3 out = (std::cos(angle) * e1 + std::sin(angle) * e2) * (radius * (1 - 1e-9));
            for (const glm::dvec3& p : {base + out, cone ? end : end + out}) {
                EXPECT_TRUE(inBox(box, p)) << k;
                EXPECT_LE(glm::length(p - sphere->centre), sphere->radius) << k;
            }
        }
    }
}

TEST(CappedQuadricBounds, BoxIsTheEndDiscsNotTheAxisPaddedByTheRadius) {
    // Along x: the discs are flat in x, so the box ends where they do; across, the radius.
    const Cylinder along(SceneVec3(1, 2, 3), SceneVec3(5, 2, 3), 0.5, nullptr);
    const BoundingBox box = along.boundingBox();
    EXPECT_NEAR(box.min.x, 1, 1e-9);
    EXPECT_NEAR(box.max.x, 5, 1e-9);
    EXPECT_NEAR(box.min.y, 1.5, 1e-9);
    EXPECT_NEAR(box.max.z, 3.5, 1e-9);
    // A cone's apex adds no radius: along its axis the box ends at the apex.
    const Cone cone(SceneVec3(0, 0, 0), SceneVec3(0, 0, 2), 1, nullptr);
    EXPECT_NEAR(cone.boundingBox().max.z, 2, 1e-9);
    EXPECT_NEAR(cone.boundingBox().min.z, 0, 1e-9);
    // Slanted at 45 degrees in x-y, each disc reaches r / sqrt(2) along x and y.
    const Cylinder slanted(SceneVec3(0, 0, 0), SceneVec3(1, 1, 0), 1, nullptr);
    EXPECT_NEAR(slanted.boundingBox().max.x, 1 + std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(slanted.boundingBox().max.z, 1, 1e-9);
}

// normalAt and normalError right after intersect (the filter's verdict remembered) against the
// same on an identical solid that never saw the ray (a fresh run of the filter).
TEST(CappedQuadricBounds, RememberedVerdictGivesTheFreshNormal) {
    std::mt19937_64 rng(5);
    int hits = 0;
    for (int k = 0; k < 2000; ++k) {
        const bool cone = k % 2 == 1;
        const SceneVec3 b(0.25, -0.5, 0.125), e(0.75, 0.25, -0.375);
        std::unique_ptr<CappedQuadric> solid, twin;
        if (cone) {
            solid = std::make_unique<Cone>(b, e, 0.375, nullptr);
            twin = std::make_unique<Cone>(b, e, 0.375, nullptr);
        } else {
            solid = std::make_unique<Cylinder>(b, e, 0.375, nullptr);
            twin = std::make_unique<Cylinder>(b, e, 0.375, nullptr);
        }
        const glm::dvec3 origin = randomVector(rng, 4);
        const glm::dvec3 target = glm::dvec3(0.5, -0.125, -0.125) + randomVector(rng, 0.6);
        const Ray ray(origin, glm::normalize(target - origin));
        const float tmin = k % 3 == 0 ? -std::numeric_limits<float>::infinity() : 0.0f;
        Hit hit;
        if (!solid->intersect(ray, hit, tmin)) continue;
        ++hits;
        const glm::dvec3 n = solid->normalAt(ray, hit, tmin), fresh = twin->normalAt(ray, hit, tmin);
        EXPECT_EQ(n.x, fresh.x) << k;
        EXPECT_EQ(n.y, fresh.y) << k;
        EXPECT_EQ(n.z, fresh.z) << k;
        EXPECT_EQ(solid->normalError(ray, hit, tmin), twin->normalError(ray, hit, tmin)) << k;
        // A different ray through the same solid is not answered from the remembered one.
        const Ray other(origin + glm::dvec3(0, 0, 1e-3), ray.getDirection());
        Hit otherHit;
        if (twin->intersect(other, otherHit, tmin)) {
            const glm::dvec3 m = solid->normalAt(other, otherHit, tmin), mFresh = twin->normalAt(other, otherHit, tmin);
            EXPECT_EQ(m.x, mFresh.x) << k;
            EXPECT_EQ(m.y, mFresh.y) << k;
            EXPECT_EQ(m.z, mFresh.z) << k;
        }
    }
    EXPECT_GT(hits, 200);
}

}  // namespace
}  // namespace rt
