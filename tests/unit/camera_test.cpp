// OrthographicCamera: its basis, the rays it generates for screen points, its validation, the
// pixel-to-screen mapping (renderer.h), and the agreement of its double and exact rays.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "raytracer/exact.h"
#include "raytracer/intersection_method.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_number.h"

namespace rt {
namespace {

using exact::Rational;

Rational exactOf(double d) {
    Rational q;
    mpq_set_d(q.get_mpq_t(), d);
    return q;
}

SceneNumber number(const char* text) {
    SceneNumber n;
    EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok) << text;
    return n;
}

void expectVec(const glm::dvec3& actual, const glm::dvec3& expected) {
    EXPECT_EQ(actual.x, expected.x);
    EXPECT_EQ(actual.y, expected.y);
    EXPECT_EQ(actual.z, expected.z);
}

TEST(OrthographicCamera, BasisFromUnnormalisedDirectionAndSlantedUp) {
    // direction (0,0,-2) normalises to (0,0,-1); up (0,1,1) loses its part along it.
    OrthographicCamera camera({0, 0, 0}, {0, 0, -2}, {0, 1, 1}, 1.0);
    expectVec(camera.getDirection(), {0, 0, -1});
    expectVec(camera.getUp(), {0, 1, 0});
    expectVec(camera.getHorizontal(), {1, 0, 0});  // direction x up
}

TEST(OrthographicCamera, BasisIsOrthonormalAndRightHanded) {
    const glm::dvec3 direction(1, 2, 3);
    const glm::dvec3 up(0.5, 1, -7);
    OrthographicCamera camera({1, 2, 3}, direction, up, 2.0);
    const glm::dvec3 d = camera.getDirection(), u = camera.getUp(), h = camera.getHorizontal();
    constexpr double kTol = 1e-15;
    EXPECT_NEAR(glm::length(d), 1.0, kTol);
    EXPECT_NEAR(glm::length(u), 1.0, kTol);
    EXPECT_NEAR(glm::length(h), 1.0, kTol);
    EXPECT_NEAR(glm::dot(d, u), 0.0, kTol);
    EXPECT_NEAR(glm::dot(d, h), 0.0, kTol);
    EXPECT_NEAR(glm::dot(u, h), 0.0, kTol);
    // d is along direction, up' in the plane of up and direction on up's side.
    EXPECT_NEAR(glm::length(glm::cross(d, direction)), 0.0, 1e-14);
    EXPECT_GT(glm::dot(d, direction), 0.0);
    EXPECT_NEAR(glm::dot(glm::cross(direction, up), u), 0.0, 1e-14);
    EXPECT_GT(glm::dot(u, up), 0.0);
    // horizontal = direction x up, so (horizontal, up, -direction) is right-handed.
    // (Each basis vector is the exact one rounded, so the computed cross product agrees to
    // rounding, not to the bit.)
    const glm::dvec3 c = glm::cross(d, u);
    EXPECT_NEAR(h.x, c.x, kTol);
    EXPECT_NEAR(h.y, c.y, kTol);
    EXPECT_NEAR(h.z, c.z, kTol);
    EXPECT_NEAR(glm::dot(glm::cross(h, u), -d), 1.0, kTol);
}

TEST(OrthographicCamera, ScreenCornersAndCentre) {
    OrthographicCamera camera({1, 2, 3}, {0, 0, -1}, {0, 1, 0}, 4.0);
    const Ray bottomLeft = camera.generateRay(glm::vec2(0.0f, 0.0f));
    expectVec(bottomLeft.getOrigin(), {-1, 0, 3});  // center - size/2 (up + horizontal)
    expectVec(bottomLeft.getDirection(), {0, 0, -1});
    const Ray topRight = camera.generateRay(glm::vec2(1.0f, 1.0f));
    expectVec(topRight.getOrigin(), {3, 4, 3});  // center + size/2 (up + horizontal)
    expectVec(topRight.getDirection(), {0, 0, -1});
    expectVec(camera.generateRay(glm::vec2(0.5f, 0.5f)).getOrigin(), {1, 2, 3});
    expectVec(camera.generateRay(glm::vec2(1.0f, 0.0f)).getOrigin(), {3, 0, 3});
    expectVec(camera.generateRay(glm::vec2(0.0f, 1.0f)).getOrigin(), {-1, 4, 3});
}

TEST(OrthographicCamera, ScreenSamplesGiveTheSameRays) {
    OrthographicCamera camera({1, 2, 3}, {0, 0, -1}, {0, 1, 0}, 4.0);
    expectVec(camera.generateRay(ScreenSample{0, 0, 1}).getOrigin(), {-1, 0, 3});
    expectVec(camera.generateRay(ScreenSample{1, 1, 1}).getOrigin(), {3, 4, 3});
    expectVec(camera.generateRay(ScreenSample{1, 1, 2}).getOrigin(), {1, 2, 3});
    expectVec(camera.generateRay(ScreenSample{3, 1, 4}).getOrigin(), {2, 1, 3});
    const Ray r = camera.generateRay(ScreenSample{3, 1, 4});
    expectVec(r.getDirection(), {0, 0, -1});
    EXPECT_EQ(r.sample().xNumerator, 3);
    EXPECT_EQ(r.sample().yNumerator, 1);
    EXPECT_EQ(r.sample().denominator, 4);
    EXPECT_EQ(&r.context(), &camera.context());
    EXPECT_EQ(r.context().exactSource, &camera);
}

TEST(OrthographicCamera, TMinIsMinusInfinity) {
    OrthographicCamera camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.0);
    EXPECT_EQ(camera.getTMin(), -std::numeric_limits<float>::infinity());
}

TEST(OrthographicCamera, DefaultsToExactArithmeticAndCanBeSwitched) {
    OrthographicCamera camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.0);
    EXPECT_TRUE(camera.context().arithmetic.exact);
    const uint64_t exactId = camera.context().id;
    camera.setArithmetic(arithmeticOf(IntersectionMethod::FloatAlgebraic));
    const RayArithmetic& a = camera.generateRay(ScreenSample{1, 1, 2}).context().arithmetic;
    EXPECT_FALSE(a.exact);
    EXPECT_TRUE(a.singlePrecision);
    EXPECT_NE(a.sphereRoots, nullptr);
    // Structures built for the exact rays (a plane grid) must not serve these.
    EXPECT_NE(camera.context().id, exactId);
}

// Constructs a camera that must be refused, returning what it was refused for.
struct Refusal {
    InvalidCamera::Field field;
    std::string message;
};

Refusal refusalOf(const glm::dvec3& center, const glm::dvec3& direction, const glm::dvec3& up,
                  double size) {
    try {
        OrthographicCamera camera(center, direction, up, size);
    } catch (const InvalidCamera& e) {
        return {e.field(), e.what()};
    }
    ADD_FAILURE() << "the camera was accepted";
    return {InvalidCamera::Field::Center, ""};
}

TEST(OrthographicCamera, RefusesAZeroDirection) {
    const Refusal r = refusalOf({0, 0, 0}, {0, 0, 0}, {0, 1, 0}, 1.0);
    EXPECT_EQ(r.field, InvalidCamera::Field::Direction);
    EXPECT_EQ(r.message, "camera direction must not be zero");
}

TEST(OrthographicCamera, RefusesUpParallelToDirection) {
    const Refusal r = refusalOf({0, 0, 0}, {0, 0, -1}, {0, 0, 2}, 1.0);
    EXPECT_EQ(r.field, InvalidCamera::Field::Up);
    EXPECT_EQ(r.message, "camera up must not be zero or parallel to direction");
    const Refusal slanted = refusalOf({0, 0, 0}, {1, 2, 3}, {-2, -4, -6}, 1.0);
    EXPECT_EQ(slanted.field, InvalidCamera::Field::Up);
    EXPECT_EQ(slanted.message, "camera up must not be zero or parallel to direction");
    const Refusal zero = refusalOf({0, 0, 0}, {1, 2, 3}, {0, 0, 0}, 1.0);
    EXPECT_EQ(zero.field, InvalidCamera::Field::Up);
    EXPECT_EQ(zero.message, "camera up must not be zero or parallel to direction");
}

// (1, 1 + 2^-52, 0) is not parallel to (1, 1, 0): up' = up - (up.d) d is exactly a multiple of
// (-1, 1, 0), but computed in double it cancels to rounding noise. The basis must still be
// the documented one: up' = (-1, 1, 0) / sqrt2, orthogonal to d, and horizontal = d x up' = z.
TEST(OrthographicCamera, BasisSurvivesACancellingGramSchmidt) {
    OrthographicCamera camera({0, 0, 0}, {1, 1, 0}, {1, 1 + 0x1p-52, 0}, 1.0);
    const glm::dvec3 u = camera.getUp(), h = camera.getHorizontal(), d = camera.getDirection();
    EXPECT_NEAR(glm::dot(d, u), 0.0, 1e-15) << "up (" << u.x << ", " << u.y << ", " << u.z << ")";
    EXPECT_NEAR(u.x, -std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(u.y, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(u.z, 0.0, 1e-15);
    EXPECT_NEAR(glm::length(h), 1.0, 1e-15);
    EXPECT_NEAR(h.z, 1.0, 1e-15);
}

// Coordinates are 0 or of magnitude 1e-100 to 1e100 (scene_number.h), each refusal naming
// its field.
TEST(OrthographicCamera, RefusesCoordinatesBeyondTheGeometryLimits) {
    const Refusal up = refusalOf({0, 0, 0}, {1, 0, 0}, {1, 1e-300, 0}, 1.0);
    EXPECT_EQ(up.field, InvalidCamera::Field::Up);
    EXPECT_EQ(up.message, "camera up coordinates must be 0 or of magnitude 1e-100 to 1e100");
    const Refusal center = refusalOf({0, 2e100, 0}, {1, 0, 0}, {0, 1, 0}, 1.0);
    EXPECT_EQ(center.field, InvalidCamera::Field::Center);
    EXPECT_EQ(center.message, "camera center coordinates must be 0 or of magnitude 1e-100 to 1e100");
    const Refusal direction = refusalOf({0, 0, 0}, {1, 9e-101, 0}, {0, 1, 0}, 1.0);
    EXPECT_EQ(direction.field, InvalidCamera::Field::Direction);
    EXPECT_EQ(direction.message, "camera direction coordinates must be 0 or of magnitude 1e-100 to 1e100");
    EXPECT_EQ(refusalOf({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 2e100).field, InvalidCamera::Field::Size);
    EXPECT_EQ(refusalOf({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1e-101).field, InvalidCamera::Field::Size);
    // The limits themselves are accepted.
    OrthographicCamera atLimits({1e100, -1e-100, 0}, {1e-100, 0, -1e100}, {0, 1e100, 1e-100}, 1e100);
    EXPECT_EQ(atLimits.getSize(), 1e100);
}

TEST(OrthographicCamera, RefusesANonPositiveSize) {
    for (double size : {0.0, -0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
        SCOPED_TRACE(size);
        const Refusal r = refusalOf({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, size);
        EXPECT_EQ(r.field, InvalidCamera::Field::Size);
        EXPECT_EQ(r.message, "camera size must be positive, at most 1e100");
    }
}

TEST(OrthographicCamera, RefusesNonFiniteVectors) {
    const double inf = std::numeric_limits<double>::infinity();
    const Refusal center = refusalOf({inf, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.0);
    EXPECT_EQ(center.field, InvalidCamera::Field::Center);
    EXPECT_EQ(center.message, "camera center coordinates must be 0 or of magnitude 1e-100 to 1e100");
    const Refusal direction = refusalOf({0, 0, 0}, {0, std::nan(""), -1}, {0, 1, 0}, 1.0);
    EXPECT_EQ(direction.field, InvalidCamera::Field::Direction);
    EXPECT_EQ(direction.message, "camera direction coordinates must be 0 or of magnitude 1e-100 to 1e100");
    const Refusal up = refusalOf({0, 0, 0}, {0, 0, -1}, {0, -inf, 0}, 1.0);
    EXPECT_EQ(up.field, InvalidCamera::Field::Up);
    EXPECT_EQ(up.message, "camera up coordinates must be 0 or of magnitude 1e-100 to 1e100");
}

// x = xNumerator / denominator as an exact fraction.
Rational screenX(const ScreenSample& s) { return Rational(s.xNumerator) / Rational(s.denominator); }
Rational screenY(const ScreenSample& s) { return Rational(s.yNumerator) / Rational(s.denominator); }

TEST(PixelSample, SquareImageUsesPixelCentres) {
    // x = (i + 1/2) / W: the course's official images sample pixel centres.
    EXPECT_EQ(screenX(pixelSample(0, 0, 200, 200)), Rational(1, 400));
    EXPECT_EQ(screenY(pixelSample(0, 0, 200, 200)), Rational(1, 400));
    EXPECT_EQ(screenX(pixelSample(199, 199, 200, 200)), Rational(399, 400));
    EXPECT_EQ(screenY(pixelSample(199, 199, 200, 200)), Rational(399, 400));
    EXPECT_EQ(screenX(pixelSample(100, 37, 200, 200)), Rational(201, 400));
    EXPECT_EQ(screenY(pixelSample(100, 37, 200, 200)), Rational(3, 16));  // 75/400
    // One pixel samples the screen's centre.
    EXPECT_EQ(screenX(pixelSample(0, 0, 1, 1)), Rational(1, 2));
    EXPECT_EQ(screenY(pixelSample(0, 0, 1, 1)), Rational(1, 2));
    // Symmetric: pixel i and pixel W-1-i sample x and 1-x.
    EXPECT_EQ(screenX(pixelSample(0, 5, 7, 7)) + screenX(pixelSample(6, 5, 7, 7)), Rational(1));
}

// S = max(W, H); x = (i + 1/2 + (S - W)/2) / S, y = (j + 1/2 + (S - H)/2) / S: the shorter
// side is the centre crop of the square.
TEST(PixelSample, WideImageIsCentredVertically) {
    EXPECT_EQ(screenX(pixelSample(0, 0, 4, 2)), Rational(1, 8));
    EXPECT_EQ(screenY(pixelSample(0, 0, 4, 2)), Rational(3, 8));
    EXPECT_EQ(screenX(pixelSample(3, 1, 4, 2)), Rational(7, 8));
    EXPECT_EQ(screenY(pixelSample(3, 1, 4, 2)), Rational(5, 8));
    EXPECT_EQ(screenY(pixelSample(0, 0, 200, 101)), Rational(1, 4));  // (1/2 + 99/2) / 200
    EXPECT_EQ(screenY(pixelSample(50, 50, 200, 101)), Rational(1, 2));  // the middle row
}

TEST(PixelSample, TallImageIsCentredHorizontally) {
    EXPECT_EQ(screenX(pixelSample(0, 0, 2, 4)), Rational(3, 8));
    EXPECT_EQ(screenY(pixelSample(0, 0, 2, 4)), Rational(1, 8));
    EXPECT_EQ(screenX(pixelSample(1, 3, 2, 4)), Rational(5, 8));
    EXPECT_EQ(screenY(pixelSample(1, 3, 2, 4)), Rational(7, 8));
    EXPECT_EQ(screenX(pixelSample(0, 0, 1, 65535)), Rational(1, 2));
}

TEST(PixelSample, LargestImageDoesNotOverflow) {
    const ScreenSample s = pixelSample(65534, 65534, 65535, 65535);
    EXPECT_EQ(screenX(s), Rational(2 * 65534 + 1, 2 * 65535));
    EXPECT_EQ(screenY(s), Rational(2 * 65534 + 1, 2 * 65535));
}

// exact - value lies in [-error, error]: decided in the ray's field.
::testing::AssertionResult within(const exact::Tower& field, const exact::Number& exact, double value,
                                  double error) {
    const exact::Number lo = field.constant(exactOf(value) - exactOf(error));
    const exact::Number hi = field.constant(exactOf(value) + exactOf(error));
    if (field.sign(field.sub(exact, lo)) >= 0 && field.sign(field.sub(hi, exact)) >= 0)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << value << " +- " << error << " misses the exact value";
}

TEST(OrthographicCamera, ExactRayAgreesWithTheDoubleRay) {
    // An irrational basis: |D| = sqrt(14), and decimal inputs no double holds exactly.
    const SceneVec3 center(number("0.1"), number("-2.7"), number("3.3"));
    const SceneVec3 direction(number("1"), number("2"), number("3"));
    const SceneVec3 up(number("0.5"), number("1"), number("-7"));
    OrthographicCamera camera(center, direction, up, number("2.5"));
    const RayContext& ctx = camera.context();
    EXPECT_GT(ctx.originError, 0.0);
    EXPECT_LT(ctx.originError, 1e-13);
    EXPECT_GT(ctx.directionError, 0.0);
    EXPECT_LT(ctx.directionError, 1e-15);
    for (const ScreenSample& s : {ScreenSample{0, 0, 1}, ScreenSample{1, 1, 1}, ScreenSample{1, 1, 2},
                                  ScreenSample{1, 3, 7}, pixelSample(17, 190, 200, 200),
                                  pixelSample(1, 2, 640, 480)}) {
        SCOPED_TRACE(std::to_string(s.xNumerator) + "/" + std::to_string(s.denominator) + ", " +
                     std::to_string(s.yNumerator) + "/" + std::to_string(s.denominator));
        const Ray ray = camera.generateRay(s);
        const exact::ExactRay exactRay = camera.exactRay(s);
        for (int i = 0; i < 3; ++i) {
            EXPECT_TRUE(within(exactRay.field, exactRay.origin()[i], ray.getOrigin()[i], ctx.originError));
            EXPECT_TRUE(within(exactRay.field, exactRay.direction()[i], ray.getDirection()[i],
                               ctx.directionError));
        }
        // The exact direction is exactly a unit vector.
        const exact::Tower& K = exactRay.field;
        const exact::Number norm =
            K.add(K.add(K.mul(exactRay.direction()[0], exactRay.direction()[0]),
                        K.mul(exactRay.direction()[1], exactRay.direction()[1])),
                  K.mul(exactRay.direction()[2], exactRay.direction()[2]));
        EXPECT_EQ(K.sign(K.sub(norm, K.constant(Rational(1)))), 0);
    }
}

// The exact origin is center + (x - 1/2) size horizontal + (y - 1/2) size up with the basis
// of the exact inputs: for an axis-aligned camera it is rational and equal to the double one.
TEST(OrthographicCamera, ExactRayOfAnAxisAlignedCamera) {
    OrthographicCamera camera({1, 2, 3}, {0, 0, -5}, {0, 3, 0}, 4.0);
    const exact::ExactRay r = camera.exactRay(ScreenSample{3, 1, 4});  // origin (2, 1, 3)
    const exact::Tower& K = r.field;
    const double origin[3] = {2, 1, 3};
    const double direction[3] = {0, 0, -1};
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(K.sign(K.sub(r.origin()[i], K.constant(exactOf(origin[i])))), 0) << i;
        EXPECT_EQ(K.sign(K.sub(r.direction()[i], K.constant(exactOf(direction[i])))), 0) << i;
    }
}

// "0.1" is one tenth in the exact ray, not the double nearest to it.
TEST(OrthographicCamera, ExactRayUsesTheDecimalValues) {
    const SceneVec3 center(number("0.1"), number("0"), number("0"));
    OrthographicCamera camera(center, SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), number("0.2"));
    const exact::ExactRay r = camera.exactRay(ScreenSample{1, 1, 1});  // x = 0.1 + 0.1
    const exact::Tower& K = r.field;
    EXPECT_EQ(K.sign(K.sub(r.origin()[0], K.constant(Rational(1, 5)))), 0);
    EXPECT_EQ(K.sign(K.sub(r.origin()[1], K.constant(Rational(1, 10)))), 0);
    EXPECT_NE(K.sign(K.sub(r.origin()[0], K.constant(exactOf(0.2)))), 0);
}

}  // namespace
}  // namespace rt
