// The Embree baseline's scene: what it reads from a scene file, already in the
// camera's frame.
//
// The baseline renders valid scenes only (the renderer under test does the
// validation), so the reader is lenient: it knows the grammar of
// shared/conformance/assignment1/README.md, the defaults of our parser (no
// Background: grey 0.5; a material without diffuseColor: white; `Material` or
// `PhongMaterial`), and stops with a one-line error only where it cannot go on.

#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace embree_baseline {

struct Vec3d {
    double x = 0, y = 0, z = 0;
};

// One sphere in the camera's frame: x along `horizontal`, y along `up`, z along the
// viewing direction, all relative to the camera centre. The subtraction and the
// rotation are done in double and rounded to float once, so the rounding error is
// relative to the distance from the camera, not to the distance from the origin.
// The layout is Embree's RTC_FORMAT_FLOAT4 (x, y, z, radius) for SPHERE_POINT.
struct CameraSphere {
    float x, y, z, r;
};

struct BgrBytes {
    uint8_t b, g, r;
};

struct CameraFrame {
    Vec3d center;
    Vec3d horizontal, up, direction;  // orthonormal, as in the conformance README
    double size = 1;
};

struct SceneDescription {
    CameraFrame camera;
    BgrBytes background{127, 127, 127};  // grey 0.5 unless the scene says otherwise
    std::vector<BgrBytes> materials;     // int(255 c) of each material's diffuse colour
    std::vector<CameraSphere> spheres;   // every group flattened in file order
    std::vector<uint32_t> sphereMaterial;  // index into `materials`, one per sphere
    // The largest r - z over the spheres (z along the view): how far behind the camera
    // plane the farthest-back sphere surface reaches; -infinity without spheres.
    double farthestBehind = 0;
    double largestRadius = 0;
};

// Reads the scene with `threads` workers; on failure prints a one-line error and
// exits with status 1.
SceneDescription readScene(const std::string& path, int threads);

}  // namespace embree_baseline
