// The core interfaces (a primitive, a hit, a ray, a camera) compile without GMP: only the
// files that decide exactly include exact.h. This file fails to build if one of them pulls
// gmpxx.h in again.
#include "raytracer/camera.h"
#include "raytracer/group.h"
#include "raytracer/hit.h"
#include "raytracer/object3d.h"
#include "raytracer/ray.h"

#ifdef __GMP_PLUSPLUS__
#error "a core header includes gmpxx.h"
#endif

#include <gtest/gtest.h>

namespace rt {
namespace {

TEST(CoreHeaders, GroupWithoutGmpHasNoHitOnEmptyScene) {
    Group group(0);
    Hit hit;
    EXPECT_FALSE(group.intersect(Ray(glm::dvec3(0.0), glm::dvec3(0, 0, 1)), hit, 0.0f));
    EXPECT_FALSE(hit.hasHit());
}

}  // namespace
}  // namespace rt
