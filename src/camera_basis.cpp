#include "raytracer/camera_basis.h"

#include <algorithm>
#include <cmath>

#include "raytracer/ray.h"
#include "raytracer/robust.h"
#include "raytracer/scene_grammar.h"

namespace rt {

CameraBasis::CameraBasis(const SceneVec3& centerIn, const SceneVec3& directionIn, const SceneVec3& upIn) {
    const glm::dvec3 c(centerIn.x.value, centerIn.y.value, centerIn.z.value);
    const glm::dvec3 d(directionIn.x.value, directionIn.y.value, directionIn.z.value);
    const glm::dvec3 u(upIn.x.value, upIn.y.value, upIn.z.value);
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

    // Exact basis first: it decides what is degenerate.
    exact::Rational D[3], U[3], upOrth[3], H[3];
    for (int i = 0; i < 3; ++i) {
        center[i] = exact::toRational(centerIn[i]);
        D[i] = exact::toRational(directionIn[i]);
        U[i] = exact::toRational(upIn[i]);
    }
    delta = D[0] * D[0] + D[1] * D[1] + D[2] * D[2];
    if (delta == 0) throw InvalidCamera(InvalidCamera::Field::Direction, "camera direction must not be zero");
    const exact::Rational upAlong = (U[0] * D[0] + U[1] * D[1] + U[2] * D[2]) / delta;
    for (int i = 0; i < 3; ++i) upOrth[i] = U[i] - upAlong * D[i];
    lambda = upOrth[0] * upOrth[0] + upOrth[1] * upOrth[1] + upOrth[2] * upOrth[2];
    if (lambda == 0)
        throw InvalidCamera(InvalidCamera::Field::Up, "camera up must not be zero or parallel to direction");
    H[0] = D[1] * upOrth[2] - D[2] * upOrth[1];
    H[1] = D[2] * upOrth[0] - D[0] * upOrth[2];
    H[2] = D[0] * upOrth[1] - D[1] * upOrth[0];
    // sqrt(delta) and sqrt(lambda) as elements of the field: rational, or the basis element
    // sqrt(R) of the level added for them (level k's is coefficient 2^k).
    auto rootOf = [this](const exact::Rational& r) {
        if (auto root = exact::rationalSqrt(r)) return exact::Number{*root};
        field.extend(exact::Number{r});
        exact::Number basisElement(size_t{1} << field.levels());
        basisElement[size_t{1} << (field.levels() - 1)] = 1;
        return basisElement;
    };
    const exact::Number rootDelta = rootOf(delta);
    const exact::Number rootLambda = field.lift(rootOf(lambda));
    const exact::Number rootDeltaLambda = field.mul(field.lift(rootDelta), rootLambda);
    const exact::Rational deltaLambda = delta * lambda;
    frame.id = newRayContextId();
    frame.direction.root = field.lift(rootDelta);
    frame.axisV.root = rootLambda;
    frame.axisU.root = rootDeltaLambda;
    for (int i = 0; i < 3; ++i) {
        frame.center[i] = center[i];
        frame.direction.rational[i] = D[i] / delta;
        frame.axisV.rational[i] = upOrth[i] / lambda;
        frame.axisU.rational[i] = H[i] / deltaLambda;
    }

    // The double basis: the exact one at 512 bits, rounded. The bounds then measure the
    // remaining distance from the exact basis; the evaluation's own error (below 2^-500
    // relative) the 2^-200 slack covers.
    centerDouble = c;
    mpf_class sqrtDelta(0, 512), sqrtLambda(0, 512);
    sqrtDelta = sqrt(mpf_class(delta, 512));
    sqrtLambda = sqrt(mpf_class(lambda, 512));
    mpf_class dExact[3], upExact[3], hExact[3];
    for (int i = 0; i < 3; ++i) {
        dExact[i] = mpf_class(mpf_class(D[i], 512) / sqrtDelta, 512);
        upExact[i] = mpf_class(mpf_class(upOrth[i], 512) / sqrtLambda, 512);
        hExact[i] = mpf_class(mpf_class(H[i], 512) / (sqrtDelta * sqrtLambda), 512);
        direction[i] = dExact[i].get_d();
        up[i] = upExact[i].get_d();
        horizontal[i] = hExact[i].get_d();
    }
    basisError = 0.0;
    directionError = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double dErr = std::fabs(mpf_class(mpf_class(direction[i], 512) - dExact[i]).get_d());
        const double uErr = std::fabs(mpf_class(mpf_class(up[i], 512) - upExact[i]).get_d());
        const double hErr = std::fabs(mpf_class(mpf_class(horizontal[i], 512) - hExact[i]).get_d());
        directionError = std::max(directionError, dErr);
        basisError = std::max({basisError, dErr, uErr, hErr});
    }
    basisError = basisError * (1 + 4 * kUnitRoundoff) + 0x1p-200;
    directionError = directionError * (1 + 4 * kUnitRoundoff) + 0x1p-200;
}

// The cameras' shared start (scene_grammar.h).
CameraFrame parseCameraFrame(SceneParser& in) {
    CameraFrame f;
    f.centerKw = in.expectKeyword("center");
    f.center = in.parseVec3(f.centerKw);
    f.directionKw = in.expectKeyword("direction");
    f.direction = in.parseVec3(f.directionKw);
    f.upKw = in.expectKeyword("up");
    f.up = in.parseVec3(f.upKw);
    return f;
}

void failCamera(const SceneParser& in, const InvalidCamera& e, const CameraFrame& frame, const Token& lastKw,
                const Token& lastToken) {
    const Token& at = e.field() == InvalidCamera::Field::Direction ? frame.directionKw
                      : e.field() == InvalidCamera::Field::Up      ? frame.upKw
                      : e.field() == InvalidCamera::Field::Size    ? lastKw
                      : e.field() == InvalidCamera::Field::Angle   ? lastToken
                                                                    : frame.centerKw;
    in.fail(at, e.what());
}

}  // namespace rt
