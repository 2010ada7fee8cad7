#include "raytracer/object3d.h"

#include "raytracer/exact.h"
#include "raytracer/flattening.h"

namespace rt {

std::optional<exact::Depth> Object3D::exactDepth(const exact::ExactRay&, float) const {
    return std::nullopt;
}

void Object3D::appendPrimitives(Flattening& into) { into.addPrimitive(*this); }

}  // namespace rt
