#include "raytracer/triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "raytracer/decimal_normal.h"
#include "raytracer/depth_order.h"
#include "raytracer/hit.h"
#include "raytracer/scene_grammar.h"

namespace rt {

namespace {

TriangleVertices* ownVertices(const SceneVec3& a, const SceneVec3& b, const SceneVec3& c) {
    auto* v = new TriangleVertices;
    v->reserve(3);
    v->add(a);
    v->add(b);
    v->add(c);
    return v;
}

}  // namespace

// A mesh's triangles are millions: one cache line each (mesh_triangles.h aligns them).
static_assert(sizeof(Triangle) == 64);

Triangle::Triangle(const SceneVec3& a, const SceneVec3& b, const SceneVec3& c, const Material* material)
    : Object3D(material), m_vertices(ownVertices(a, b, c)), m_index{0, 1, 2}, m_ownsVertices(true) {
    classify();
}

Triangle::Triangle(const TriangleVertices& vertices, uint32_t i, uint32_t j, uint32_t k, const Material* material)
    : Object3D(material), m_vertices(&vertices), m_index{i, j, k} {
    classify();
}

Triangle::~Triangle() {
    if (m_ownsVertices) delete m_vertices;
}

exact::Rational Triangle::exactCoordinate(int k, int i) const {
    return exact::toRational(m_vertices->exact[m_index[k]][static_cast<size_t>(i)]);
}

void Triangle::exactNormal(exact::Rational out[3]) const {
    exact::Rational e1[3], e2[3];
    for (int i = 0; i < 3; ++i) {
        const exact::Rational a = exactCoordinate(0, i);
        e1[i] = exactCoordinate(1, i) - a;
        e2[i] = exactCoordinate(2, i) - a;
    }
    out[0] = e1[1] * e2[2] - e1[2] * e2[1];
    out[1] = e1[2] * e2[0] - e1[0] * e2[2];
    out[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

namespace {

// What rounding a decimal to a subnormal double may cost at most, twice (two corners): there
// the error is absolute, 2^-1075, not relative to the magnitude.
constexpr double kSubnormalRounding = 0x1p-1074;

// Whether (b - a) x (c - a) of the exact corners is certainly not zero, from their nearest
// doubles: some component of the cross product as doubles compute it exceeds its error bound.
// The bound, with u the unit roundoff, mX the largest |coordinate| of corner X and mP, mQ the
// largest |component| of the computed edges P = b - a, Q = c - a: each edge component within
// dP = u (ma + mb + mP) + 2^-1074 of the exact one (two rounded corners, each within u of its
// magnitude or, if subnormal, within 2^-1075 absolutely; the subtraction), likewise dQ;
// a cross product component within 2 (mP dQ + mQ dP + dP dQ) (the inputs) + 4u mP mQ (two
// products and a difference rounded), as in edgeFunction below; 1 + 32u covers the roundings
// of the bound itself, and the slack any underflow. Nearly every triangle of a mesh passes:
// only the rest need the exact test.
bool certainlyNotDegenerate(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 P = b - a, Q = c - a;
    const double cx = P[1] * Q[2] - P[2] * Q[1];
    const double cy = P[2] * Q[0] - P[0] * Q[2];
    const double cz = P[0] * Q[1] - P[1] * Q[0];
    auto largest = [](const glm::dvec3& x) { return std::max({std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2])}); };
    const double ma = largest(a), mb = largest(b), mc = largest(c), mP = largest(P), mQ = largest(Q);
    const double dP = kUnitRoundoff * (ma + mb + mP) + kSubnormalRounding;
    const double dQ = kUnitRoundoff * (ma + mc + mQ) + kSubnormalRounding;
    const double bound = (2 * (mP * dQ + mQ * dP + dP * dQ) + 4 * kUnitRoundoff * (mP * mQ)) * (1 + 32 * kUnitRoundoff) +
                         16 * kUnderflowSlack;
    return std::max({std::fabs(cx), std::fabs(cy), std::fabs(cz)}) > bound;
}

}  // namespace

// Whether the triangle is degenerate, exactly: certainly not for nearly every triangle, from
// its corners' doubles (certainlyNotDegenerate), which leave the unit normal for later; for
// the rest from 128-bit integers for plain decimal vertices (decimal_normal.h), from GMP
// rationals for any other (long decimals, magnitudes too far apart), which give the unit
// normal too, as exact::unitVector rounds.
void Triangle::classify() {
    if (certainlyNotDegenerate(vertex(0), vertex(1), vertex(2))) return;
    const std::array<ExactValue, 3>* const v[3] = {&m_vertices->exact[m_index[0]], &m_vertices->exact[m_index[1]],
                                                    &m_vertices->exact[m_index[2]]};
    if (const auto n = decimalNormal(v)) {
        m_degenerate = n->zero();
        if (m_degenerate) m_normalState.store(kNormalReady, std::memory_order_relaxed);  // zero
        return;
    }
    exact::Rational n[3];
    exactNormal(n);
    m_degenerate = n[0] == 0 && n[1] == 0 && n[2] == 0;
    if (!m_degenerate) {
        const auto unit = exact::unitVector(n);
        m_unitNormal = glm::dvec3(unit[0], unit[1], unit[2]);
    }
    m_normalState.store(kNormalReady, std::memory_order_relaxed);
}

// The unit normal of a triangle that is not degenerate, each component truncated: from the
// integers of plain decimal vertices where they settle it, else from GMP rationals (the
// same doubles either way).
glm::dvec3 Triangle::exactUnitNormal() const {
    const std::array<ExactValue, 3>* const v[3] = {&m_vertices->exact[m_index[0]], &m_vertices->exact[m_index[1]],
                                                    &m_vertices->exact[m_index[2]]};
    if (const auto n = decimalNormal(v))
        if (const auto unit = truncatedUnitNormal(*n)) return glm::dvec3((*unit)[0], (*unit)[1], (*unit)[2]);
    exact::Rational n[3];
    exactNormal(n);
    const auto unit = exact::unitVector(n);
    return glm::dvec3(unit[0], unit[1], unit[2]);
}

glm::dvec3 Triangle::firstUnitNormal() const {
    const glm::dvec3 unit = exactUnitNormal();
    uint8_t expected = kNormalUnknown;
    if (m_normalState.compare_exchange_strong(expected, kNormalStoring, std::memory_order_acquire,
                                              std::memory_order_relaxed)) {
        m_unitNormal = unit;
        m_normalState.store(kNormalReady, std::memory_order_release);
    }
    return unit;
}

namespace {

// Each coordinate of the unit normal (at most 1) is its exact value truncated, within 2u,
// plus slack for the 512-bit value's own error: a bound known without measuring it (a mesh
// has millions).
constexpr double kUnitNormalError = roundBoundUp(2 * kUnitRoundoff) + 0x1p-200;

}  // namespace

std::optional<exact::NormalVector> Triangle::exactNormal(const exact::ExactRay&, const exact::ExactHit& hit,
                                                        float) const {
    exact::Rational n[3];
    exactNormal(n);
    return exact::NormalVector{exact::constantVector(hit.field, n)};
}

double Triangle::normalError(const Ray&, const Hit&, float) const { return m_degenerate ? 0.0 : kUnitNormalError; }

BoundingBox Triangle::boundingBox() const {
    BoundingBox box;
    for (int i = 0; i < 3; ++i) {
        const double lo = std::min({vertex(0)[i], vertex(1)[i], vertex(2)[i]});
        const double hi = std::max({vertex(0)[i], vertex(1)[i], vertex(2)[i]});
        // Rounded vertices: widen by what their rounding and the box test's may cost.
        const double pad = roundBoundUp(4 * kUnitRoundoff * std::max(std::fabs(lo), std::fabs(hi))) + 1e-300;
        box.min[i] = lo - pad;
        box.max[i] = hi + pad;
    }
    return box;
}

namespace {

// d . (P x Q) with P = p - o, Q = q - o: the value as doubles compute it (the operations and
// their order are those Bounded arithmetic would make, so the value is the same), and one
// bound on its error worked out from the magnitudes at the end, instead of a bound carried
// through each of the 17 operations (a third of the cost). With u the unit roundoff,
// mp = max |p_i|, mP = max |P_i| and likewise for q:
//  - |P_i - P*_i| <= u mp + 2^-1074 + eo + u mP =: dP (the rounded vertex, within u of its
//    magnitude or, if subnormal, 2^-1075 absolutely; the origin's error; the subtraction),
//    likewise dQ;
//  - a cross product component errs by at most 2 (mP dQ + mQ dP + dP dQ) (the inputs) plus
//    4u mP mQ (two products and a difference rounded): errC, bounded by 5u mP mQ there;
//  - the dot product with d (each component within ed) errs by at most
//    sum |d_i| errC + ed sum |c_i| + 3 ed errC + 3u sum |d_i| |c_i| (three products and two
//    sums rounded; 4u used);
// and evaluating that bound (about 20 roundings of non-negative terms) is covered by the
// factor 1 + 32u, which exceeds (1 + u)^20, plus the underflow slack of each product.
// Each corner is in two edges: what the bound needs of it (P, mp, mP) is worked out once per
// ray (SeenFromOrigin), the same values each edge would compute.
struct SeenFromOrigin {
    double P0, P1, P2;  // corner - o
    double mp, mP;      // max |corner_i|, max |P_i|
};

SeenFromOrigin seenFrom(const glm::dvec3& p, const glm::dvec3& o) {
    SeenFromOrigin s;
    s.P0 = p[0] - o[0];
    s.P1 = p[1] - o[1];
    s.P2 = p[2] - o[2];
    s.mp = std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])});
    s.mP = std::max({std::fabs(s.P0), std::fabs(s.P1), std::fabs(s.P2)});
    return s;
}

Bounded edgeFunction(const SeenFromOrigin& p, const SeenFromOrigin& q, double eo, const glm::dvec3& d, double ed) {
    const double P0 = p.P0, P1 = p.P1, P2 = p.P2;
    const double Q0 = q.P0, Q1 = q.P1, Q2 = q.P2;
    const double cx = P1 * Q2 - P2 * Q1;
    const double cy = P2 * Q0 - P0 * Q2;
    const double cz = P0 * Q1 - P1 * Q0;
    const double value = d[0] * cx + d[1] * cy + d[2] * cz;
    const double mp = p.mp, mq = q.mp, mP = p.mP, mQ = q.mP;
    const double dP = kUnitRoundoff * (mp + mP) + eo + kSubnormalRounding;
    const double dQ = kUnitRoundoff * (mq + mQ) + eo + kSubnormalRounding;
    const double errC = 2 * (mP * dQ + mQ * dP + dP * dQ) + 5 * kUnitRoundoff * (mP * mQ);
    const double ad0 = std::fabs(d[0]), ad1 = std::fabs(d[1]), ad2 = std::fabs(d[2]);
    const double ac0 = std::fabs(cx), ac1 = std::fabs(cy), ac2 = std::fabs(cz);
    const double error = (ad0 + ad1 + ad2) * errC + ed * (ac0 + ac1 + ac2) + 3 * ed * errC +
                         4 * kUnitRoundoff * (ad0 * ac0 + ad1 * ac1 + ad2 * ac2);
    return {value, error * (1 + 32 * kUnitRoundoff) + 16 * kUnderflowSlack};
}

// x . n as doubles compute it, in the order Bounded arithmetic would (0 + x0 n0 + x1 n1 + x2 n2:
// the same value), each x_i within ex_i and each n_i within en; the bound from magnitudes:
// sum (|x_i| en + |n_i| ex_i + ex_i en) for the inputs, 4u sum |x_i n_i| for three products
// and two sums rounded (3u would do), and 1 + 32u for the roundings of the bound itself.
Bounded dotWithNormal(const glm::dvec3& x, const glm::dvec3& ex, const glm::dvec3& n, double en) {
    double value = 0.0;
    double inputs = 0.0, products = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double p = x[i] * n[i];
        value = value + p;
        inputs += std::fabs(x[i]) * en + std::fabs(n[i]) * ex[i] + ex[i] * en;
        products += std::fabs(p);
    }
    return {value, (inputs + 4 * kUnitRoundoff * products) * (1 + 32 * kUnitRoundoff) + 8 * kUnderflowSlack};
}

int certainSign(const Bounded& b) { return b.certainlyPositive() ? 1 : b.certainlyNegative() ? -1 : 2; }

}  // namespace

std::optional<Bounded> Triangle::parameter(const Ray& r, float tmin) const {
    if (m_degenerate) return std::nullopt;
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    const glm::dvec3& a = vertex(0);
    const glm::dvec3& b = vertex(1);
    const glm::dvec3& c = vertex(2);
    const SeenFromOrigin seen[3] = {seenFrom(a, o), seenFrom(b, o), seenFrom(c, o)};
    auto edge = [&](int k) {
        return edgeFunction(seen[(k + 1) % 3], seen[(k + 2) % 3], ctx.originError, d, ctx.directionError);
    };
    Bounded e[3];
    int edgesKnown = 0;
    // A triangle whose unit normal no ray has needed yet: two edges of certainly opposite signs
    // are a miss whatever the sign of d . N (one of them is opposite to it, or it is zero), so
    // the normal is worked out only for a ray that passes that test. What follows then is the
    // same test as for any triangle, with the same edge values.
    if (m_normalState.load(std::memory_order_acquire) != kNormalReady) {
        bool positive = false, negative = false;
        for (int k = 0; k < 3; ++k) {
            e[k] = edge(k);
            positive = positive || e[k].certainlyPositive();
            negative = negative || e[k].certainlyNegative();
            if (positive && negative) return std::nullopt;
        }
        edgesKnown = 3;
    }
    // d . N and (a - o) . N with the unit normal: t is their quotient whatever N's length.
    const glm::dvec3 unit = unitNormal();
    const Bounded dn = dotWithNormal(d, glm::dvec3(ctx.directionError), unit, kUnitNormalError);
    int sn = certainSign(dn);
    // Each edge in turn: most rays a structure offers a triangle miss it, and the first edge
    // that certainly has the wrong sign settles that.
    bool unsure = sn == 2;
    for (int k = 0; k < 3; ++k) {
        if (k >= edgesKnown) e[k] = edge(k);
        if (sn == 2) continue;
        const int s = certainSign(e[k]);
        if (s == -sn) return std::nullopt;  // certainly outside
        if (s == 2) unsure = true;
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
    glm::dvec3 toA, toAError;
    for (int i = 0; i < 3; ++i) {
        toA[i] = a[i] - o[i];
        toAError[i] = kUnitRoundoff * (std::fabs(a[i]) + std::fabs(toA[i])) + ctx.originError + kSubnormalRounding;
    }
    const Bounded num = dotWithNormal(toA, toAError, unit, kUnitNormalError);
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
    exact::Rational normal[3];
    exactNormal(normal);
    for (int i = 0; i < 3; ++i) dn = K.add(dn, K.scale(d[i], normal[i]));
    const int sn = K.sign(dn);
    if (sn == 0) return std::nullopt;
    // P_k = vertex_k - o in the field.
    exact::Vec3 P[3];
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) P[k][i] = K.sub(K.constant(exactCoordinate(k, i)), o[i]);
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
    for (int i = 0; i < 3; ++i) num = K.add(num, K.scale(P[0][i], normal[i]));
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
