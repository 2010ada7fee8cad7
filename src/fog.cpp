#include "raytracer/fog.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "raytracer/object3d.h"
#include "raytracer/robust.h"

namespace rt {

namespace {

uint8_t clampedFloor(double v) {
    if (!(v >= 0)) return 0;
    if (v >= 255) return 255;
    return static_cast<uint8_t>(v);
}

}  // namespace

std::array<uint8_t, 3> Fog::bytes(const Ray& ray, const Hit& hit, float tmin, const glm::dvec3& viewDirection,
                                  const glm::dvec3& surface, const Color* exactSurface) const {
    const RayContext& ctx = ray.context();
    const bool parallel = ctx.parallel != nullptr;  // z = t exactly
    // f in Bounded arithmetic, clamped to [0, 1].
    Bounded z{hit.getT(), hit.getTError()};
    if (!parallel) {
        const double cosine = glm::dot(ray.getDirection(), viewDirection);
        z = z * Bounded{cosine, roundBoundUp(4 * ctx.directionError + gamma(4))};
    }
    const Bounded nearB{near.value, kUnitRoundoff * std::fabs(near.value)};
    const Bounded width = Bounded{far.value, kUnitRoundoff * std::fabs(far.value)} - nearB;
    Bounded f{0.5, std::numeric_limits<double>::infinity()};
    if (width.certainlyPositive() || width.certainlyNegative()) f = (z - nearB) / width;
    double lo = std::clamp(f.value - f.error, 0.0, 1.0), hi = std::clamp(f.value + f.error, 0.0, 1.0);
    if (std::isnan(lo) || std::isnan(hi)) lo = 0, hi = 1;
    const Bounded fc{(lo + hi) / 2, roundBoundUp((hi - lo) / 2)};

    std::array<uint8_t, 3> out{};
    const bool exactPossible = exactSurface && parallel && ctx.exactSource && ctx.method == IntersectionMethod::Exact;
    std::optional<exact::ExactRay> exactRay;
    std::optional<exact::Depth> depth;
    for (int i = 0; i < 3; ++i) {
        const Bounded c{surface[i], kUnitRoundoff * std::fabs(surface[i])};
        const Bounded g{color.precise[i], kUnitRoundoff * std::fabs(color.precise[i])};
        const Bounded v = exactly(255.0) * (c + fc * (g - c));
        const uint8_t byteLo = clampedFloor(v.value - v.error), byteHi = clampedFloor(v.value + v.error);
        if (byteLo == byteHi || !exactPossible) {
            out[static_cast<size_t>(i)] = byteLo == byteHi ? byteLo : clampedFloor(v.value);
            continue;
        }
        // Exactly: v(t) = 255 c + 255 (g - c) clamp((t - near) / (far - near)) is monotone in
        // t; the byte is the largest k in [byteLo, byteHi] with v >= k.
        if (!exactRay) exactRay = ctx.exactSource->exactRay(ray.sample());
        if (!depth) depth = hit.getObject()->exactDepth(*exactRay, tmin);
        if (!depth) {
            out[static_cast<size_t>(i)] = clampedFloor(v.value);
            continue;
        }
        const exact::Rational ce = exactSurface->exact[static_cast<size_t>(i)], ge = color.exact[static_cast<size_t>(i)];
        const exact::Rational n = exact::toRational(near), w = exact::toRational(far) - n;
        auto atLeast = [&](int k) {
            const exact::Rational need = exact::Rational(k, 255) - ce;  // (g - c) clamp(F) >= need
            if (ge == ce) return sgn(need) <= 0;
            const exact::Rational x = need / (ge - ce);
            // clamp(F) >= x if g > c, clamp(F) <= x if g < c, with F = (t - near) / w.
            const bool wantAtLeast = ge > ce;
            if (wantAtLeast ? x <= 0 : x >= 1) return true;
            if (wantAtLeast ? x > 1 : x < 0) return false;
            // F >= x  <=>  t >= near + x w (w > 0), t <= near + x w (w < 0).
            const int s = exact::compare(*exactRay, *depth, n + x * w) * (w > 0 ? 1 : -1);
            return wantAtLeast ? s >= 0 : s <= 0;
        };
        int a = byteLo, b = byteHi;  // v >= a holds
        while (a < b) {
            const int k = a + (b - a + 1) / 2;
            if (atLeast(k))
                a = k;
            else
                b = k - 1;
        }
        out[static_cast<size_t>(i)] = static_cast<uint8_t>(a);
    }
    return out;
}

}  // namespace rt
