#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "raytracer/ray_arithmetic.h"

namespace rt {

namespace exact {
class RaySource;
}

// The exact screen point a ray was generated for: (xNumerator / denominator,
// yNumerator / denominator), with (0,0) the bottom-left and (1,1) the top-right corner.
struct ScreenSample {
    int64_t xNumerator = 0;
    int64_t yNumerator = 0;
    int64_t denominator = 1;
};

// Rays that all share one direction, with origins origin + u axisU + v axisV in a plane
// (an orthographic camera's). Groups exploit it: each object projects to a disc in that plane.
// Such rays carry their (u, v) (Ray::planeU, planeV).
struct ParallelRays {
    glm::dvec3 direction{0.0};
    glm::dvec3 planeOrigin{0.0};
    glm::dvec3 axisU{0.0};
    glm::dvec3 axisV{0.0};
    double basisError = 0.0;  // per component, of direction, axisU and axisV
    double extent = 0.0;      // |u|, |v| <= extent for every ray
    // The side of the square of origins: screen point (x, y) starts at u = (x - 1/2) size,
    // v = (y - 1/2) size (parallelRay, camera.h).
    double size = 0.0;
};

// What all rays of one render share: how they are intersected, how far the computed origin
// and direction may be from the exact ones, and who can rebuild a ray exactly.
struct RayContext {
    RayArithmetic arithmetic;  // by default the robust formula in double
    double originError = 0.0;     // per component, |origin - exact origin| <= originError
    double directionError = 0.0;  // per component, for the (unit) direction
    const exact::RaySource* exactSource = nullptr;  // null: the doubles are the exact ray
    const ParallelRays* parallel = nullptr;         // null: directions vary
    // Whether every direction is exactly a unit vector (a camera's); a Transform's object
    // space keeps M^-1 d unnormalised, so that its t is the world's.
    bool unitDirection = true;
    // Tells contexts apart for structures built for one (an address may be reused by a new
    // camera); a camera draws a new one whenever its rays change. 0: never cached.
    uint64_t id = 0;
};

// A process-wide fresh RayContext::id.
uint64_t newRayContextId();

// A ray origin + t * direction. Rays made by hand are exact as given and intersected with
// the robust method; rays made by a camera carry its context and their screen sample.
class Ray {
public:
    Ray(const glm::dvec3& origin, const glm::dvec3& direction)
        : m_origin(origin), m_direction(direction) {}
    // A camera's ray of a context whose rays are not parallel.
    Ray(const glm::dvec3& origin, const glm::dvec3& direction, const RayContext& context,
        ScreenSample sample)
        : m_origin(origin), m_direction(direction), m_context(&context), m_sample(sample) {}
    // A camera's ray of a context with parallel rays, given by its plane coordinates, each
    // within gamma(4) of its magnitude of the exact ones: its origin, planeOrigin + planeU
    // axisU + planeV axisV (ParallelRays), is worked out when first asked for. Most rays that
    // a group's plane grid decides never need it.
    Ray(const glm::dvec3& direction, const RayContext& context, ScreenSample sample, double planeU,
        double planeV)
        : m_direction(direction), m_context(&context), m_sample(sample), m_planeU(planeU),
          m_planeV(planeV), m_originKnown(false) {}

    const glm::dvec3& getOrigin() const {
        if (!m_originKnown) {
            const ParallelRays& p = *m_context->parallel;
            m_origin = p.planeOrigin + m_planeU * p.axisU + m_planeV * p.axisV;
            m_originKnown = true;
        }
        return m_origin;
    }
    const glm::dvec3& getDirection() const { return m_direction; }
    glm::dvec3 pointAtParameter(double t) const { return getOrigin() + t * m_direction; }
    const RayContext& context() const { return *m_context; }
    const ScreenSample& sample() const { return m_sample; }
    double planeU() const { return m_planeU; }
    double planeV() const { return m_planeV; }

private:
    static const RayContext kExactAsGiven;
    mutable glm::dvec3 m_origin{0.0};  // a cache, for rays given by plane coordinates
    glm::dvec3 m_direction;
    const RayContext* m_context = &kExactAsGiven;
    ScreenSample m_sample;
    double m_planeU = 0.0;
    double m_planeV = 0.0;
    mutable bool m_originKnown = true;
};

inline const RayContext Ray::kExactAsGiven{};

}  // namespace rt
