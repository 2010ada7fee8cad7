#pragma once

#include "raytracer/capped_quadric.h"

namespace rt {

// A closed cone (the seed's extra credit): the disc of the given radius at base, narrowing to
// a point at apex. With a = apex - base and w = p - base, its side is
// a.a (|w|^2 a.a - (w.a)^2) = r^2 (a.a - w.a)^2 with 0 <= w.a <= a.a, and the base disc closes
// it. Throws std::invalid_argument if base equals apex or the radius is not positive.
class Cone final : public CappedQuadricOf<Cone> {
public:
    Cone(const SceneVec3& base, const SceneVec3& apex, const SceneNumber& radius, const Material* material);
    // geometry's numbers each the shortest decimal of its double (geometryOf's, or a plain
    // block's): no exact value is kept.
    Cone(const QuadricGeometry& geometry, const Material* material, ShortestDecimals)
        : CappedQuadricOf<Cone>("cone", "apex", geometry, nullptr, false, material) {}

    // The side's quadratic A t^2 + 2 B t + C, for CappedQuadricOf: the equation above with
    // w + t d for w, A = aa^2 dd - aa da^2 - r^2 da^2, B = aa^2 wd - aa wa da + r^2 (aa - wa) da,
    // C = aa^2 ww - aa wa^2 - r^2 (aa - wa)^2.
    template <typename T>
    static constexpr void coefficients(const T& dd, const T& da, const T& wd, const T& wa, const T& ww, const T& aa,
                             const T& r2, T& a, T& b, T& c) {
        const T aa2 = aa * aa;
        const T rest = aa - wa;
        a = aa2 * dd - aa * da * da - r2 * da * da;
        b = aa2 * wd - aa * wa * da + r2 * rest * da;
        c = aa2 * ww - aa * wa * wa - r2 * rest * rest;
    }
    // The side's outward normal at w = p - base, for CappedQuadricOf: half the gradient of
    // a.a (|w|^2 a.a - (w.a)^2) - r^2 (a.a - w.a)^2, aa (aa w - (w.a) a) + r^2 (aa - w.a) a,
    // which vanishes at the apex (w = a) alone.
    template <typename T>
    static void gradient(const T w[3], const T a[3], const T& aa, const T& r2, T n[3]) {
        const T wa = w[0] * a[0] + w[1] * a[1] + w[2] * a[2];
        const T along = r2 * (aa - wa);
        for (int i = 0; i < 3; ++i) n[i] = aa * (aa * w[i] - wa * a[i]) + along * a[i];
    }
};

}  // namespace rt
