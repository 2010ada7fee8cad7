#include "raytracer/orthographic_camera.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "raytracer/robust.h"
#include "raytracer/scene_grammar.h"

namespace rt {

// The camera as the scene wrote it, in exact arithmetic (see exact.h for the field K).
struct OrthographicCamera::ExactBasis {
    CameraBasis basis;
    exact::Rational size;
};

namespace {

SceneVec3 sceneVec(const glm::dvec3& v) { return SceneVec3(v.x, v.y, v.z); }

}  // namespace

OrthographicCamera::OrthographicCamera(const glm::dvec3& center, const glm::dvec3& direction,
                                       const glm::dvec3& up, double size)
    : OrthographicCamera(sceneVec(center), sceneVec(direction), sceneVec(up), SceneNumber(size)) {}

OrthographicCamera::~OrthographicCamera() = default;

OrthographicCamera::OrthographicCamera(const SceneVec3& center, const SceneVec3& direction,
                                       const SceneVec3& up, const SceneNumber& size) {
    CameraBasis basis(center, direction, up);  // validates center, direction and up first
    if (!(size.value > 0) || !isGeometryMagnitude(size.value))
        throw InvalidCamera(InvalidCamera::Field::Size, "camera size must be positive, at most 1e100");
    m_exact = std::make_unique<ExactBasis>(ExactBasis{std::move(basis), exact::toRational(size)});
    const CameraBasis& b = m_exact->basis;
    if (m_exact->size <= 0)
        throw InvalidCamera(InvalidCamera::Field::Size, "camera size must be positive, at most 1e100");
    const glm::dvec3& c = b.centerDouble;
    m_center = c;
    m_size = size.value;
    m_direction = b.direction;
    m_up = b.up;
    m_horizontal = b.horizontal;
    const double basisError = b.basisError;
    const double directionError = b.directionError;

    // The origin center + u h + v up' with |u|, |v| <= size/2 (see generateRay): each product
    // errs by |u| (gamma(5) (1 + e_basis) + e_basis), the two sums and the rounded inputs by
    // gamma(3) of the magnitudes; gamma(8) (1 + e_basis) bounds it all with room to spare.
    const double cMax = std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)}) *
                        (1 + 2 * kUnitRoundoff);
    const double reach = m_size * (1 + 2 * kUnitRoundoff);  // |u| + |v| <= size
    m_context.originError =
        roundBoundUp((cMax + reach) * gamma(8) * (1 + basisError) * 2 + reach * basisError);
    m_context.directionError = directionError;
    m_context.arithmetic.exact = true;
    m_context.exactSource = this;
    m_parallel = ParallelRays{m_direction, m_center, m_horizontal, m_up, basisError, reach / 2, m_size};
    m_context.parallel = &m_parallel;
    m_context.id = newRayContextId();
}

Ray OrthographicCamera::generateRay(glm::vec2 point) {
    const double u = (static_cast<double>(point.x) - 0.5) * m_size;
    const double v = (static_cast<double>(point.y) - 0.5) * m_size;
    return Ray(m_center + u * m_horizontal + v * m_up, m_direction);
}

void OrthographicCamera::setArithmetic(const RayArithmetic& arithmetic) {
    m_context.arithmetic = arithmetic;
    m_context.id = newRayContextId();  // structures built for the old arithmetic's rays are stale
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
    return exact::ExactRay(e.basis.field, e.basis.frame, planeCoordinate(s.xNumerator), planeCoordinate(s.yNumerator));
}

// The scene grammar's rule (scene_grammar.h): the frame, then a positive size.
namespace {

void parseOrthographicCamera(SceneParser& in) {
    const Token keyword = in.tokens().next();
    in.expectOpen(keyword);
    const CameraFrame frame = parseCameraFrame(in);
    const Token sizeKw = in.expectKeyword("size");
    const Token sizeToken = in.tokens().peek();
    const SceneNumber size = in.parseNumber(sizeKw);
    if (!(size.value > 0)) in.fail(sizeToken, "camera size must be positive, found " + describe(sizeToken));
    try {
        in.scene().camera = std::make_unique<OrthographicCamera>(frame.center, frame.direction, frame.up, size);
    } catch (const InvalidCamera& e) {
        failCamera(in, e, frame, sizeKw, sizeToken);
    }
    in.expectClose(keyword);
}

}  // namespace

namespace rules {
extern const CameraRule orthographic_camera{
    "OrthographicCamera", "OrthographicCamera { center V direction V up V size N }", parseOrthographicCamera};
}  // namespace rules

}  // namespace rt
