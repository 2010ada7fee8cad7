#include "raytracer/ray_parameter.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "raytracer/exact.h"
#include "raytracer/object3d.h"

namespace rt {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The point halfway between the float f and the next one up, exact in double: two adjacent
// floats have at most 24 significant bits each, so their sum fits in a double's 53.
double midpointAbove(float f) {
    return (static_cast<double>(f) + static_cast<double>(std::nextafter(f, kInfinity))) / 2;
}

bool hasEvenSignificand(float f) { return (std::bit_cast<uint32_t>(f) & 1u) == 0; }

// The exact t, rounded to nearest (ties to even), by comparing it with the midpoints between
// the floats of [t - margin, t + margin], which holds it: from the float below that interval
// upwards, the first float whose midpoint above lies beyond the exact t is its rounding.
float roundExactly(const Ray& ray, const Hit& hit, float tmin, double t, double margin) {
    const exact::ExactRay exactRay = ray.context().exactSource->exactRay(ray.sample());
    const auto depth = hit.getObject()->exactDepth(exactRay, tmin);
    if (!depth) return static_cast<float>(t);
    float candidate = std::nextafter(static_cast<float>(t - margin), -kInfinity);
    for (; static_cast<double>(candidate) <= t + margin; candidate = std::nextafter(candidate, kInfinity)) {
        const int side = exact::compare(exactRay, *depth, exact::Rational(midpointAbove(candidate)));
        if (side < 0 || (side == 0 && hasEvenSignificand(candidate))) return candidate;
    }
    return candidate;  // the float above t + margin: unreachable while the bound holds
}

}  // namespace

float rayParameterOf(const Ray& ray, const Hit& hit, float tmin) {
    const double t = hit.getT();
    const float rounded = static_cast<float>(t);
    const RayContext& context = ray.context();
    if (!context.arithmetic.exact || !context.exactSource || !std::isfinite(rounded))
        return rounded;
    // The exact t lies within hit.getTError() of t. If that interval, widened by the rounding
    // of the two subtractions below, is strictly inside the float's rounding interval, the
    // float is the exact t's rounding too; else (near a midpoint: rare) decide exactly.
    const double margin = hit.getTError() + std::fabs(t) * 0x1p-52;
    const double below = (static_cast<double>(std::nextafter(rounded, -kInfinity)) + rounded) / 2;
    if (t - below > margin && midpointAbove(rounded) - t > margin) return rounded;
    return roundExactly(ray, hit, tmin, t, margin);
}

}  // namespace rt
