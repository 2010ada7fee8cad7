#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "raytracer/ray.h"

namespace rt {

// Turns a screen point, (0,0) bottom-left to (1,1) top-right, into a ray. A camera knows
// nothing of pixels.
class Camera {
public:
    virtual ~Camera() = default;
    virtual Ray generateRay(glm::vec2 point) = 0;
    // The same for an exactly given screen point; the ray remembers it, so decisions floating
    // point cannot make can be made exactly.
    virtual Ray generateRay(const ScreenSample& sample) const = 0;
    // generateRay for n samples, appended to out in order (a camera tile); a camera may make
    // them together, the same rays to the bit.
    virtual void generateRays(const ScreenSample* samples, int n, std::vector<Ray>& out) const {
        for (int k = 0; k < n; ++k) out.push_back(generateRay(samples[k]));
    }
    // Intersections before this ray parameter do not count.
    virtual float getTMin() const = 0;
    // The unit direction the camera looks along (d of its basis): distances from the image
    // plane are measured along it (fog).
    virtual glm::dvec3 viewDirection() const = 0;
    // How the rays it makes are intersected (the default is exact).
    virtual void setArithmetic(const RayArithmetic& arithmetic) = 0;
    // The context of its rays if they are all parallel (RayContext::parallel set), whose rays
    // parallelRay then makes from the context alone, with no virtual call; else null.
    virtual const RayContext* parallelRayContext() const { return nullptr; }
    // The one point every ray it makes starts from (within its rays' originError of the exact
    // one), if there is one: a perspective camera's centre. Else nullopt (the default).
    virtual std::optional<glm::dvec3> singleViewpoint() const { return std::nullopt; }
};

// The ray of a context with parallel rays for an exact screen point. u = (x - 1/2) size with
// x = xNumerator / denominator, evaluated as ((2 xNumerator - denominator) size) /
// (2 denominator): the integer part is exact (the numbers are far below 2^53), so u has two
// roundings plus size's own, |u' - u| <= gamma(3)|u|. (Computing size / (2 denominator) first
// rounds twice as well; it saves a division per ray.) Inline, so that a render loop inlines it.
// The two steps apart, for a loop over many samples of one denominator (a row of pixels),
// which works the scale out once: the same doubles.
inline double parallelRayScale(const ParallelRays& p, int64_t denominator) {
    return p.size / static_cast<double>(2 * denominator);
}
inline double parallelRayCoordinate(int64_t numerator, int64_t denominator, double scale) {
    return static_cast<double>(2 * numerator - denominator) * scale;
}
inline Ray parallelRay(const RayContext& context, const ScreenSample& s) {
    const ParallelRays& p = *context.parallel;
    const double scale = parallelRayScale(p, s.denominator);
    // The origin planeOrigin + u axisU + v axisV, worked out when asked for.
    return Ray(p.direction, context, s, parallelRayCoordinate(s.xNumerator, s.denominator, scale),
               parallelRayCoordinate(s.yNumerator, s.denominator, scale));
}

}  // namespace rt
