#include "raytracer/fog.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>

#include "raytracer/exact_shading.h"
#include "raytracer/object3d.h"
#include "raytracer/robust.h"
#include "raytracer/shading.h"

namespace rt {

namespace {

int clampedFloor(double v) {
    if (!(v >= 0)) return 0;
    if (v >= 255) return 255;
    return static_cast<int>(v);
}

Bounded nearest(double v) { return Bounded{v, kUnitRoundoff * std::fabs(v)}; }

}  // namespace

std::array<uint8_t, 3> Fog::bytes(const Shader& shader, bool needNormal, const Ray& ray, const Hit& hit,
                                  const glm::dvec3& normal, LazyExactHit& exactHit,
                                  const glm::dvec3& viewDirection) const {
    const RayContext& ctx = ray.context();
    const Material& material = *hit.getMaterial();
    const bool exactShading = exactHit.exactShading();
    const bool flat = !needNormal || shader.isFlat();
    // A flat colour needs only the exact depth; a shaded one the exact normal too.
    const bool exactPossible = exactHit.exactRay() && (flat || exactShading);

    // The surface's colour in Bounded arithmetic (infinite bounds where the filter cannot say:
    // then every byte is decided exactly, or from the doubles without an exact ray).
    bool flipped = false, black = false;
    std::optional<std::array<Bounded, 3>> surface;
    if (!needNormal) {
        const glm::dvec3& k = material.diffuse().precise;
        surface = std::array<Bounded, 3>{nearest(k.x), nearest(k.y), nearest(k.z)};
    } else if (exactShading) {
        surface = shader.filteredSurface(ray, hit, normal, exactHit, flipped, black);
    } else {
        black = shader.paintsBlack(ray, hit, normal, exactHit);
        const glm::dvec3 c = shader.color(material, normal, ray.getDirection());
        surface = std::array<Bounded, 3>{nearest(c.x), nearest(c.y), nearest(c.z)};
    }
    if (!surface) {
        const glm::dvec3 c = shader.color(material, normal, ray.getDirection());
        const double inf = std::numeric_limits<double>::infinity();
        surface = std::array<Bounded, 3>{Bounded{c.x, inf}, Bounded{c.y, inf}, Bounded{c.z, inf}};
    }

    // f in Bounded arithmetic, clamped to [0, 1].
    const bool parallel = ctx.parallel != nullptr;  // z = t exactly
    Bounded z{hit.getT(), hit.getTError()};
    if (!parallel) {
        const double cosine = glm::dot(ray.getDirection(), viewDirection);
        z = z * Bounded{cosine, roundBoundUp(4 * ctx.directionError + gamma(4))};
    }
    const Bounded nearB = nearest(near.value);
    const Bounded width = nearest(far.value) - nearB;
    Bounded f{0.5, std::numeric_limits<double>::infinity()};
    if (width.certainlyPositive() || width.certainlyNegative()) f = (z - nearB) / width;
    double lo = std::clamp(f.value - f.error, 0.0, 1.0), hi = std::clamp(f.value + f.error, 0.0, 1.0);
    if (std::isnan(lo) || std::isnan(hi)) lo = 0, hi = 1;
    const Bounded fc{(lo + hi) / 2, roundBoundUp((hi - lo) / 2)};
    // The doubles' own f, for bytes no exact decision reaches: not the middle of the interval,
    // which for a t without a bound (an exact fallback's) is 1/2 whatever the distance.
    const double fPlain = std::isnan(f.value) ? fc.value : std::clamp(f.value, 0.0, 1.0);

    std::array<int, 3> byteLo{}, byteHi{};
    std::array<uint8_t, 3> out{};
    bool decided = true;
    for (size_t i = 0; i < 3; ++i) {
        const Bounded& c = (*surface)[i];
        const Bounded g = nearest(color.precise[static_cast<int>(i)]);
        const Bounded v = exactly(255.0) * (c + fc * (g - c));
        // An unbounded surface colour (the filter could not say) makes the bound infinite or,
        // through 0 * infinity, NaN: then nothing is known, not the byte NaN truncates to.
        const bool bounded = std::isfinite(v.value) && std::isfinite(v.error);
        byteLo[i] = bounded ? clampedFloor(v.value - v.error) : 0;
        byteHi[i] = bounded ? clampedFloor(v.value + v.error) : 255;
        // The doubles' own answer, for a byte no exact decision reaches.
        const double plain = 255.0 * (c.value + fPlain * (g.value - c.value));
        out[i] = static_cast<uint8_t>(byteLo[i] == byteHi[i] ? byteLo[i] : clampedFloor(plain));
        decided = decided && byteLo[i] == byteHi[i];
    }
    if (decided || !exactPossible) return out;

    // Exactly: the surface colour (an exact colour of the shader's, or a constant), z in the
    // hit's field, and f decided piece by piece.
    const exact::ExactHit* h = exactHit.hit();
    if (!h) return out;
    std::optional<ExactColor> exactSurface;
    if (needNormal && !black && !flat) {
        exactSurface = shader.exactColorOf(material, exactHit, flipped);
        if (!exactSurface) return out;
    } else {
        exactSurface.emplace();
        exactSurface->field = h->field;
        for (size_t j = 0; j < 3; ++j)
            exactSurface->algebraic[j] = h->field.constant(black ? exact::Rational(0) : material.diffuse().exact[j]);
    }
    const exact::Tower& G = exactSurface->field;
    exact::Number zExact = G.lift(h->t);
    if (!parallel) {
        const exact::ExactRay exactRay = ctx.exactSource->exactRay(ray.sample());
        const auto view = ctx.exactSource->exactViewDirection(exactRay);
        if (!view) return out;
        exact::Vec3 v, d;
        for (size_t i = 0; i < 3; ++i) {
            v[i] = G.lift((*view)[i]);
            d[i] = G.lift(h->direction[i]);
        }
        zExact = G.mul(zExact, exact::dot(G, v, d));
    }
    // F = (z - near) / w, then clamped to [0, 1].
    const exact::Rational n = exact::toRational(near), w = exact::toRational(far) - n;
    exact::Number fExact = G.scale(G.sub(zExact, G.constant(n)), 1 / w);
    if (G.sign(fExact) <= 0)
        fExact = G.constant(0);
    else if (G.sign(G.sub(fExact, G.constant(1))) >= 0)
        fExact = G.constant(1);
    const exact::Number beta = G.sub(G.constant(1), fExact);
    for (size_t j = 0; j < 3; ++j) {
        if (byteLo[j] == byteHi[j]) continue;
        // value - m/255 = (1 - f) c + f g - m/255: alpha + beta * (the surface's powers).
        const exact::Number base = G.add(G.mul(beta, exactSurface->algebraic[j]), G.scale(fExact, color.exact[j]));
        out[j] = static_cast<uint8_t>(largestSatisfying(byteLo[j], byteHi[j], [&](int m) {
            if (m <= 0) return true;
            return signOfChannel(*exactSurface, static_cast<int>(j), G.sub(base, G.constant(byteBoundary(m))), beta) >= 0;
        }));
    }
    return out;
}

}  // namespace rt
