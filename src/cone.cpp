#include "raytracer/cone.h"
#include "raytracer/scene_grammar.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

Cone::Cone(const SceneVec3& base, const SceneVec3& apex, const SceneNumber& radius, const Material* material)
    : CappedQuadricOf<Cone>("cone", "apex", base, apex, radius, false, material) {}

// The scene grammar's rule (scene_grammar.h): a closed cone from its base disc to the apex.
namespace {

Object3D& parseCone(SceneParser& in, int) {
    return parseCappedQuadric(in, "apex", "cone",
                              [](const SceneVec3& base, const SceneVec3& end, const SceneNumber& radius,
                                 const Material* material) -> std::unique_ptr<Object3D> {
                                  return std::make_unique<Cone>(base, end, radius, material);
                              });
}

}  // namespace

namespace rules {
extern const ObjectRule cone{"Cone", "cone := Cone { base V apex V radius N }", parseCone};
}  // namespace rules

}  // namespace rt
