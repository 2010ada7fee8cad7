#include "raytracer/perspective_camera.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>

#include "raytracer/correctly_rounded.h"
#include "raytracer/ray.h"
#include "raytracer/robust.h"
#include "raytracer/scene_grammar.h"

namespace rt {

PerspectiveCamera::PerspectiveCamera(const SceneVec3& center, const SceneVec3& direction,
                                     const SceneVec3& up, const SceneNumber& angleDegrees)
    : m_basis(std::make_unique<CameraBasis>(center, direction, up)) {
    const exact::Rational angle = exact::toRational(angleDegrees);
    if (angle <= 0 || angle >= 180)
        throw InvalidCamera(InvalidCamera::Field::Angle,
                            "camera angle must be between 0 and 180 degrees (exclusive)");
    m_tanHalf = tanOfHalfDegrees(angleDegrees);
    if (!(m_tanHalf > 0) || !std::isfinite(m_tanHalf) || m_tanHalf > 1e100)
        throw InvalidCamera(InvalidCamera::Field::Angle, "camera angle is too close to 0 or 180 degrees");
    mpq_set_d(m_exactTanHalf.get_mpq_t(), m_tanHalf);

    // Origin: the centre, rounded once by the parser. Direction: w = d + a h + b up' with
    // |a|, |b| <= T = tan(angle/2) (screen points in the view), each coordinate of the basis
    // within e of the exact one, a and b within 2u of theirs: |w_i - exact| <= (1 + 2T)(e +
    // gamma(6)). The exact |w| >= 1 (d, h, up' orthonormal), and normalising maps an error
    // of |dw| to at most 2 |dw| / |w|, in the Euclidean norm (<= sqrt(3) of the component
    // bound); the normalisation itself rounds a few more times. 4 sqrt(3) < 8.
    const CameraBasis& b = *m_basis;
    const double cMax = std::max({std::fabs(b.centerDouble.x), std::fabs(b.centerDouble.y),
                                  std::fabs(b.centerDouble.z)});
    m_context.originError = roundBoundUp(kUnitRoundoff * cMax);
    const double T = m_tanHalf * (1 + 4 * kUnitRoundoff);
    m_context.directionError = roundBoundUp(8 * (1 + 2 * T) * (b.basisError + gamma(6)) + gamma(8));
    m_context.arithmetic.exact = true;
    m_context.exactSource = this;
    m_context.parallel = nullptr;
    m_context.id = newRayContextId();
}

PerspectiveCamera::~PerspectiveCamera() = default;

glm::dvec3 PerspectiveCamera::unitDirection(double a, double c) const {
    const CameraBasis& b = *m_basis;
    const glm::dvec3 w = b.direction + a * b.horizontal + c * b.up;
    return w / squareRoot(w.x * w.x + w.y * w.y + w.z * w.z);
}

Ray PerspectiveCamera::generateRay(const ScreenSample& s) const {
    const double inv = 1.0 / static_cast<double>(s.denominator);
    const double a = static_cast<double>(2 * s.xNumerator - s.denominator) * inv * m_tanHalf;
    const double c = static_cast<double>(2 * s.yNumerator - s.denominator) * inv * m_tanHalf;
    return Ray(m_basis->centerDouble, unitDirection(a, c), m_context, s);
}

void PerspectiveCamera::generateRays(const ScreenSample* samples, int n, std::vector<Ray>& out) const {
    // One ray's arithmetic is a chain of a division, a root and a division: two rays to a
    // vector, and a tile's rays in one loop, keep several chains in flight. generateRay's
    // expressions, operation for operation: a = ((2x - den) inv) tanHalf, w = (d + a h) + c up,
    // |w|^2 = (wx^2 + wy^2) + wz^2, w / |w|.
    const CameraBasis& b = *m_basis;
    const __m128d tanHalf = _mm_set1_pd(m_tanHalf);
    const __m128d one = _mm_set1_pd(1.0);
    int k = 0;
    for (; k + 1 < n; k += 2) {
        const ScreenSample& s0 = samples[k];
        const ScreenSample& s1 = samples[k + 1];
        const __m128d inv = _mm_div_pd(one, _mm_set_pd(static_cast<double>(s1.denominator),
                                                         static_cast<double>(s0.denominator)));
        const __m128d x = _mm_set_pd(static_cast<double>(2 * s1.xNumerator - s1.denominator),
                                     static_cast<double>(2 * s0.xNumerator - s0.denominator));
        const __m128d y = _mm_set_pd(static_cast<double>(2 * s1.yNumerator - s1.denominator),
                                     static_cast<double>(2 * s0.yNumerator - s0.denominator));
        const __m128d a = _mm_mul_pd(_mm_mul_pd(x, inv), tanHalf);
        const __m128d c = _mm_mul_pd(_mm_mul_pd(y, inv), tanHalf);
        __m128d w[3];
        for (int i = 0; i < 3; ++i)
            w[i] = _mm_add_pd(_mm_add_pd(_mm_set1_pd(b.direction[i]), _mm_mul_pd(a, _mm_set1_pd(b.horizontal[i]))),
                              _mm_mul_pd(c, _mm_set1_pd(b.up[i])));
        const __m128d length2 =
            _mm_add_pd(_mm_add_pd(_mm_mul_pd(w[0], w[0]), _mm_mul_pd(w[1], w[1])), _mm_mul_pd(w[2], w[2]));
        const __m128d length = _mm_sqrt_pd(length2);
        alignas(16) double d[3][2];
        for (int i = 0; i < 3; ++i) _mm_store_pd(d[i], _mm_div_pd(w[i], length));
        out.emplace_back(b.centerDouble, glm::dvec3(d[0][0], d[1][0], d[2][0]), m_context, s0);
        out.emplace_back(b.centerDouble, glm::dvec3(d[0][1], d[1][1], d[2][1]), m_context, s1);
    }
    for (; k < n; ++k) out.push_back(generateRay(samples[k]));
}

Ray PerspectiveCamera::generateRay(glm::vec2 point) {
    const double a = (2.0 * point.x - 1.0) * m_tanHalf;
    const double c = (2.0 * point.y - 1.0) * m_tanHalf;
    return Ray(m_basis->centerDouble, unitDirection(a, c));
}

void PerspectiveCamera::setArithmetic(const RayArithmetic& arithmetic) {
    m_context.arithmetic = arithmetic;
    m_context.id = newRayContextId();
}

exact::ExactRay PerspectiveCamera::exactRay(const ScreenSample& s) const {
    const CameraBasis& b = *m_basis;
    exact::Tower field = b.field;
    auto screen = [&s](int64_t numerator) {  // 2x - 1 for x = numerator / denominator
        exact::Rational q(mpz_class(static_cast<long>(2 * numerator - s.denominator)),
                          mpz_class(static_cast<long>(s.denominator)));
        q.canonicalize();
        return q;
    };
    const exact::Rational a = screen(s.xNumerator) * m_exactTanHalf;
    const exact::Rational c = screen(s.yNumerator) * m_exactTanHalf;
    exact::Vec3 w;
    for (int i = 0; i < 3; ++i)
        w[i] = field.add(field.add(b.frame.direction.coordinate(field, i),
                                   field.scale(b.frame.axisU.coordinate(field, i), a)),
                         field.scale(b.frame.axisV.coordinate(field, i), c));
    // |w|^2 >= 1: its root is the new level; the unit direction is w sqrt(|w|^2) / |w|^2.
    const exact::Number length2 = field.add(field.add(field.mul(w[0], w[0]), field.mul(w[1], w[1])), field.mul(w[2], w[2]));
    field.extend(length2);
    exact::Number root(size_t{1} << field.levels());
    root[size_t{1} << (field.levels() - 1)] = 1;
    const exact::Number scale = field.mul(root, field.inverse(field.lift(length2)));
    exact::Vec3 origin, direction;
    for (int i = 0; i < 3; ++i) {
        origin[i] = field.constant(b.center[i]);
        direction[i] = field.mul(field.lift(w[i]), scale);
    }
    return exact::ExactRay(std::move(field), std::move(origin), std::move(direction));
}

std::optional<exact::Vec3> PerspectiveCamera::exactViewDirection(const exact::ExactRay& ray) const {
    // The basis's d, an element of the basis's field, which the ray's field extends.
    const CameraBasis& b = *m_basis;
    exact::Vec3 d;
    for (int i = 0; i < 3; ++i) d[i] = ray.field.lift(b.frame.direction.coordinate(b.field, i));
    return d;
}

// The scene grammar's rule (scene_grammar.h): the frame, then the full field of view in degrees.
namespace {

void parsePerspectiveCamera(SceneParser& in) {
    const Token keyword = in.tokens().next();
    in.expectOpen(keyword);
    const CameraFrame frame = parseCameraFrame(in);
    const Token angleKw = in.expectKeyword("angle");
    const Token angleToken = in.tokens().peek();
    const SceneNumber angle = in.parseNumber(angleKw);
    try {
        // tmin 0: from inside, a sphere's far side shows; backFacesPossible (back_faces.h)
        // tells from where the centre is, once the spheres are known.
        in.scene().camera = std::make_unique<PerspectiveCamera>(frame.center, frame.direction, frame.up, angle);
    } catch (const InvalidCamera& e) {
        failCamera(in, e, frame, angleKw, angleToken);
    }
    in.expectClose(keyword);
}

}  // namespace

namespace rules {
extern const CameraRule perspective_camera{
    "PerspectiveCamera", "PerspectiveCamera { center V direction V up V angle N }", parsePerspectiveCamera};
}  // namespace rules

}  // namespace rt
