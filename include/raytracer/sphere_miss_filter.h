#pragma once

#include <immintrin.h>

#include <cmath>
#include <limits>

#include <glm/vec3.hpp>

#include "raytracer/directed_float.h"
#include "raytracer/robust.h"

namespace rt {

// A sphere in float, as a BVH leaf keeps it beside its entry (read without touching the Sphere
// object, which is wherever the scene put it): its centre rounded to nearest, its radius
// rounded up; for a sphere below a Transform, the same of a ball around its ellipsoid
// (TransformFrame::enclosingBallOfSphere); no sphere (another primitive): radius -1.
struct FloatSphere {
    float center[3];
    float radius;
};

// A filter that tells, four rays at a time and in float, that rays from one origin certainly
// miss a sphere, before any of them is tested in double (Sphere::nearestT): in a leaf of the
// BVH most rays that cross its box pass beside its spheres.
//
// The bound. With V = O - C the exact origin minus the exact centre, D the exact unit
// direction, the exact line misses the sphere iff |P(V, D)| > R, P(V, D) = V - (V.D) D. The
// filter computes p = P(F, E) in float from F = fl(fl(o) - fl(c)) and E = fl(d) (o, c, d the
// doubles: |o_i - O_i| <= eo, |c_i - C_i| <= u |c_i|, |d_i - D_i| <= ed; u and w the double's
// and float's unit roundoffs), all norms bounded by the L1 norm:
//   |F - V| <= w |F|_1 + w |o|_1 + 1.01 w |fl(c)|_1 + 3 eo   the three roundings, o's and c's own
//   |E - D| <= 1.74 w + 3 ed                                  rounding to float, d's own error
//   |P(V, D) - P(F, D)| <= |V - F|                            (a projection)
//   |P(F, D) - P(F, E)| <= |F| |E - D| (2 + |E - D|)          expanding (F.E) E - (F.D) D
//   |p - P(F, E)| <= 4.1 w |F|_1 + 1.01 w |p|                 the roundings of b = F.E and F - b E
// so |P(V, D)| >= |p| (1 - 1.01 w) - B with B = 8.59 w |F|_1 + w |o|_1 + 1.01 w |c|_1 + 3 eo +
// 6.01 ed |F|_1, taken here as B = (16 w + 8 ed) |F|_1 + 2 w (|o|_1 + |c|_1) + 4 eo + 2^-60 (the
// last for underflow: a square that underflows errs by 2^-149, a length by 2^-74.5). With
// R <= r (1 + u) and r <= the float radius, and the computed pp = fl(|p|^2) >= |p|^2 / (1 +
// gamma_3 in float), the line certainly misses when pp > (r (1 + 2u) + B)^2 (1 + 8 w): the
// threshold, worked out in double and rounded up to float. A NaN never passes as a miss;
// |F|_1 beyond 10^30 (b or b E_i might overflow) makes the threshold infinite. Once pp is
// infinite without b overflowing, |p|^2 is beyond the largest float, so above any finite
// threshold. tests/unit/sphere_miss_filter_test.cpp checks it against exact arithmetic.
struct SphereMissFilter {
    float f[3];       // origin - centre
    float threshold;  // pp above it: a certain miss

    SphereMissFilter() = default;
    // origin: the rays' (double), originOne: |origin|_1.
    SphereMissFilter(const glm::dvec3& origin, double originOne, double originError, double directionError,
                     const FloatSphere& sphere) {
        constexpr double w = 0x1p-24;
        constexpr double u = kUnitRoundoff;
        double f1 = 0, c1 = 0;
        for (int a = 0; a < 3; ++a) {
            f[a] = static_cast<float>(origin[a]) - sphere.center[a];
            f1 += std::fabs(static_cast<double>(f[a]));
            c1 += std::fabs(static_cast<double>(sphere.center[a]));
        }
        // Beyond 10^30, b = F.E or b E_i could overflow and p be no bound at all: no filter.
        if (!(f1 <= 1e30)) {
            threshold = std::numeric_limits<float>::infinity();
            return;
        }
        const double bound =
            ((16 * w + 8 * directionError) * f1 + 2 * w * (originOne + c1) + 4 * originError) * (1 + 8 * u) + 0x1p-60;
        const double reach = sphere.radius * (1 + 2 * u) + bound;
        threshold = roundUpToFloat(reach * reach * (1 + 8 * w) * (1 + 8 * u));
    }

    // Lanes (rays with float directions dx, dy, dz from the origin) that may meet the sphere:
    // all ones; zero where the ray certainly misses it.
    __m128 mayMeet(__m128 dx, __m128 dy, __m128 dz) const {
        const __m128 fx = _mm_set1_ps(f[0]), fy = _mm_set1_ps(f[1]), fz = _mm_set1_ps(f[2]);
        const __m128 b = _mm_add_ps(_mm_add_ps(_mm_mul_ps(fx, dx), _mm_mul_ps(fy, dy)), _mm_mul_ps(fz, dz));
        const __m128 px = _mm_sub_ps(fx, _mm_mul_ps(b, dx));
        const __m128 py = _mm_sub_ps(fy, _mm_mul_ps(b, dy));
        const __m128 pz = _mm_sub_ps(fz, _mm_mul_ps(b, dz));
        const __m128 pp = _mm_add_ps(_mm_add_ps(_mm_mul_ps(px, px), _mm_mul_ps(py, py)), _mm_mul_ps(pz, pz));
        // Not (pp > threshold): NaN lanes may meet.
        return _mm_cmpngt_ps(pp, _mm_set1_ps(threshold));
    }
};

}  // namespace rt
