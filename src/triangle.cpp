#include "raytracer/triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "raytracer/depth_order.h"
#include "raytracer/hit.h"
#include "raytracer/scene_grammar.h"

namespace rt {

Triangle::Triangle(const SceneVec3& a, const SceneVec3& b, const SceneVec3& c, const Material* material)
    : Object3D(material) {
    const SceneVec3* v[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
            m_vertex[k][i] = (*v[k])[i].value;
            m_exactVertex[k][i] = exact::toRational((*v[k])[i]);
        }
    exact::Rational e1[3], e2[3];
    for (int i = 0; i < 3; ++i) {
        e1[i] = m_exactVertex[1][i] - m_exactVertex[0][i];
        e2[i] = m_exactVertex[2][i] - m_exactVertex[0][i];
    }
    m_exactNormal[0] = e1[1] * e2[2] - e1[2] * e2[1];
    m_exactNormal[1] = e1[2] * e2[0] - e1[0] * e2[2];
    m_exactNormal[2] = e1[0] * e2[1] - e1[1] * e2[0];
    m_degenerate = m_exactNormal[0] == 0 && m_exactNormal[1] == 0 && m_exactNormal[2] == 0;
    double error = 0.0;
    for (int i = 0; i < 3; ++i) {
        m_normal[i] = m_exactNormal[i].get_d();  // truncated: within 2u
        error = std::max(error, 2 * kUnitRoundoff * std::fabs(m_normal[i]));
    }
    m_normalError = roundBoundUp(error) + kUnderflowSlack;
    if (m_degenerate) {
        m_unitNormal = glm::dvec3(0.0);
    } else {
        const auto unit = exact::unitVector(m_exactNormal);
        m_unitNormal = glm::dvec3(unit[0], unit[1], unit[2]);
        // Each coordinate (at most 1) is its 512-bit value truncated, within 2u, plus slack for
        // that value's own error: a bound known without measuring it (a mesh has millions).
        m_unitNormalError = roundBoundUp(2 * kUnitRoundoff) + 0x1p-200;
    }
}

BoundingBox Triangle::boundingBox() const {
    BoundingBox box;
    for (int i = 0; i < 3; ++i) {
        const double lo = std::min({m_vertex[0][i], m_vertex[1][i], m_vertex[2][i]});
        const double hi = std::max({m_vertex[0][i], m_vertex[1][i], m_vertex[2][i]});
        // Rounded vertices: widen by what their rounding and the box test's may cost.
        const double pad = roundBoundUp(4 * kUnitRoundoff * std::max(std::fabs(lo), std::fabs(hi))) + 1e-300;
        box.min[i] = lo - pad;
        box.max[i] = hi + pad;
    }
    return box;
}

namespace {

// d . (P x Q) with P = p - o, Q = q - o, in Bounded arithmetic (every operation's error
// propagated, robust.h).
Bounded edgeFunction(const glm::dvec3& p, const glm::dvec3& q, const glm::dvec3& o, double eo,
                     const glm::dvec3& d, double ed) {
    Bounded P[3], Q[3], D[3];
    for (int i = 0; i < 3; ++i) {
        P[i] = Bounded{p[i], kUnitRoundoff * std::fabs(p[i])} - Bounded{o[i], eo};
        Q[i] = Bounded{q[i], kUnitRoundoff * std::fabs(q[i])} - Bounded{o[i], eo};
        D[i] = Bounded{d[i], ed};
    }
    const Bounded cx = P[1] * Q[2] - P[2] * Q[1];
    const Bounded cy = P[2] * Q[0] - P[0] * Q[2];
    const Bounded cz = P[0] * Q[1] - P[1] * Q[0];
    return D[0] * cx + D[1] * cy + D[2] * cz;
}

int certainSign(const Bounded& b) { return b.certainlyPositive() ? 1 : b.certainlyNegative() ? -1 : 2; }

}  // namespace

std::optional<Bounded> Triangle::parameter(const Ray& r, float tmin) const {
    if (m_degenerate) return std::nullopt;
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    Bounded dn = exactly(0.0);
    for (int i = 0; i < 3; ++i) dn = dn + Bounded{d[i], ctx.directionError} * Bounded{m_normal[i], m_normalError};
    int sn = certainSign(dn);
    // Quick rejection before the edge functions: the plane's t must be reachable.
    const Bounded e[3] = {edgeFunction(m_vertex[1], m_vertex[2], o, ctx.originError, d, ctx.directionError),
                          edgeFunction(m_vertex[2], m_vertex[0], o, ctx.originError, d, ctx.directionError),
                          edgeFunction(m_vertex[0], m_vertex[1], o, ctx.originError, d, ctx.directionError)};
    bool unsure = sn == 2;
    if (!unsure) {
        for (const Bounded& ek : e) {
            const int s = certainSign(ek);
            if (s == -sn) return std::nullopt;  // certainly outside
            if (s == 2) unsure = true;
        }
    }
    const bool exactAvailable = ctx.exactSource && ctx.arithmetic.exact;
    if (unsure) {
        if (exactAvailable) {
            if (!exactDepth(ctx.exactSource->exactRay(r.sample()), tmin)) return std::nullopt;
        } else {
            // Decide with the doubles as they are.
            sn = dn.value > 0 ? 1 : dn.value < 0 ? -1 : 0;
            if (sn == 0) return std::nullopt;
            for (const Bounded& ek : e)
                if ((ek.value > 0 ? 1 : ek.value < 0 ? -1 : 0) == -sn) return std::nullopt;
        }
        if (dn.value == 0) return std::nullopt;
    }
    // t = ((a - o) . N) / (d . N).
    Bounded num = exactly(0.0);
    for (int i = 0; i < 3; ++i)
        num = num + (Bounded{m_vertex[0][i], kUnitRoundoff * std::fabs(m_vertex[0][i])} - Bounded{o[i], ctx.originError}) *
                        Bounded{m_normal[i], m_normalError};
    Bounded t;
    if (dn.certainlyPositive() || dn.certainlyNegative()) {
        t = num / dn;
    } else {
        t = Bounded{num.value / dn.value, std::numeric_limits<double>::infinity()};  // grazing: rough
    }
    return atOrAfterTMin(r, *this, t, tmin);
}

bool Triangle::intersect(const Ray& r, Hit& h, float tmin) {
    return recordIfNearer(r, h, parameter(r, tmin), *this, m_material, tmin);
}

// The exact hit test and t = ((a - o) . N) / (d . N), both in the ray's field.
std::optional<exact::Depth> Triangle::exactDepth(const exact::ExactRay& ray, float tmin) const {
    if (m_degenerate) return std::nullopt;
    const exact::Tower& K = ray.field;
    const exact::Vec3& o = ray.origin();
    const exact::Vec3& d = ray.direction();
    exact::Number dn = K.constant(0);
    for (int i = 0; i < 3; ++i) dn = K.add(dn, K.scale(d[i], m_exactNormal[i]));
    const int sn = K.sign(dn);
    if (sn == 0) return std::nullopt;
    // P_k = vertex_k - o in the field.
    exact::Vec3 P[3];
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) P[k][i] = K.sub(K.constant(m_exactVertex[k][i]), o[i]);
    static constexpr int kEdges[3][2] = {{1, 2}, {2, 0}, {0, 1}};
    for (const auto& edge : kEdges) {
        const exact::Vec3& p = P[edge[0]];
        const exact::Vec3& q = P[edge[1]];
        const exact::Number cx = K.sub(K.mul(p[1], q[2]), K.mul(p[2], q[1]));
        const exact::Number cy = K.sub(K.mul(p[2], q[0]), K.mul(p[0], q[2]));
        const exact::Number cz = K.sub(K.mul(p[0], q[1]), K.mul(p[1], q[0]));
        const exact::Number e = K.add(K.add(K.mul(d[0], cx), K.mul(d[1], cy)), K.mul(d[2], cz));
        if (K.sign(e) == -sn) return std::nullopt;
    }
    exact::Number num = K.constant(0);
    for (int i = 0; i < 3; ++i) num = K.add(num, K.scale(P[0][i], m_exactNormal[i]));
    exact::Depth depth;
    depth.base = K.div(num, dn);
    depth.radicand = K.constant(0);
    depth.rootSign = 0;
    if (!exact::atOrAfter(ray, depth, tmin)) return std::nullopt;
    return depth;
}

// The scene grammar's rule (scene_grammar.h): a triangle, its vertices counter-clockwise seen
// from the front.
namespace {

Object3D& parseTriangle(SceneParser& in, int) {
    const Token keyword = in.tokens().next();
    const Material* material = in.currentMaterial(keyword);
    in.expectOpen(keyword);
    const SceneVec3 a = in.parseVec3(in.expectKeyword("vertex0"));
    const SceneVec3 b = in.parseVec3(in.expectKeyword("vertex1"));
    const SceneVec3 c = in.parseVec3(in.expectKeyword("vertex2"));
    in.expectClose(keyword);
    in.scene().backFacesPossible = true;
    return in.scene().triangles.emplace_back(a, b, c, material);
}

}  // namespace

namespace rules {
extern const ObjectRule triangle{"Triangle", "triangle := Triangle { vertex0 V vertex1 V vertex2 V }",
                                 parseTriangle};
}  // namespace rules

}  // namespace rt
