#include "raytracer/object3d.h"

#include "raytracer/exact.h"
#include "raytracer/exact_normal.h"
#include "raytracer/flattening.h"

namespace rt {

std::optional<exact::Depth> Object3D::exactDepth(const exact::ExactRay&, float) const {
    return std::nullopt;
}

std::optional<exact::NormalVector> Object3D::exactNormal(const exact::ExactRay&, const exact::ExactHit&,
                                                        float) const {
    return std::nullopt;
}

void Object3D::appendPrimitives(Flattening& into) { into.addPrimitive(*this); }

}  // namespace rt
