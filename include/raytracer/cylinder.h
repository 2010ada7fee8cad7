#pragma once

#include "raytracer/capped_quadric.h"

namespace rt {

// A closed cylinder of the given radius between the centres of its two cap discs, base and
// top (the seed's extra credit): the side |w - (w.a / a.a) a|^2 = r^2 with 0 <= w.a <= a.a,
// and both caps. Throws std::invalid_argument if base equals top or the radius is not
// positive.
class Cylinder final : public CappedQuadricOf<Cylinder> {
public:
    Cylinder(const SceneVec3& base, const SceneVec3& top, const SceneNumber& radius, const Material* material);
    // geometry's numbers each the shortest decimal of its double (geometryOf's, or a plain
    // block's): no exact value is kept.
    Cylinder(const QuadricGeometry& geometry, const Material* material, ShortestDecimals)
        : CappedQuadricOf<Cylinder>("cylinder", "top", geometry, nullptr, true, material) {}

    // The side's quadratic A t^2 + 2 B t + C, for CappedQuadricOf, times a.a:
    // A = dd aa - da^2, B = wd aa - wa da, C = ww aa - wa^2 - r^2 aa.
    template <typename T>
    static constexpr void coefficients(const T& dd, const T& da, const T& wd, const T& wa, const T& ww, const T& aa,
                             const T& r2, T& a, T& b, T& c) {
        a = dd * aa - da * da;
        b = wd * aa - wa * da;
        c = ww * aa - wa * wa - r2 * aa;
    }
    // The side's outward normal at w = p - base, for CappedQuadricOf: aa w - (w.a) a, the
    // radial direction times a.a.
    template <typename T>
    static void gradient(const T w[3], const T a[3], const T& aa, const T& /*r2*/, T n[3]) {
        const T wa = w[0] * a[0] + w[1] * a[1] + w[2] * a[2];
        for (int i = 0; i < 3; ++i) n[i] = aa * w[i] - wa * a[i];
    }
};

}  // namespace rt
