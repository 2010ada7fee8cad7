#include "raytracer/back_faces.h"

#include <cmath>
#include <limits>

#include "raytracer/perspective_camera.h"
#include "raytracer/robust.h"
#include "raytracer/scene.h"
#include "raytracer/sphere.h"

namespace rt {

namespace {

// Coordinates and radii within [2^-800, 2^100] (the radius) and below 2^100 (the rest) keep
// every bound of the sphere test and of Sphere::normalError finite: t and its error stay
// below about 2^110, and dividing by the radius below 2^910.
constexpr double kLargest = 0x1p100;
constexpr double kSmallestRadius = 0x1p-800;

// Whether the exact origin O (o within originError per component) lies strictly outside the
// exact sphere, |O - C|^2 > R^2, decided in Bounded arithmetic (c and r the doubles nearest
// the scene's decimals, within u of them); false where it cannot tell.
bool certainlyOutside(const glm::dvec3& o, double originError, const Sphere& sphere) {
    const glm::dvec3& c = sphere.getCenter();
    const double r = sphere.getRadius();
    if (!(r >= kSmallestRadius && r <= kLargest)) return false;
    Bounded ff = exactly(0.0);
    for (int i = 0; i < 3; ++i) {
        if (!(std::fabs(c[i]) <= kLargest)) return false;
        const Bounded f = Bounded{o[i], originError} - Bounded{c[i], kUnitRoundoff * std::fabs(c[i])};
        ff = ff + f * f;
    }
    const Bounded radius{r, kUnitRoundoff * r};
    return (ff - radius * radius).certainlyPositive();
}

}  // namespace

bool backFacesPossible(const Scene& scene) {
    if (scene.backFacesPossible || !scene.camera) return true;
    if (scene.camera->getTMin() == -std::numeric_limits<float>::infinity()) return false;
    const auto* perspective = dynamic_cast<const PerspectiveCamera*>(scene.camera.get());
    if (!perspective) return true;
    const RayContext& ctx = perspective->context();
    if (!ctx.arithmetic.exact || !ctx.exactSource) return true;
    const glm::dvec3& o = perspective->centerDouble();
    for (int i = 0; i < 3; ++i)
        if (!(std::fabs(o[i]) <= kLargest)) return true;
    for (const Sphere& sphere : scene.spheres)
        if (!certainlyOutside(o, ctx.originError, sphere)) return true;
    for (const auto& run : scene.sphereRuns)
        for (const Sphere& sphere : run)
            if (!certainlyOutside(o, ctx.originError, sphere)) return true;
    return false;
}

}  // namespace rt
