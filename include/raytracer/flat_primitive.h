#pragma once

#include <cstdint>
#include <vector>

#include "raytracer/bounding_box.h"

namespace rt {

class Object3D;
class Sphere;

// A primitive below a group once the group is flattened, as its acceleration structures
// index it.
// 16 bytes (a million spheres' list is 16 MB, not 24): a sphere is the object itself, so a
// flag says so rather than a second pointer.
struct FlatPrimitive {
    Object3D* object = nullptr;
    uint32_t order = 0;     // depth-first index below the group: ties go to the lowest
    bool isSphere = false;  // object is a Sphere
    // The object as a sphere, or null if it is none: no virtual call (defined in sphere.h,
    // which any caller that reads the sphere includes).
    const Sphere* sphere() const;
};

// Every primitive below a group, flattened, as its accelerators (accelerator.h) see them.
struct FlatPrimitives {
    std::vector<FlatPrimitive> list;  // depth-first
    // Primitives that reach to infinity (planes): no accelerator can place them, so every ray
    // tests them, after the accelerator's walk (ties still go to the earlier one).
    std::vector<uint32_t> unbounded;
    BoundingBox bounds;  // of the bounded primitives
};

}  // namespace rt
