#include "raytracer/cylinder.h"
#include "raytracer/scene_grammar.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

Cylinder::Cylinder(const SceneVec3& base, const SceneVec3& top, const SceneNumber& radius, const Material* material)
    : CappedQuadricOf<Cylinder>("cylinder", "top", base, top, radius, true, material) {}

// The scene grammar's rule (scene_grammar.h): a closed cylinder from base to top.
namespace {

Object3D& parseCylinder(SceneParser& in, int) {
    return parseCappedQuadric(in, "top", "cylinder",
                              [](const SceneVec3& base, const SceneVec3& end, const SceneNumber& radius,
                                 const Material* material) -> std::unique_ptr<Object3D> {
                                  return std::make_unique<Cylinder>(base, end, radius, material);
                              });
}

}  // namespace

namespace rules {
extern const ObjectRule cylinder{"Cylinder", "cylinder := Cylinder { base V top V radius N }", parseCylinder};
}  // namespace rules

}  // namespace rt
