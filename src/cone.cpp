#include "raytracer/cone.h"
#include "raytracer/scene_grammar.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

Cone::Cone(const SceneVec3& base, const SceneVec3& apex, const SceneNumber& radius, const Material* material)
    : CappedQuadricOf<Cone>("cone", "apex", base, apex, radius, material) {
    setCaps(m_radius2, exact::Rational(-1));
}

// The scene grammar's rule (scene_grammar.h): a closed cone from its base disc to the apex.
namespace {

Object3D& parseCone(SceneParser& in, int) {
    const Token keyword = in.tokens().next();
    const Material* material = in.currentMaterial(keyword);
    in.expectOpen(keyword);
    const Token baseKw = in.expectKeyword("base");
    const SceneVec3 base = in.parseVec3(baseKw);
    const Token endKw = in.expectKeyword("apex");
    const SceneVec3 end = in.parseVec3(endKw);
    const Token radiusKw = in.expectKeyword("radius");
    const Token radiusToken = in.tokens().peek();
    const SceneNumber radius = in.parseNumber(radiusKw);
    if (!(radius.value > 0))
        in.fail(radiusToken, "cone radius must be positive, found " + describe(radiusToken));
    in.expectClose(keyword);
    try {
        in.scene().otherObjects.push_back(std::make_unique<Cone>(base, end, radius, material));
    } catch (const std::invalid_argument& e) {
        in.fail(endKw, e.what());
    }
    in.scene().backFacesPossible = true;
    return *in.scene().otherObjects.back();
}

}  // namespace

namespace rules {
extern const ObjectRule cone{"Cone", "cone := Cone { base V apex V radius N }", parseCone};
}  // namespace rules

}  // namespace rt
