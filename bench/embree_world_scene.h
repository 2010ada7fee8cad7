// The Embree baseline's scene for the paths beyond assignment 1: either camera,
// spheres, triangle meshes, cylinders and cones, and spheres inside Transforms.
//
// Everything is stored relative to the camera centre (subtracted in double): a float
// record then errs relative to its distance from the camera, not from the origin. The
// double copies are kept so that the depth of the primitive Embree found can be worked
// out again in double, as our renderer's double methods would.
//
// Flat-shaded scenes only (no Lights, no Fog), as the benchmark's scenes are: each
// pixel is its material's colour. Lenient, like embree_scene.h: valid scenes only.

#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "embree_scene.h"
#include "embree_world.h"

namespace embree_world {

using embree_baseline::BgrBytes;

using Vec3 = embree_baseline::Vec3d;

enum class CameraKind { Orthographic, Perspective };

struct WorldCamera {
    CameraKind kind = CameraKind::Orthographic;
    Vec3 center;                    // world position; everything else is relative to it
    Vec3 horizontal, up, direction;  // orthonormal, as in our renderer
    double size = 1;                // orthographic
    double tanHalfAngle = 1;        // perspective: tan(angle / 2)
};

struct Sphere {
    double x, y, z, r;  // relative to the camera centre (world spheres) or object space
};

// A closed cylinder (r1 == r0) or cone (r1 == 0): discs of radius r0 at `base` and r1 at
// base + height * axis, axis a unit vector.
struct CappedCone {
    Vec3 base, axis;
    double height, r0, r1;
};

struct Mesh {
    std::vector<double> vertices;   // x, y, z relative to the camera centre
    std::vector<uint32_t> indices;  // three per triangle, 0-based
    uint32_t material = 0;
};

// The spheres of one Group inside Transforms: `objectSpheres[first, first + count)`,
// under one composed affine map (rows of a 3x4 matrix, world relative to the camera
// centre from object space) and its inverse.
struct TransformedGroup {
    double toWorld[12];
    double toObject[12];
    uint32_t first = 0, count = 0;
};

struct WorldScene {
    WorldCamera camera;
    BgrBytes background{127, 127, 127};
    std::vector<BgrBytes> materials;
    std::vector<Sphere> spheres;
    std::vector<uint32_t> sphereMaterial;
    std::vector<CappedCone> cones;
    std::vector<uint32_t> coneMaterial;
    std::vector<Mesh> meshes;
    std::vector<TransformedGroup> groups;
    std::vector<Sphere> objectSpheres;
    std::vector<uint32_t> objectSphereMaterial;
};

// True if the file needs this reader: a perspective camera, a mesh, a transform, a
// cylinder, a cone. (Plain orthographic sphere scenes go to embree_scene.h.)
bool needsWorldReader(const std::string& path);

// Reads the scene (in parallel chunks where no Transform nests, and the .obj files in
// parallel chunks); on failure prints a one-line error and exits with status 1.
WorldScene readWorldScene(const std::string& path, int threads);

}  // namespace embree_world
