#include "raytracer/back_faces.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

#include "raytracer/object3d.h"
#include "raytracer/parallel_parts.h"
#include "raytracer/robust.h"
#include "raytracer/scene.h"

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

// Objects per part of a parallel walk: a sphere's test is a few nanoseconds, a thread's start
// up to milliseconds on a virtual machine.
constexpr size_t kObjectsPerPart = 1 << 18;

}  // namespace

bool sphereShowsNoBackFaces(const Viewpoint& viewpoint, const glm::dvec3& c, double r) {
    if (viewpoint.nearerRootCounts) return true;  // its near, outward-facing side
    // |O - C|^2 > R^2 for the exact origin O (o within originError per component), decided
    // in Bounded arithmetic.
    if (!(r >= kSmallestRadius && r <= kLargest)) return false;
    const glm::dvec3& o = viewpoint.origin;
    Bounded ff = exactly(0.0);
    for (int i = 0; i < 3; ++i) {
        if (!(std::fabs(c[i]) <= kLargest) || !(std::fabs(o[i]) <= kLargest)) return false;
        const Bounded f = Bounded{o[i], viewpoint.originError} - Bounded{c[i], kUnitRoundoff * std::fabs(c[i])};
        ff = ff + f * f;
    }
    const Bounded radius{r, kUnitRoundoff * r};
    return (ff - radius * radius).certainlyPositive();
}

bool allShowNoBackFaces(size_t count, const std::function<const Object3D*(size_t)>& objectAt,
                        const Viewpoint& viewpoint) {
    std::atomic<bool> found{false};  // some part met one that may show a back face: all stop
    auto walk = [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const Object3D* object = objectAt(i);
            if (object && !object->showsNoBackFaces(viewpoint)) {
                found.store(true, std::memory_order_relaxed);
                return;
            }
            if ((i & 4095) == 0 && found.load(std::memory_order_relaxed)) return;
        }
    };
    const int parts = preparationParts(count, kObjectsPerPart);
    if (parts == 1) {
        walk(0, count);
    } else {
        runParts(parts, [&](int part) { walk(partBegin(count, parts, part), partBegin(count, parts, part + 1)); });
    }
    return !found.load(std::memory_order_relaxed);
}

bool backFacesPossible(const Scene& scene) {
    if (scene.backFacesPossible || !scene.camera) return true;
    if (!scene.root) return false;  // nothing to hit
    Viewpoint viewpoint;
    // tmin minus infinity: the nearer root counts, wherever the rays start.
    if (scene.camera->getTMin() == -std::numeric_limits<float>::infinity()) {
        viewpoint.nearerRootCounts = true;
        return !scene.root->showsNoBackFaces(viewpoint);
    }
    const std::optional<glm::dvec3> origin = scene.camera->singleViewpoint();
    if (!origin) return true;
    // One of its rays: its context says how its rays are intersected, and the frames of
    // transforms take it (and so the origin) into their object spaces.
    const Ray cameraRay = scene.camera->generateRay(ScreenSample{1, 1, 2});
    const RayContext& ctx = cameraRay.context();
    if (!ctx.arithmetic.exact || !ctx.exactSource || !(ctx.directionError <= kLargestDirectionError)) return true;
    viewpoint.origin = *origin;
    viewpoint.originError = ctx.originError;
    viewpoint.worldRay = &cameraRay;
    return !scene.root->showsNoBackFaces(viewpoint);
}

}  // namespace rt
