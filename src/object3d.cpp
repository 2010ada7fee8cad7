#include "raytracer/object3d.h"

#include "raytracer/exact.h"

namespace rt {

std::optional<exact::Depth> Object3D::exactDepth(const exact::ExactRay&, float) const {
    return std::nullopt;
}

}  // namespace rt
