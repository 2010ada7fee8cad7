#include "raytracer/back_faces.h"

#include <cmath>
#include <deque>
#include <limits>
#include <typeinfo>

#include "raytracer/group.h"
#include "raytracer/perspective_camera.h"
#include "raytracer/robust.h"
#include "raytracer/scene.h"
#include "raytracer/sphere.h"
#include "raytracer/transform.h"

namespace rt {

namespace {

// Coordinates and radii within [2^-500, 2^100] (the radius) and below 2^100 (the rest) keep
// every bound of the sphere test and of Sphere::normalError finite: in the world t and its
// error stay below about 2^110; in an object space of a well-conditioned frame (|d| within
// [2^-41, 2^42], 1 / |d|^2 below 2^81) the discriminant's bounds below 2^620, so t's error
// times |d| below 2^360; divided by the radius, below 2^860.
constexpr double kLargest = 0x1p100;
constexpr double kSmallestRadius = 0x1p-500;
// The largest world direction error for which TransformFrame::wellConditioned answers.
constexpr double kLargestDirectionError = 0x1p-30;

// Whether the exact origin O (o within originError per component) lies strictly outside the
// exact sphere, |O - C|^2 > R^2, decided in Bounded arithmetic (c and r the doubles nearest
// the scene's decimals, within u of them); false where it cannot tell.
bool certainlyOutside(const glm::dvec3& o, double originError, const Sphere& sphere) {
    const glm::dvec3& c = sphere.getCenter();
    const double r = sphere.getRadius();
    if (!(r >= kSmallestRadius && r <= kLargest)) return false;
    Bounded ff = exactly(0.0);
    for (int i = 0; i < 3; ++i) {
        if (!(std::fabs(c[i]) <= kLargest) || !(std::fabs(o[i]) <= kLargest)) return false;
        const Bounded f = Bounded{o[i], originError} - Bounded{c[i], kUnitRoundoff * std::fabs(c[i])};
        ff = ff + f * f;
    }
    const Bounded radius{r, kUnitRoundoff * r};
    return (ff - radius * radius).certainlyPositive();
}

// The camera's origin as an object space below transforms sees it.
struct OriginIn {
    const TransformFrame* frame;  // null: the world
    glm::dvec3 origin;
    double originError;
};

// Whether every primitive below object is a sphere the origin is certainly outside of, in
// its own object space (a Transform's frame composed with those above it, as the flattening
// composes them: kept in frames), through frames well conditioned. Facing survives the
// matrix: with d' = M^-1 d and n = (M^-1)^T n', d.n = d'.n'.
bool onlyOutsidesOfSpheres(const Object3D& object, const OriginIn& at, const Ray& cameraRay,
                           std::deque<TransformFrame>& frames) {
    if (typeid(object) == typeid(Sphere)) return certainlyOutside(at.origin, at.originError, static_cast<const Sphere&>(object));
    if (typeid(object) == typeid(Group)) {
        const auto& group = static_cast<const Group&>(object);
        for (int i = 0; i < group.getNumObjects(); ++i)
            if (const Object3D* child = group.getObject(i); child && !onlyOutsidesOfSpheres(*child, at, cameraRay, frames))
                return false;
        return true;
    }
    if (typeid(object) == typeid(Transform)) {
        const auto& transform = static_cast<const Transform&>(object);
        const TransformFrame& frame = at.frame ? frames.emplace_back(*at.frame, transform.frame()) : transform.frame();
        if (!frame.wellConditioned() || !transform.child()) return false;
        TransformFrame::ObjectSpace space;
        const Ray inside = frame.objectRay(cameraRay, space);
        const OriginIn below{&frame, inside.getOrigin(), space.context.originError};
        return onlyOutsidesOfSpheres(*transform.child(), below, cameraRay, frames);
    }
    return false;  // a group or transform is all a scene without the flag holds besides spheres
}

}  // namespace

bool backFacesPossible(const Scene& scene) {
    if (scene.backFacesPossible || !scene.camera) return true;
    bool transforms = false;
    for (const auto& object : scene.otherObjects) transforms = transforms || typeid(*object) == typeid(Transform);
    // tmin minus infinity: the nearer root counts. (Below a Transform the normal is shaded
    // as before, from its bound.)
    if (scene.camera->getTMin() == -std::numeric_limits<float>::infinity()) return transforms;
    const auto* perspective = dynamic_cast<const PerspectiveCamera*>(scene.camera.get());
    if (!perspective) return true;
    const RayContext& ctx = perspective->context();
    if (!ctx.arithmetic.exact || !ctx.exactSource || !(ctx.directionError <= kLargestDirectionError)) return true;
    const glm::dvec3& o = perspective->centerDouble();
    if (transforms) {
        if (!scene.root) return true;
        std::deque<TransformFrame> frames;
        const Ray cameraRay = perspective->generateRay(ScreenSample{1, 1, 2});
        return !onlyOutsidesOfSpheres(*scene.root, OriginIn{nullptr, o, ctx.originError}, cameraRay, frames);
    }
    for (const Sphere& sphere : scene.spheres)
        if (!certainlyOutside(o, ctx.originError, sphere)) return true;
    for (const auto& run : scene.sphereRuns)
        for (const Sphere& sphere : run)
            if (!certainlyOutside(o, ctx.originError, sphere)) return true;
    return false;
}

}  // namespace rt
