// The Embree baseline for the paths beyond assignment 1 (embree_world_scene.h): either
// camera, spheres, Embree's own triangles for meshes, cylinders and cones, spheres in
// Transforms; rtcIntersect16 packets over 4x4 tiles, bands of rows in parallel (TBB),
// each band written to both images as soon as it is done. How each kind of primitive is
// given to Embree, and why, is in embree_world.cpp.

#pragma once

#include <embree3/rtcore.h>

#include <string>

namespace embree_world {

enum class SphereGeometry { User, SpherePoint };
enum class TransformMode { Instance, Flatten };
enum class QuadricMode { User, Tessellate };

struct WorldOptions {
    std::string input, output, depthOutput;
    int width = 0, height = 0;
    double dmin = 0, dmax = 1;
    int threads = 1;
    bool stats = false;
    bool sort = true;  // Morton order of user-geometry records
    RTCBuildQuality quality = RTC_BUILD_QUALITY_LOW;
    SphereGeometry spheres = SphereGeometry::User;
    TransformMode transforms = TransformMode::Flatten;  // measured faster than instances
    QuadricMode quadrics = QuadricMode::User;
    int segments = 16;  // around a tessellated cylinder or cone
};

// Renders the scene; exits on failure. Returns normally after printing -stats.
void renderWorld(const WorldOptions& options);

}  // namespace embree_world
