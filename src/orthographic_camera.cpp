#include "raytracer/orthographic_camera.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "raytracer/robust.h"

namespace rt {

// The camera as the scene wrote it, in exact arithmetic (see exact.h for the field K).
struct OrthographicCamera::ExactBasis {
    exact::Rational center[3];
    exact::Rational direction[3];  // D, not normalised
    exact::Rational size;
    exact::Rational delta;         // D.D
    exact::Rational lambda;        // U'.U'
    exact::Rational upOrth[3];     // U' = U - (U.D / D.D) D
    exact::Rational horizontal[3]; // H = D x U', |H|^2 = delta lambda
    // Q(sqrt(delta), sqrt(lambda)), with a level only for a root that is not rational: an
    // axis-aligned camera's field is Q itself, where exact arithmetic is cheapest.
    exact::Tower field;
    // The centre and the unit basis d = D / sqrt(delta), up' = U' / sqrt(lambda),
    // h = H / (sqrt(delta) sqrt(lambda)), with coordinates in the field.
    exact::PlaneFrame frame;
};

namespace {

SceneVec3 sceneVec(const glm::dvec3& v) { return SceneVec3(v.x, v.y, v.z); }

}  // namespace

OrthographicCamera::OrthographicCamera(const glm::dvec3& center, const glm::dvec3& direction,
                                       const glm::dvec3& up, double size)
    : OrthographicCamera(sceneVec(center), sceneVec(direction), sceneVec(up), SceneNumber(size)) {}

OrthographicCamera::~OrthographicCamera() = default;

OrthographicCamera::OrthographicCamera(const SceneVec3& center, const SceneVec3& direction,
                                       const SceneVec3& up, const SceneNumber& size)
    : m_exact(std::make_unique<ExactBasis>()) {
    const glm::dvec3 c(center.x.value, center.y.value, center.z.value);
    const glm::dvec3 d(direction.x.value, direction.y.value, direction.z.value);
    const glm::dvec3 u(up.x.value, up.y.value, up.z.value);
    for (int i = 0; i < 3; ++i) {
        const char* what = !isGeometryMagnitude(c[i])   ? "center"
                           : !isGeometryMagnitude(d[i]) ? "direction"
                           : !isGeometryMagnitude(u[i]) ? "up"
                                                        : nullptr;
        if (what)
            throw InvalidCamera(what[0] == 'c'   ? InvalidCamera::Field::Center
                                : what[0] == 'd' ? InvalidCamera::Field::Direction
                                                 : InvalidCamera::Field::Up,
                                std::string("camera ") + what +
                                    " coordinates must be 0 or of magnitude 1e-100 to 1e100");
    }
    if (!(size.value > 0) || !isGeometryMagnitude(size.value))
        throw InvalidCamera(InvalidCamera::Field::Size, "camera size must be positive, at most 1e100");

    // Exact basis first: it decides what is degenerate.
    ExactBasis& e = *m_exact;
    exact::Rational U[3];
    for (int i = 0; i < 3; ++i) {
        e.center[i] = exact::toRational(center[i]);
        e.direction[i] = exact::toRational(direction[i]);
        U[i] = exact::toRational(up[i]);
    }
    e.size = exact::toRational(size);
    if (e.size <= 0)
        throw InvalidCamera(InvalidCamera::Field::Size, "camera size must be positive, at most 1e100");
    e.delta = e.direction[0] * e.direction[0] + e.direction[1] * e.direction[1] +
              e.direction[2] * e.direction[2];
    if (e.delta == 0) throw InvalidCamera(InvalidCamera::Field::Direction, "camera direction must not be zero");
    const exact::Rational upAlong =
        (U[0] * e.direction[0] + U[1] * e.direction[1] + U[2] * e.direction[2]) / e.delta;
    for (int i = 0; i < 3; ++i) e.upOrth[i] = U[i] - upAlong * e.direction[i];
    e.lambda = e.upOrth[0] * e.upOrth[0] + e.upOrth[1] * e.upOrth[1] + e.upOrth[2] * e.upOrth[2];
    if (e.lambda == 0) throw InvalidCamera(InvalidCamera::Field::Up, "camera up must not be zero or parallel to direction");
    e.horizontal[0] = e.direction[1] * e.upOrth[2] - e.direction[2] * e.upOrth[1];
    e.horizontal[1] = e.direction[2] * e.upOrth[0] - e.direction[0] * e.upOrth[2];
    e.horizontal[2] = e.direction[0] * e.upOrth[1] - e.direction[1] * e.upOrth[0];
    // sqrt(delta) and sqrt(lambda) as elements of the field: rational, or the basis element
    // sqrt(R) of the level added for them (level k's is coefficient 2^k).
    auto rootOf = [&e](const exact::Rational& r) {
        if (auto root = exact::rationalSqrt(r)) return exact::Number{*root};
        e.field.extend(exact::Number{r});
        exact::Number basisElement(size_t{1} << e.field.levels());
        basisElement[size_t{1} << (e.field.levels() - 1)] = 1;
        return basisElement;
    };
    const exact::Number rootDelta = rootOf(e.delta);
    const exact::Number rootLambda = e.field.lift(rootOf(e.lambda));
    const exact::Number rootDeltaLambda = e.field.mul(e.field.lift(rootDelta), rootLambda);
    const exact::Rational deltaLambda = e.delta * e.lambda;
    e.frame.id = newRayContextId();
    e.frame.direction.root = e.field.lift(rootDelta);
    e.frame.axisV.root = rootLambda;
    e.frame.axisU.root = rootDeltaLambda;
    for (int i = 0; i < 3; ++i) {
        e.frame.center[i] = e.center[i];
        e.frame.direction.rational[i] = e.direction[i] / e.delta;
        e.frame.axisV.rational[i] = e.upOrth[i] / e.lambda;
        e.frame.axisU.rational[i] = e.horizontal[i] / deltaLambda;
    }

    // The double basis the fast path uses: the Gram-Schmidt basis of the assignment, taken
    // from a 512-bit evaluation of the exact one and rounded to double. (Gram-Schmidt in double
    // itself cancels when up is nearly parallel to direction, leaving a basis that is neither
    // orthogonal nor unit.) The bounds then measure the remaining distance from the exact
    // basis; the evaluation's own error (below 2^-500 relative) the 2^-200 slack covers.
    m_center = c;
    m_size = size.value;
    mpf_class sqrtDelta(0, 512), sqrtLambda(0, 512);
    sqrtDelta = sqrt(mpf_class(e.delta, 512));
    sqrtLambda = sqrt(mpf_class(e.lambda, 512));
    mpf_class dExact[3], upExact[3], hExact[3];
    for (int i = 0; i < 3; ++i) {
        dExact[i] = mpf_class(mpf_class(e.direction[i], 512) / sqrtDelta, 512);
        upExact[i] = mpf_class(mpf_class(e.upOrth[i], 512) / sqrtLambda, 512);
        hExact[i] = mpf_class(mpf_class(e.horizontal[i], 512) / (sqrtDelta * sqrtLambda), 512);
        m_direction[i] = dExact[i].get_d();
        m_up[i] = upExact[i].get_d();
        m_horizontal[i] = hExact[i].get_d();
    }
    double basisError = 0.0;
    double directionError = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double dErr = std::fabs(mpf_class(mpf_class(m_direction[i], 512) - dExact[i]).get_d());
        const double uErr = std::fabs(mpf_class(mpf_class(m_up[i], 512) - upExact[i]).get_d());
        const double hErr = std::fabs(mpf_class(mpf_class(m_horizontal[i], 512) - hExact[i]).get_d());
        directionError = std::max(directionError, dErr);
        basisError = std::max({basisError, dErr, uErr, hErr});
    }
    basisError = basisError * (1 + 4 * kUnitRoundoff) + 0x1p-200;
    directionError = directionError * (1 + 4 * kUnitRoundoff) + 0x1p-200;

    // The origin center + u h + v up' with |u|, |v| <= size/2 (see generateRay): each product
    // errs by |u| (gamma(5) (1 + e_basis) + e_basis), the two sums and the rounded inputs by
    // gamma(3) of the magnitudes; gamma(8) (1 + e_basis) bounds it all with room to spare.
    const double cMax = std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)}) *
                        (1 + 2 * kUnitRoundoff);
    const double reach = m_size * (1 + 2 * kUnitRoundoff);  // |u| + |v| <= size
    m_context.originError =
        roundBoundUp((cMax + reach) * gamma(8) * (1 + basisError) * 2 + reach * basisError);
    m_context.directionError = directionError;
    m_context.method = IntersectionMethod::Exact;
    m_context.exactSource = this;
    m_parallel = ParallelRays{m_direction, m_center, m_horizontal, m_up, basisError, reach / 2};
    m_context.parallel = &m_parallel;
    m_context.id = newRayContextId();
}

Ray OrthographicCamera::generateRay(glm::vec2 point) {
    const double u = (static_cast<double>(point.x) - 0.5) * m_size;
    const double v = (static_cast<double>(point.y) - 0.5) * m_size;
    return Ray(m_center + u * m_horizontal + v * m_up, m_direction);
}

void OrthographicCamera::setIntersectionMethod(IntersectionMethod method) {
    m_context.method = method;
    m_context.id = newRayContextId();  // structures built for the old method's rays are stale
}

uint64_t newRayContextId() {
    static std::atomic<uint64_t> next{1};
    return next.fetch_add(1);
}

float OrthographicCamera::getTMin() const { return -std::numeric_limits<float>::infinity(); }

exact::ExactRay OrthographicCamera::exactRay(const ScreenSample& s) const {
    // u = (x - 1/2) size = (2 xNumerator - denominator) size / (2 denominator), in integers
    // with one reduction at the end.
    const ExactBasis& e = *m_exact;
    auto planeCoordinate = [&](int64_t numerator) {
        exact::Rational q;
        mpz_set_si(q.get_num_mpz_t(), static_cast<long>(2 * numerator - s.denominator));
        mpz_mul(q.get_num_mpz_t(), q.get_num_mpz_t(), e.size.get_num_mpz_t());
        mpz_set_si(q.get_den_mpz_t(), static_cast<long>(2 * s.denominator));
        mpz_mul(q.get_den_mpz_t(), q.get_den_mpz_t(), e.size.get_den_mpz_t());
        q.canonicalize();
        return q;
    };
    return exact::ExactRay(e.field, e.frame, planeCoordinate(s.xNumerator), planeCoordinate(s.yNumerator));
}

}  // namespace rt
