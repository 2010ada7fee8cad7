#pragma once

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
    // Intersections before this ray parameter do not count.
    virtual float getTMin() const = 0;
    // The unit direction the camera looks along (d of its basis): distances from the image
    // plane are measured along it (fog).
    virtual glm::dvec3 viewDirection() const = 0;
    // How the rays it makes are intersected (the default is exact).
    virtual void setIntersectionMethod(IntersectionMethod method) = 0;
};

}  // namespace rt
