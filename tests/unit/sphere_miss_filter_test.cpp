// The packet walk's float filter (sphere_miss_filter.h) passes a ray as a certain miss only
// where the exact line misses the sphere: checked against rational arithmetic on rays that
// graze spheres across magnitudes, and it must pass the clear misses (or it filters nothing).
#include "raytracer/sphere_miss_filter.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "raytracer/directed_float.h"

namespace rt {
namespace {

using Rational = mpq_class;

// Whether the line o + t d (exactly these doubles) meets the sphere (c, r) exactly:
// |f|^2 (d.d) - (f.d)^2 <= r^2 (d.d), f = o - c.
bool lineMeetsExactly(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double r) {
    Rational f[3], dd = 0, ff = 0, fd = 0;
    for (int i = 0; i < 3; ++i) {
        f[i] = Rational(o[i]) - Rational(c[i]);
        dd += Rational(d[i]) * Rational(d[i]);
        ff += f[i] * f[i];
        fd += f[i] * Rational(d[i]);
    }
    const Rational rr = Rational(r) * Rational(r);
    return ff * dd - fd * fd <= rr * dd;
}

bool filterPasses(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double r, double directionError) {
    const FloatSphere sphere{{static_cast<float>(c.x), static_cast<float>(c.y), static_cast<float>(c.z)},
                             roundUpToFloat(r)};
    const SphereMissFilter filter(o, std::fabs(o.x) + std::fabs(o.y) + std::fabs(o.z), 0.0, directionError, sphere);
    const __m128 mayMeet = filter.mayMeet(_mm_set1_ps(static_cast<float>(d.x)), _mm_set1_ps(static_cast<float>(d.y)),
                                          _mm_set1_ps(static_cast<float>(d.z)));
    return (_mm_movemask_ps(mayMeet) & 1) == 0;  // passed as a certain miss
}

// A unit vector perpendicular to d.
glm::dvec3 perpendicular(const glm::dvec3& d) {
    const glm::dvec3 other = std::fabs(d.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    return glm::normalize(glm::cross(d, other));
}

TEST(SphereMissFilter, NeverPassesALineThatMeetsTheSphere) {
    std::mt19937_64 rng(20261222);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-30, 30);
    int meeting = 0, clear = 0, clearPassed = 0;
    for (int i = 0; i < 200000; ++i) {
        const double scale = std::ldexp(1.0, exponent(rng));
        const glm::dvec3 c(unit(rng) * scale, unit(rng) * scale, unit(rng) * scale);
        const double r = scale * std::ldexp(1.0 + unit(rng) * 0.5, -(i % 8));
        const glm::dvec3 d = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
        // Closest approach at r (1 + delta) from the centre, |delta| from 1 down to 2^-40: clear
        // misses and hits, the filter's band on both sides, and tangency.
        const double delta = unit(rng) * std::ldexp(1.0, -(i % 41));
        const double along = unit(rng) * 64 * scale;
        const glm::dvec3 o = c + perpendicular(d) * (r * (1 + delta)) - d * along;
        // The direction as the camera's: within 1e-15 of a unit vector per component.
        const bool meets = lineMeetsExactly(o, d, c, r);
        const bool pass = filterPasses(o, d, c, r, 1e-15);
        if (meets) {
            ++meeting;
            ASSERT_FALSE(pass) << "iteration " << i << ": a line that meets the sphere passed as a miss";
        } else if (delta > 0.05) {
            ++clear;
            clearPassed += pass;
        }
    }
    EXPECT_GT(meeting, 50000);
    // Rays 5% of the radius outside or more are far outside the band: the filter passes them.
    EXPECT_GT(clear, 5000);
    EXPECT_EQ(clearPassed, clear);
}

TEST(SphereMissFilter, PassesClearMissesAndKeepsHits) {
    const glm::dvec3 c(3.15, 3.21, 2.9);
    const double r = 0.0525778;
    const glm::dvec3 d = glm::normalize(glm::dvec3(-17, -13, -31));
    const glm::dvec3 side = perpendicular(d);
    const glm::dvec3 o = c + d * 40.0;
    EXPECT_TRUE(filterPasses(o + side * (r * 1.01), d, c, r, 1e-15));    // 1% outside
    EXPECT_FALSE(filterPasses(o + side * (r * 0.999), d, c, r, 1e-15));  // inside
    EXPECT_FALSE(filterPasses(o + side * r, d, c, r, 1e-15));            // tangent
    EXPECT_FALSE(filterPasses(o, d, c, r, 1e-15));                       // through the centre
}

TEST(SphereMissFilter, FarOrNotFiniteNeverPasses) {
    const glm::dvec3 d(0, 0, 1);
    // Beyond 10^30 the filter keeps every ray, whatever it computes in float.
    EXPECT_FALSE(filterPasses(glm::dvec3(0, 0, -1e35), d, glm::dvec3(1e31, 0, 0), 1.0, 0.0));
    EXPECT_FALSE(filterPasses(glm::dvec3(0, 0, 0), d, glm::dvec3(0, 0, 1e60), 1.0, 0.0));
    // A NaN direction is never a certain miss.
    EXPECT_FALSE(filterPasses(glm::dvec3(0, 0, 0), glm::dvec3(std::nan(""), 0, 1), glm::dvec3(5, 0, 0), 1.0, 0.0));
}

}  // namespace
}  // namespace rt
