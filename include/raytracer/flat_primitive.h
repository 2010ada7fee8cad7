#pragma once

#include <cstdint>

namespace rt {

class Object3D;
class Sphere;

// A primitive below a group once the group is flattened, as its acceleration structures
// index it.
struct FlatPrimitive {
    Object3D* object = nullptr;
    const Sphere* sphere = nullptr;  // the same object when it is a sphere: no virtual call
    uint32_t order = 0;              // depth-first index below the group: ties go to the lowest
};

}  // namespace rt
