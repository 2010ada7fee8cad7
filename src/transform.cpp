#include "raytracer/transform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "raytracer/correctly_rounded.h"
#include "raytracer/depth_order.h"
#include "raytracer/exact_normal.h"
#include "raytracer/hit.h"
#include "raytracer/robust.h"
#include "raytracer/scene_grammar.h"

namespace rt {

Transform::Transform(const ExactMatrix& objectToWorld, Object3D* child) : m_child(child) {
    const auto inverse = objectToWorld.inverse();
    if (!inverse) throw std::invalid_argument("the transform's matrix is singular");
    m_exactToObject = *inverse;
    m_toWorld = objectToWorld.rounded();
    m_toObject = inverse->rounded();
    const glm::dmat4 normal = inverse->transposed().rounded();
    m_normalToWorld = glm::dmat3(normal);
    // |(M^-1)^T n| >= |n| / ||M||_2 >= |n| / ||M||_F (upper 3x3); the rounded entries, within
    // u of M's, and the sum's roundings are far inside the widening.
    double frobenius2 = 0;
    for (int column = 0; column < 3; ++column)
        for (int row = 0; row < 3; ++row) frobenius2 += m_toWorld[column][row] * m_toWorld[column][row];
    m_shortestNormal = 1 / (std::sqrt(frobenius2) * (1 + 1e-12));
    for (int row = 0; row < 3; ++row)
        m_normalRowAbsSum = std::max(m_normalRowAbsSum, std::fabs(m_normalToWorld[0][row]) +
                                                            std::fabs(m_normalToWorld[1][row]) +
                                                            std::fabs(m_normalToWorld[2][row]));
    for (int row = 0; row < 3; ++row) {
        m_maxTranslationAbs = std::max(m_maxTranslationAbs, std::fabs(m_toObject[3][row]));
        m_maxRowAbsSum = std::max(m_maxRowAbsSum, std::fabs(m_toObject[0][row]) + std::fabs(m_toObject[1][row]) +
                                                      std::fabs(m_toObject[2][row]));
    }
}

exact::ExactRay Transform::ObjectSpace::exactRay(const ScreenSample& sample) const {
    return transform->toObject(world->exactRay(sample));
}

exact::ExactRay Transform::toObject(const exact::ExactRay& worldRay) const {
    // The plane frame of parallel rays does not survive the matrix: the vectors are built.
    const exact::Tower& K = worldRay.field;
    const exact::Vec3& o = worldRay.origin();
    const exact::Vec3& d = worldRay.direction();
    exact::Vec3 origin, direction;
    for (int i = 0; i < 3; ++i) {
        origin[i] = K.constant(m_exactToObject.at(i, 3));
        direction[i] = K.constant(0);
        for (int j = 0; j < 3; ++j) {
            const exact::Rational& m = m_exactToObject.at(i, j);
            if (sgn(m) == 0) continue;
            origin[i] = K.add(origin[i], K.scale(o[j], m));
            direction[i] = K.add(direction[i], K.scale(d[j], m));
        }
    }
    exact::ExactRay ray(K, std::move(origin), std::move(direction));
    ray.unitDirection = false;
    return ray;
}

// o' = R (o, 1) and d' = R (d, 0) with R the rounded M^-1 (each entry within u of M^-1's) and
// o, d within the world context's bounds e_o, e_d of the exact ray: per row i,
//   |o'_i - exact| <= (1 + 2u) A_i e_o + gamma(5) S_i,  A_i = sum_j |R_ij|,
//   S_i = sum_j |R_ij| |o_j| + |R_i3|   (the entries' rounding, u S_i, and the 4-term sum's,
// gamma(4) S_i), and the same for d' with e_d and no translation. With A = max A_i and
// T = max |R_i3|, S_i <= A max|o_j| + T: a few products per ray. The bounds are doubled: that
// covers their own evaluation, and second-order terms, many times over.
Ray Transform::objectRay(const Ray& r, ObjectSpace& space) const {
    const RayContext& world = r.context();
    const glm::dvec3& wo = r.getOrigin();
    const glm::dvec3& wd = r.getDirection();
    // The upper 3x3 and the translation column apart: the same sums, without the products
    // by w = 1 and w = 0 of a 4x4 product.
    const glm::dmat3 linear(m_toObject);
    const glm::dvec3 o = linear * wo + glm::dvec3(m_toObject[3]);
    const glm::dvec3 d = linear * wd;
    const double maxO = std::max({std::fabs(wo.x), std::fabs(wo.y), std::fabs(wo.z)});
    const double maxD = std::max({std::fabs(wd.x), std::fabs(wd.y), std::fabs(wd.z)});
    const double originError = (1 + 2 * kUnitRoundoff) * m_maxRowAbsSum * world.originError +
                               gamma(5) * (m_maxRowAbsSum * maxO + m_maxTranslationAbs);
    const double directionError =
        (1 + 2 * kUnitRoundoff) * m_maxRowAbsSum * world.directionError + gamma(5) * m_maxRowAbsSum * maxD;
    space.transform = this;
    space.world = world.exactSource;
    space.context.arithmetic = world.arithmetic;
    space.context.originError = roundBoundUp(2 * originError);
    space.context.directionError = roundBoundUp(2 * directionError);
    space.context.exactSource = world.exactSource ? &space : nullptr;
    space.context.unitDirection = false;
    return Ray(o, d, space.context, r.sample());
}

namespace {

bool isFinite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// An exactly known ray handed out as it is (for the child's decisions in exactDepth).
class FixedSource final : public exact::RaySource {
public:
    explicit FixedSource(const exact::ExactRay& ray) : m_ray(ray) {}
    exact::ExactRay exactRay(const ScreenSample&) const override { return m_ray; }

private:
    const exact::ExactRay& m_ray;
};

}  // namespace

bool Transform::intersect(const Ray& r, Hit& h, float tmin) {
    ObjectSpace space;
    const Ray ray = objectRay(r, space);
    if (!isFinite(ray.getOrigin()) || !isFinite(ray.getDirection())) return false;
    Hit inside;
    if (!m_child->intersect(ray, inside, tmin)) return false;
    // The object-space direction is not normalised: the child's t, and its bound, are the world's.
    return recordIfNearer(r, h, Bounded{inside.getT(), inside.getTError()}, *this, inside.getMaterial(), tmin);
}

std::optional<exact::Depth> Transform::exactDepth(const exact::ExactRay& worldRay, float tmin) const {
    const exact::ExactRay ray = toObject(worldRay);
    const Object3D* primitive = nearestPrimitive(ray, tmin);
    if (!primitive) return std::nullopt;
    return primitive->exactDepth(ray, tmin);
}

const Object3D* Transform::nearestPrimitive(const exact::ExactRay& ray, float tmin) const {
    // Which of the child's primitives is the nearest (for a group, one of many) is the child's
    // own decision, made on the exact object-space ray rounded to doubles with the bounds of
    // that rounding (filtered, and exactly where they cannot tell); its depth is then exact.
    const FixedSource source(ray);
    RayContext context;
    context.arithmetic.exact = true;
    context.exactSource = &source;
    context.unitDirection = false;
    glm::dvec3 o, d;
    double originError = 0, directionError = 0;
    for (int i = 0; i < 3; ++i) {
        double e = 0;
        o[i] = exact::approximateWithin(ray.field, ray.origin()[i], e);
        originError = std::max(originError, e);
        d[i] = exact::approximateWithin(ray.field, ray.direction()[i], e);
        directionError = std::max(directionError, e);
    }
    if (!isFinite(o) || !isFinite(d)) return nullptr;
    context.originError = originError;
    context.directionError = directionError;
    const Ray rounded(o, d, context, ScreenSample{});
    Hit hit;
    if (!m_child->intersect(rounded, hit, tmin)) return nullptr;
    return hit.getObject();
}

std::optional<exact::NormalVector> Transform::exactNormal(const exact::ExactRay& worldRay, const exact::ExactHit& hit,
                                                          float tmin) const {
    // The child's hit on the exact object-space ray has the same depth as the world's (t is
    // the world's t), so its field is hit.field too.
    const exact::ExactRay ray = toObject(worldRay);
    const Object3D* primitive = nearestPrimitive(ray, tmin);
    if (!primitive) return std::nullopt;
    const auto depth = primitive->exactDepth(ray, tmin);
    if (!depth) return std::nullopt;
    const exact::ExactHit inner = exact::exactHitOf(ray, *depth);
    const auto n = primitive->exactNormal(ray, inner, tmin);
    if (!n) return std::nullopt;
    const exact::Tower& K = hit.field;
    if (inner.field.levels() != K.levels()) return std::nullopt;  // not the world's hit
    // (M^-1)^T n: coordinate i is sum_j (M^-1)_ji n_j.
    exact::NormalVector world;
    for (int i = 0; i < 3; ++i) {
        exact::Number sum = K.constant(0);
        for (int j = 0; j < 3; ++j) {
            const exact::Rational& m = m_exactToObject.at(j, i);
            if (sgn(m) != 0) sum = K.add(sum, K.scale(K.lift(n->coordinates[static_cast<size_t>(j)]), m));
        }
        world.coordinates[static_cast<size_t>(i)] = std::move(sum);
    }
    return world;
}

// normalAt's normal is v / |v| with v = R n' in doubles: R the rounded (M^-1)^T (entries within
// u of the exact ones) and n' the child's unit normal within e of the exact unit n. Per row,
// |v_i - (M^-1)^T n|_i <= A_i e + u A_i + gamma(3) A_i (1 + e) (A_i: the row's absolute sum),
// at most E = A (e + gamma(5) (1 + e)). The exact (M^-1)^T n is at least m_shortestNormal
// long, so normalising maps the error to 2 sqrt(3) E / that, plus its own roundings.
namespace {

// The child's normal error at the hit normalAt last worked out on this thread, for
// normalError right after it (the shading asks for both, in that order): that spares a third
// intersection of the child, which for a mesh is a whole traversal (a third of the time of a
// transformed mesh, measured). Keyed by the call's objects and values, so that any other
// call misses and intersects again.
struct LastChildError {
    const Transform* transform = nullptr;
    const Ray* ray = nullptr;
    const Hit* hit = nullptr;
    glm::dvec3 direction{0.0};
    ScreenSample sample;
    double t = 0;
    float tmin = 0;
    double error = 0;

    bool matches(const Transform* x, const Ray& r, const Hit& h, float m) const {
        return transform == x && ray == &r && hit == &h && direction == r.getDirection() &&
               sample.xNumerator == r.sample().xNumerator && sample.yNumerator == r.sample().yNumerator &&
               sample.denominator == r.sample().denominator && t == h.getT() && tmin == m;
    }
};
thread_local LastChildError lastChildError;

}  // namespace

double Transform::normalError(const Ray& r, const Hit& hit, float tmin) const {
    double childError;
    if (lastChildError.matches(this, r, hit, tmin)) {
        childError = lastChildError.error;
    } else {
        ObjectSpace space;
        const Ray ray = objectRay(r, space);
        Hit inside;
        if (!m_child->intersect(ray, inside, tmin) || !inside.getObject())
            return std::numeric_limits<double>::infinity();
        childError = inside.getObject()->normalError(ray, inside, tmin);
    }
    if (!std::isfinite(childError)) return childError;
    const double e = roundBoundUp(m_normalRowAbsSum * (childError + gamma(5) * (1 + childError)));
    const double bound = roundBoundUp(2 * 1.7320508075688774 * e / m_shortestNormal) + gamma(4);
    return std::min(bound, 2.0);
}

glm::dvec3 Transform::normalAt(const Ray& r, const Hit& hit, float tmin) const {
    // The same intersection again, in object space: only the final hit of a ray asks for it.
    ObjectSpace space;
    const Ray ray = objectRay(r, space);
    Hit inside;
    if (!m_child->intersect(ray, inside, tmin) || !inside.getObject()) return glm::dvec3(0.0);
    const glm::dvec3 n = m_normalToWorld * inside.getObject()->normalAt(ray, inside, tmin);
    // For normalError next, where exact shading may ask for it (after the child's normalAt,
    // which for a nested transform fills this in for itself first).
    if (r.context().exactSource) {
        const double childError = inside.getObject()->normalError(ray, inside, tmin);
        lastChildError = LastChildError{this, &r, &hit, r.getDirection(), r.sample(), hit.getT(), tmin, childError};
    }
    const double length = std::sqrt(glm::dot(n, n));
    return length > 0 ? n / length : glm::dvec3(0.0);
}

BoundingBox Transform::boundingBox() const {
    const BoundingBox child = m_child->boundingBox();
    if (child.empty()) return child;
    if (child.unbounded()) return BoundingBox::everything();
    BoundingBox box;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec4 p((corner & 1) ? child.max.x : child.min.x, (corner & 2) ? child.max.y : child.min.y,
                           (corner & 4) ? child.max.z : child.min.z, 1.0);
        const glm::dvec3 q(m_toWorld * p);
        for (int i = 0; i < 3; ++i) {
            box.min[i] = std::min(box.min[i], q[i]);
            box.max[i] = std::max(box.max[i], q[i]);
        }
    }
    // The rounded matrix and products: widen generously, relative to the box's extent.
    const glm::dvec3 extent = box.max - box.min;
    const double pad = 1e-9 * (std::fabs(box.max.x) + std::fabs(box.max.y) + std::fabs(box.max.z) +
                               std::fabs(box.min.x) + std::fabs(box.min.y) + std::fabs(box.min.z) +
                               extent.x + extent.y + extent.z) + 1e-300;
    box.min -= glm::dvec3(pad);
    box.max += glm::dvec3(pad);
    return box;
}

// The scene grammar's rule (scene_grammar.h): the transformations, composed in the course's
// order, then one object.
namespace {

Object3D& parseTransform(SceneParser& in, int depth) {
    const Token keyword = in.tokens().next();
    if (depth + 1 > kMaxGroupNesting)
        in.fail(keyword, "groups nested more than " + std::to_string(kMaxGroupNesting) + " deep");
    in.expectOpen(keyword);
    // The course's order: each transform listed is multiplied on the right, so the last one
    // is applied to the object first; a Matrix is multiplied on the left (COURSE.md 2.2).
    ExactMatrix m = ExactMatrix::identity();
    auto rational = [](const SceneNumber& n) { return exact::toRational(n); };
    for (;;) {
        const Token t = in.tokens().peek();
        if (t.kind != Token::Kind::Word) in.fail(t, std::string("expected a transformation or an object (") + objectKeywordList() + "), found " + describe(t));
        if (t.text == "Scale") {
            const Token kw = in.tokens().next();
            const SceneVec3 v = in.parseVec3(kw);
            m = m * ExactMatrix::scale(rational(v.x), rational(v.y), rational(v.z));
        } else if (t.text == "UniformScale") {
            const Token kw = in.tokens().next();
            const exact::Rational f = rational(in.parseNumber(kw));
            m = m * ExactMatrix::scale(f, f, f);
        } else if (t.text == "Translate") {
            const Token kw = in.tokens().next();
            const SceneVec3 v = in.parseVec3(kw);
            m = m * ExactMatrix::translate(rational(v.x), rational(v.y), rational(v.z));
        } else if (t.text == "XRotate" || t.text == "YRotate" || t.text == "ZRotate") {
            const Token kw = in.tokens().next();
            const SineCosine sc = sineCosineOfDegrees(in.parseNumber(kw, false));
            m = m * (kw.text[0] == 'X'   ? ExactMatrix::rotateX(sc.sine, sc.cosine)
                     : kw.text[0] == 'Y' ? ExactMatrix::rotateY(sc.sine, sc.cosine)
                                         : ExactMatrix::rotateZ(sc.sine, sc.cosine));
        } else if (t.text == "Rotate") {
            const Token kw = in.tokens().next();
            in.expectOpen(kw);
            const Token axisToken = in.tokens().peek();
            const SceneVec3 axis = in.parseVec3(kw);
            const SceneNumber angle = in.parseNumber(kw, false);
            in.expectClose(kw);
            // The axis normalised (COURSE.md section 9, rule 5), rounded once.
            const exact::Rational ax = rational(axis.x), ay = rational(axis.y), az = rational(axis.z);
            const exact::Rational length2 = ax * ax + ay * ay + az * az;
            if (length2 == 0) in.fail(axisToken, "rotation axis must not be zero");
            const exact::Rational axisExact[3] = {ax, ay, az};
            const auto unit = exact::unitVector(axisExact);
            const SineCosine sc = sineCosineOfDegrees(angle);
            m = m * ExactMatrix::rotate(glm::dvec3(unit[0], unit[1], unit[2]), sc.sine, sc.cosine);
        } else if (t.text == "Matrix") {
            const Token kw = in.tokens().next();
            in.expectOpen(kw);
            ExactMatrix given;
            for (int row = 0; row < 4; ++row)
                for (int column = 0; column < 4; ++column) given.at(row, column) = rational(in.parseNumber(kw));
            in.expectClose(kw);
            m = given * m;
        } else {
            break;
        }
    }
    const Token objectKw = in.tokens().peek();
    Object3D* child = in.parseObject(depth);
    if (!child) in.fail(objectKw, std::string("expected a transformation or an object (") + objectKeywordList() + "), found " + describe(objectKw));
    in.expectClose(keyword);
    try {
        in.scene().otherObjects.push_back(std::make_unique<Transform>(m, child));
    } catch (const std::invalid_argument& e) {
        in.fail(keyword, e.what());
    }
    in.scene().backFacesPossible = true;
    return *in.scene().otherObjects.back();
}

}  // namespace

namespace rules {
extern const ObjectRule transform{"Transform",
                                  "transform := Transform { ( Scale V | UniformScale N | Translate V"
                                  " | XRotate N | YRotate N | ZRotate N | Rotate { V N }"
                                  " | Matrix { N x 16 } )* object }",
                                  parseTransform};
}  // namespace rules

}  // namespace rt
