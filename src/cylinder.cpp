#include "raytracer/cylinder.h"
#include "raytracer/scene_grammar.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

Cylinder::Cylinder(const SceneVec3& base, const SceneVec3& top, const SceneNumber& radius, const Material* material)
    : CappedQuadricOf<Cylinder>("cylinder", "top", base, top, radius, material) {
    setCaps(m_radius2, m_radius2);
}

// The scene grammar's rule (scene_grammar.h): a closed cylinder from base to top.
namespace {

Object3D& parseCylinder(SceneParser& in, int) {
    const Token keyword = in.tokens().next();
    const Material* material = in.currentMaterial(keyword);
    in.expectOpen(keyword);
    const Token baseKw = in.expectKeyword("base");
    const SceneVec3 base = in.parseVec3(baseKw);
    const Token endKw = in.expectKeyword("top");
    const SceneVec3 end = in.parseVec3(endKw);
    const Token radiusKw = in.expectKeyword("radius");
    const Token radiusToken = in.tokens().peek();
    const SceneNumber radius = in.parseNumber(radiusKw);
    if (!(radius.value > 0))
        in.fail(radiusToken, "cylinder radius must be positive, found " + describe(radiusToken));
    in.expectClose(keyword);
    try {
        in.scene().otherObjects.push_back(std::make_unique<Cylinder>(base, end, radius, material));
    } catch (const std::invalid_argument& e) {
        in.fail(endKw, e.what());
    }
    in.scene().backFacesPossible = true;
    return *in.scene().otherObjects.back();
}

}  // namespace

namespace rules {
extern const ObjectRule cylinder{"Cylinder", "cylinder := Cylinder { base V top V radius N }", parseCylinder};
}  // namespace rules

}  // namespace rt
