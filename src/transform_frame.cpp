#include "raytracer/transform_frame.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "raytracer/depth_order.h"
#include "raytracer/exact_normal.h"
#include "raytracer/hit.h"
#include "raytracer/robust.h"

namespace rt {

TransformFrame::TransformFrame(const ExactMatrix& objectToWorld) : m_exactToWorld(objectToWorld) {
    const auto inverse = objectToWorld.inverse();
    if (!inverse) throw std::invalid_argument("the transform's matrix is singular");
    m_exactToObject = *inverse;
    derive();
}

TransformFrame::TransformFrame(const TransformFrame& outer, const TransformFrame& inner)
    : m_exactToWorld(outer.m_exactToWorld * inner.m_exactToWorld),
      m_exactToObject(inner.m_exactToObject * outer.m_exactToObject) {
    derive();
}

void TransformFrame::derive() {
    m_toWorld = m_exactToWorld.rounded();
    m_toObject = m_exactToObject.rounded();
    const glm::dmat4 normal = m_exactToObject.transposed().rounded();
    m_normalToWorld = glm::dmat3(normal);
    // |(M^-1)^T n| >= |n| / ||M||_2 >= |n| / ||M||_F (upper 3x3); the rounded entries, within
    // u of M's, and the sum's roundings are far inside the widening.
    double frobenius2 = 0;
    for (int column = 0; column < 3; ++column)
        for (int row = 0; row < 3; ++row) frobenius2 += m_toWorld[column][row] * m_toWorld[column][row];
    m_shortestNormal = 1 / (std::sqrt(frobenius2) * (1 + 1e-12));
    m_normalRowAbsSum = 0;
    for (int row = 0; row < 3; ++row)
        m_normalRowAbsSum = std::max(m_normalRowAbsSum, std::fabs(m_normalToWorld[0][row]) +
                                                            std::fabs(m_normalToWorld[1][row]) +
                                                            std::fabs(m_normalToWorld[2][row]));
    // sigma_max(M)^2 is the largest eigenvalue of M M^T, at most its largest absolute row
    // sum (Gershgorin); each entry (M M^T)_ij = sum_k m_ik m_jk is computed within gamma(3) of
    // sum_k |m_ik m_jk|, counted in (as 4u). The rounded m is within u |m| of the exact M per
    // entry: sigma_max(M) <= sigma_max(m) + ||M - m||_F <= sigma_max(m) + u ||m||_F. The sums
    // and the square root round a few more times: the factor 1 + 2^-40.
    double rowSum = 0;
    for (int i = 0; i < 3; ++i) {
        double sum = 0;
        for (int j = 0; j < 3; ++j) {
            double value = 0, magnitude = 0;
            for (int k = 0; k < 3; ++k) {
                value += m_toWorld[k][i] * m_toWorld[k][j];
                magnitude += std::fabs(m_toWorld[k][i] * m_toWorld[k][j]);
            }
            sum += std::fabs(value) + 4 * kUnitRoundoff * magnitude;
        }
        rowSum = std::max(rowSum, sum);
    }
    m_largestStretch = (std::sqrt(rowSum) + kUnitRoundoff * std::sqrt(frobenius2)) * (1 + 0x1p-40);
    m_maxTranslationAbs = m_maxRowAbsSum = 0;
    for (int row = 0; row < 3; ++row) {
        m_maxTranslationAbs = std::max(m_maxTranslationAbs, std::fabs(m_toObject[3][row]));
        m_maxRowAbsSum = std::max(m_maxRowAbsSum, std::fabs(m_toObject[0][row]) + std::fabs(m_toObject[1][row]) +
                                                      std::fabs(m_toObject[2][row]));
    }
}

bool TransformFrame::wellConditioned() const {
    return m_maxRowAbsSum * m_largestStretch <= 1024 && m_maxRowAbsSum <= 0x1p40 && m_largestStretch <= 0x1p40;
}

exact::ExactRay TransformFrame::ObjectSpace::exactRay(const ScreenSample& sample) const {
    return frame->toObject(world->exactRay(sample));
}

exact::ExactRay TransformFrame::toObject(const exact::ExactRay& worldRay) const {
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
Ray TransformFrame::objectRay(const Ray& r, ObjectSpace& space) const {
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
    space.frame = this;
    space.world = world.exactSource;
    space.context.arithmetic = world.arithmetic;
    space.context.originError = roundBoundUp(2 * originError);
    space.context.directionError = roundBoundUp(2 * directionError);
    space.context.exactSource = world.exactSource ? &space : nullptr;
    space.context.unitDirection = false;
    return Ray(o, d, space.context, r.sample());
}

namespace {

// The box's widening for the rounded matrix and products: generous, relative to its extent.
BoundingBox widened(BoundingBox box) {
    const glm::dvec3 extent = box.max - box.min;
    const double pad = 1e-9 * (std::fabs(box.max.x) + std::fabs(box.max.y) + std::fabs(box.max.z) +
                               std::fabs(box.min.x) + std::fabs(box.min.y) + std::fabs(box.min.z) +
                               extent.x + extent.y + extent.z) + 1e-300;
    box.min -= glm::dvec3(pad);
    box.max += glm::dvec3(pad);
    return box;
}

}  // namespace

// Coordinate i of M p in doubles (the rounded M, entries within u of the exact ones, and a
// four-term sum) is within gamma(5) (sum_j |M_ij| |p_j| + |M_i3|) of the exact image of p.
double TransformFrame::imageError(int i, const glm::dvec3& absPoint) const {
    return gamma(6) * (std::fabs(m_toWorld[0][i]) * absPoint.x + std::fabs(m_toWorld[1][i]) * absPoint.y +
                       std::fabs(m_toWorld[2][i]) * absPoint.z + std::fabs(m_toWorld[3][i]));
}

BoundingBox TransformFrame::worldBox(const BoundingBox& child) const {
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
    const glm::dvec3 far = glm::max(glm::abs(child.min), glm::abs(child.max));
    for (int i = 0; i < 3; ++i) {
        const double e = imageError(i, far);
        box.min[i] -= e;
        box.max[i] += e;
    }
    return widened(box);
}

// p = A (c + r u) + b over unit vectors u: coordinate i ranges over (A c + b)_i +- r |A_i|
// (Cauchy-Schwarz, attained at u = A_i / |A_i|). The centre and radius are the sphere's
// doubles, within u of its exact values (their effect, u sum_j |A_ij| (|c_j| + r), is inside
// imageError); r |A_i| is within a few u of itself, inside imageError too.
BoundingBox TransformFrame::worldBoxOfSphere(const glm::dvec3& center, double radius) const {
    const glm::dvec3 c(m_toWorld * glm::dvec4(center, 1.0));
    const glm::dvec3 far = glm::abs(center) + glm::dvec3(radius);
    BoundingBox box;
    for (int i = 0; i < 3; ++i) {
        const double row2 = m_toWorld[0][i] * m_toWorld[0][i] + m_toWorld[1][i] * m_toWorld[1][i] +
                            m_toWorld[2][i] * m_toWorld[2][i];
        const double half = radius * std::sqrt(row2) + imageError(i, far);
        box.min[i] = c[i] - half;
        box.max[i] = c[i] + half;
    }
    if (!isFinite(box.min) || !isFinite(box.max)) return worldBox(BoundingBox{center - radius, center + radius});
    return widened(box);
}

// The exact image is {M (C + R u) + T : |u| <= 1} with C, R the exact centre and radius; q =
// fl(m c + t) from the doubles. As in worldBoxOfSphere, |(M C + T)_i - q_i| <= imageError(i,
// |c| + r) (M's rounding, C's and R's, the products' and sums'), so the centre is within
// sqrt(sum of their squares) of q, and |M R u| <= R sigma_max(M) <= r (1 + u) m_largestStretch.
bool TransformFrame::enclosingBallOfSphere(const glm::dvec3& center, double radius, glm::dvec3& ballCenter,
                                           double& ballRadius) const {
    ballCenter = glm::dvec3(m_toWorld * glm::dvec4(center, 1.0));
    const glm::dvec3 far = glm::abs(center) + glm::dvec3(radius);
    double centerError2 = 0;
    for (int i = 0; i < 3; ++i) {
        const double e = imageError(i, far);
        centerError2 += e * e;
    }
    ballRadius = roundBoundUp((radius * (1 + kUnitRoundoff) * m_largestStretch + std::sqrt(centerError2)) *
                              (1 + 8 * kUnitRoundoff));
    return isFinite(ballCenter) && std::isfinite(ballRadius);
}

bool TransformFrame::intersect(Object3D& child, const Object3D& self, const Ray& r, Hit& h, float tmin) const {
    ObjectSpace space;
    const Ray ray = objectRay(r, space);
    if (!isFinite(ray.getOrigin()) || !isFinite(ray.getDirection())) return false;
    Hit inside;
    if (!child.intersect(ray, inside, tmin)) return false;
    // The object-space direction is not normalised: the child's t, and its bound, are the world's.
    return recordIfNearer(r, h, Bounded{inside.getT(), inside.getTError()}, self, inside.getMaterial(), tmin);
}

std::optional<exact::NormalVector> TransformFrame::exactNormal(const Object3D& primitive,
                                                               const exact::ExactRay& ray,
                                                               const exact::ExactHit& hit, float tmin) const {
    // The primitive's hit on the exact object-space ray has the same depth as the world's (t
    // is the world's t), so its field is hit.field too.
    const auto depth = primitive.exactDepth(ray, tmin);
    if (!depth) return std::nullopt;
    const exact::ExactHit inner = exact::exactHitOf(ray, *depth);
    const auto n = primitive.exactNormal(ray, inner, tmin);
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
    const Object3D* self = nullptr;
    const Ray* ray = nullptr;
    const Hit* hit = nullptr;
    glm::dvec3 direction{0.0};
    ScreenSample sample;
    double t = 0;
    float tmin = 0;
    double error = 0;

    bool matches(const Object3D* x, const Ray& r, const Hit& h, float m) const {
        return self == x && ray == &r && hit == &h && direction == r.getDirection() &&
               sample.xNumerator == r.sample().xNumerator && sample.yNumerator == r.sample().yNumerator &&
               sample.denominator == r.sample().denominator && t == h.getT() && tmin == m;
    }
};
thread_local LastChildError lastChildError;

}  // namespace

double TransformFrame::normalError(Object3D& child, const Object3D& self, const Ray& r, const Hit& hit,
                                   float tmin) const {
    double childError;
    if (lastChildError.matches(&self, r, hit, tmin)) {
        childError = lastChildError.error;
    } else {
        ObjectSpace space;
        const Ray ray = objectRay(r, space);
        Hit inside;
        if (!child.intersect(ray, inside, tmin) || !inside.getObject())
            return std::numeric_limits<double>::infinity();
        childError = inside.getObject()->normalError(ray, inside, tmin);
    }
    if (!std::isfinite(childError)) return childError;
    const double e = roundBoundUp(m_normalRowAbsSum * (childError + gamma(5) * (1 + childError)));
    const double bound = roundBoundUp(2 * 1.7320508075688774 * e / m_shortestNormal) + gamma(4);
    return std::min(bound, 2.0);
}

glm::dvec3 TransformFrame::normalAt(Object3D& child, const Object3D& self, const Ray& r, const Hit& hit,
                                    float tmin) const {
    // The same intersection again, in object space: only the final hit of a ray asks for it.
    ObjectSpace space;
    const Ray ray = objectRay(r, space);
    Hit inside;
    if (!child.intersect(ray, inside, tmin) || !inside.getObject()) return glm::dvec3(0.0);
    const glm::dvec3 n = m_normalToWorld * inside.getObject()->normalAt(ray, inside, tmin);
    // For normalError next, where exact shading may ask for it (after the child's normalAt,
    // which for a nested transform fills this in for itself first).
    if (r.context().exactSource) {
        const double childError = inside.getObject()->normalError(ray, inside, tmin);
        lastChildError = LastChildError{&self, &r, &hit, r.getDirection(), r.sample(), hit.getT(), tmin, childError};
    }
    const double length = std::sqrt(glm::dot(n, n));
    return length > 0 ? n / length : glm::dvec3(0.0);
}

}  // namespace rt
