#include "raytracer/plane.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "raytracer/depth_order.h"
#include "raytracer/hit.h"
#include "raytracer/scene_grammar.h"

namespace rt {

Plane::Plane(const SceneVec3& normal, const SceneNumber& offset, const Material* material)
    : Object3D(material), m_offset(offset.value), m_exactOffset(exact::toRational(offset)) {
    for (int i = 0; i < 3; ++i) m_normal[i] = exact::toRational(normal[i]);
    m_normalLength2 = m_normal[0] * m_normal[0] + m_normal[1] * m_normal[1] + m_normal[2] * m_normal[2];
    if (m_normalLength2 == 0) throw std::invalid_argument("plane normal must not be zero");
    // n / |n| at 512 bits, converted: the bound is its measured distance (and 2^-200 of slack).
    double error = 0.0;
    const auto unit = exact::unitVector(m_normal, &error);
    m_unitNormal = glm::dvec3(unit[0], unit[1], unit[2]);
    m_unitNormalError = error * (1 + 4 * kUnitRoundoff) + 0x1p-200;
}

// t = (offset - o.n) / (d.n) with n the unit normal: every input is within its bound of the
// exact one (the ray's from its context, the normal's and the offset's from their rounding),
// and each operation's rounding adds u of its result (robust.h). A divisor that may be zero is
// decided exactly: a parallel ray misses.
std::optional<Bounded> Plane::parameter(const Ray& r, float tmin) const {
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    Bounded dn = exactly(0.0), on = exactly(0.0);
    for (int i = 0; i < 3; ++i) {
        const Bounded n{m_unitNormal[i], m_unitNormalError};
        dn = dn + Bounded{d[i], ctx.directionError} * n;
        on = on + Bounded{o[i], ctx.originError} * n;
    }
    bool grazing = false;  // the divisor's sign was decided exactly; its bound is useless
    if (!dn.certainlyPositive() && !dn.certainlyNegative()) {
        if (ctx.exactSource && ctx.arithmetic.exact) {
            if (!exactDepth(ctx.exactSource->exactRay(r.sample()), tmin)) return std::nullopt;
        }
        if (dn.value == 0) return std::nullopt;  // parallel as far as doubles can tell
        grazing = true;
    }
    Bounded t = grazing ? Bounded{(m_offset - on.value) / dn.value, 0.0}
                        : (Bounded{m_offset, kUnitRoundoff * std::fabs(m_offset)} - on) / dn;
    // A grazing hit's t is a rough value: infinite error sends every decision about it to
    // exact arithmetic (or, without it, to the doubles as they are).
    if (grazing) t.error = std::numeric_limits<double>::infinity();
    return atOrAfterTMin(r, *this, t, tmin);
}

bool Plane::intersect(const Ray& r, Hit& h, float tmin) {
    return recordIfNearer(r, h, parameter(r, tmin), *this, m_material, tmin);
}

// t = (offset |n| - o.n) / (d.n) = -(o.n)/(d.n) + (offset / (d.n)) sqrt(n.n).
std::optional<exact::Depth> Plane::exactDepth(const exact::ExactRay& ray, float tmin) const {
    const exact::Tower& K = ray.field;
    const exact::Vec3& o = ray.origin();
    const exact::Vec3& d = ray.direction();
    exact::Number dn = K.constant(0), on = K.constant(0);
    for (int i = 0; i < 3; ++i) {
        dn = K.add(dn, K.scale(d[i], m_normal[i]));
        on = K.add(on, K.scale(o[i], m_normal[i]));
    }
    if (K.sign(dn) == 0) return std::nullopt;  // parallel: a miss
    const exact::Number inverse = K.inverse(dn);
    exact::Depth depth;
    depth.base = K.scale(K.mul(on, inverse), -1);
    if (const auto root = exact::rationalSqrt(m_normalLength2)) {
        depth.base = K.add(depth.base, K.scale(inverse, m_exactOffset * *root));
        depth.radicand = K.constant(0);
        depth.rootSign = 0;
    } else {
        const exact::Number c = K.scale(inverse, m_exactOffset);  // the root's coefficient
        depth.radicand = K.scale(K.mul(c, c), m_normalLength2);
        depth.rootSign = K.sign(c);
    }
    if (!exact::atOrAfter(ray, depth, tmin)) return std::nullopt;
    return depth;
}

// The scene grammar's rule (scene_grammar.h): a plane, with a nonzero normal.
namespace {

Object3D& parsePlane(SceneParser& in, int) {
    const Token keyword = in.tokens().next();
    const Material* material = in.currentMaterial(keyword);
    in.expectOpen(keyword);
    const Token normalKw = in.expectKeyword("normal");
    const SceneVec3 normal = in.parseVec3(normalKw);
    const Token offsetKw = in.expectKeyword("offset");
    const SceneNumber offset = in.parseNumber(offsetKw);
    in.expectClose(keyword);
    try {
        in.scene().otherObjects.push_back(std::make_unique<Plane>(normal, offset, material));
    } catch (const std::invalid_argument& e) {
        in.fail(normalKw, e.what());
    }
    in.scene().backFacesPossible = true;
    return *in.scene().otherObjects.back();
}

}  // namespace

namespace rules {
extern const ObjectRule plane{"Plane", "plane := Plane { normal V offset N }", parsePlane};
}  // namespace rules

}  // namespace rt
