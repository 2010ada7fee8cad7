// The perspective camera (perspective_camera.h), correctly rounded constants
// (correctly_rounded.h), exact division in a tower, transforms (transform.h) and the .obj
// reader (obj_reader.h).
#include <gtest/gtest.h>

#include <mpfr.h>

#include <glm/geometric.hpp>

#include "raytracer/correctly_rounded.h"
#include "raytracer/diagnostics.h"
#include "raytracer/obj_reader.h"
#include "raytracer/perspective_camera.h"
#include "raytracer/sphere.h"
#include "raytracer/transform.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::kNoTMin;
using test::number;

SceneVec3 vec(const char* x, const char* y, const char* z) { return SceneVec3(number(x), number(y), number(z)); }

using MpfrFunction = int (*)(mpfr_t, const mpfr_t, mpfr_rnd_t);

double nearestDoubleOf(MpfrFunction f, const char* argumentOverPi) {
    // f(pi * q) at 400 bits, rounded to the nearest double: the reference for our 256 bits.
    mpfr_t x, pi;
    mpfr_inits2(400, x, pi, static_cast<mpfr_ptr>(nullptr));
    mpfr_const_pi(pi, MPFR_RNDN);
    mpq_class q(argumentOverPi);
    q.canonicalize();
    mpfr_set_q(x, q.get_mpq_t(), MPFR_RNDN);
    mpfr_mul(x, x, pi, MPFR_RNDN);
    f(x, x, MPFR_RNDN);
    const double d = mpfr_get_d(x, MPFR_RNDN);
    mpfr_clears(x, pi, static_cast<mpfr_ptr>(nullptr));
    return d;
}


TEST(CorrectlyRounded, QuarterTurnsAreExact) {
    EXPECT_EQ(tanOfHalfDegrees(number("90")), 1.0);
    EXPECT_EQ(sineCosineOfDegrees(number("90")).sine, 1.0);
    EXPECT_EQ(sineCosineOfDegrees(number("90")).cosine, 0.0);
    EXPECT_EQ(sineCosineOfDegrees(number("-270")).sine, 1.0);
    EXPECT_EQ(sineCosineOfDegrees(number("180")).cosine, -1.0);
    EXPECT_EQ(sineCosineOfDegrees(number("30")).sine, 0.5);  // the nearest double to 1/2
}

TEST(CorrectlyRounded, NearestDoubleOfTheTrueValue) {
    // tan(30 degrees) = 1/sqrt(3); tan(0.5 degrees); sin(1 degree).
    EXPECT_EQ(tanOfHalfDegrees(number("60")), nearestDoubleOf(mpfr_tan, "1/6"));
    EXPECT_EQ(tanOfHalfDegrees(number("1")), nearestDoubleOf(mpfr_tan, "1/360"));
    EXPECT_EQ(sineCosineOfDegrees(number("1")).sine, nearestDoubleOf(mpfr_sin, "1/180"));
}

TEST(TowerInverse, InvertsAcrossLevels) {
    exact::Tower K;
    K.extend(exact::Number{exact::Rational(2)});  // sqrt 2
    const exact::Number a{exact::Rational(1), exact::Rational(1)};  // 1 + sqrt 2
    const exact::Number inv = K.inverse(a);                       // sqrt 2 - 1
    EXPECT_EQ(inv[0], exact::Rational(-1));
    EXPECT_EQ(inv[1], exact::Rational(1));
    EXPECT_EQ(K.sign(K.sub(K.mul(a, inv), K.constant(1))), 0);
    // sqrt 8 over sqrt 2 is 2 sqrt 2, already in the field: 1 / (sqrt 2 + sqrt 8) = sqrt 2 / 6.
    K.extend(K.constant(8));
    exact::Number b(4);
    b[1] = 1;  // sqrt 2
    b[2] = 1;  // sqrt 8
    const exact::Number invB = K.inverse(b);
    EXPECT_EQ(K.sign(K.sub(K.mul(b, invB), K.constant(1))), 0);
    EXPECT_THROW(K.inverse(K.constant(0)), std::domain_error);
}

TEST(PerspectiveCamera, CentreRayAlongTheDirectionAndTMinZero) {
    PerspectiveCamera camera(vec("0", "0", "10"), vec("0", "0", "-2"), vec("0", "1", "0"), number("90"));
    EXPECT_EQ(camera.getTMin(), 0.0f);
    EXPECT_EQ(camera.tanHalfAngle(), 1.0);
    const Ray centre = camera.generateRay(ScreenSample{1, 1, 2});
    EXPECT_EQ(centre.getOrigin(), glm::dvec3(0, 0, 10));
    EXPECT_EQ(centre.getDirection(), glm::dvec3(0, 0, -1));
    // The right edge of the screen: 45 degrees off the axis (angle is the full field of view).
    const Ray edge = camera.generateRay(ScreenSample{2, 1, 2});  // (1, 1/2)
    EXPECT_NEAR(edge.getDirection().x, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(edge.getDirection().z, -std::sqrt(0.5), 1e-15);
}

TEST(PerspectiveCamera, ExactRayIsUnitAndAgreesWithTheDoubleRay) {
    PerspectiveCamera camera(vec("0.1", "-2.7", "3.3"), vec("1", "2", "3"), vec("0.5", "1", "-7"), number("37"));
    const RayContext& ctx = camera.context();
    for (const ScreenSample& s : {ScreenSample{1, 1, 2}, ScreenSample{3, 1, 7}, ScreenSample{399, 1, 400}}) {
        const Ray ray = camera.generateRay(s);
        const exact::ExactRay exactRay = camera.exactRay(s);
        const exact::Tower& K = exactRay.field;
        exact::Number norm = K.constant(0);
        for (int i = 0; i < 3; ++i) norm = K.add(norm, K.mul(exactRay.direction()[i], exactRay.direction()[i]));
        EXPECT_EQ(K.sign(K.sub(norm, K.constant(1))), 0);
        for (int i = 0; i < 3; ++i) {
            exact::Rational lo, hi;
            mpq_set_d(lo.get_mpq_t(), ray.getDirection()[i] - ctx.directionError);
            mpq_set_d(hi.get_mpq_t(), ray.getDirection()[i] + ctx.directionError);
            EXPECT_GE(K.sign(K.sub(exactRay.direction()[i], K.constant(lo))), 0);
            EXPECT_LE(K.sign(K.sub(exactRay.direction()[i], K.constant(hi))), 0);
        }
    }
}

TEST(PerspectiveCamera, BadAnglesAreRefused) {
    for (const char* a : {"0", "180", "-5", "200"})
        EXPECT_THROW(PerspectiveCamera(vec("0", "0", "0"), vec("0", "0", "-1"), vec("0", "1", "0"), number(a)),
                     InvalidCamera)
            << a;
}

TEST(Transform, TIsAWorldTAndNormalsUseTheInverseTranspose) {
    // A unit sphere scaled by (2, 1, 1): seen from x = 10 along -x it is hit at t = 8; from
    // z = 10 along -z at t = 9; at (sqrt 2, 0, sqrt 2 / 2) its normal is (1, 0, 2) / sqrt 5.
    Sphere sphere(glm::dvec3(0.0), 1.0, &test::red);
    Transform t(ExactMatrix::scale(2, 1, 1), &sphere);
    Hit h;
    ASSERT_TRUE(t.intersect(Ray({10, 0, 0}, {-1, 0, 0}), h, kNoTMin));
    EXPECT_DOUBLE_EQ(h.getT(), 8.0);
    Hit h2;
    ASSERT_TRUE(t.intersect(Ray({0, 0, 10}, {0, 0, -1}), h2, kNoTMin));
    EXPECT_DOUBLE_EQ(h2.getT(), 9.0);
    const double r2 = std::sqrt(2.0);
    const Ray diagonal({r2, 0, 10}, {0, 0, -1});
    Hit h3;
    ASSERT_TRUE(t.intersect(diagonal, h3, kNoTMin));
    const glm::dvec3 n = t.normalAt(diagonal, h3, kNoTMin);
    EXPECT_NEAR(n.x, 1 / std::sqrt(5.0), 1e-12);
    EXPECT_NEAR(n.y, 0.0, 1e-12);
    EXPECT_NEAR(n.z, 2 / std::sqrt(5.0), 1e-12);
    EXPECT_THROW(Transform(ExactMatrix::scale(1, 0, 1), &sphere), std::invalid_argument);
}

TEST(Transform, CourseOrderLastListedIsAppliedFirst) {
    // Translate then scale: M = T S, so the point (1, 0, 0) of the object goes to S first.
    const ExactMatrix m = ExactMatrix::translate(5, 0, 0) * ExactMatrix::scale(2, 2, 2);
    EXPECT_EQ(m.at(0, 0), exact::Rational(2));
    EXPECT_EQ(m.at(0, 3), exact::Rational(5));
    Sphere sphere(glm::dvec3(0.0), 1.0, &test::red);
    Transform t(m, &sphere);
    Hit h;
    ASSERT_TRUE(t.intersect(Ray({20, 0, 0}, {-1, 0, 0}), h, kNoTMin));
    EXPECT_DOUBLE_EQ(h.getT(), 13.0);  // the sphere spans x = 3..7
}

TEST(ObjReader, VerticesFacesCommentsAndSlashForms) {
    const ObjMesh mesh = parseObj("# a square\nv 0 0 0\nv 1 0 0\r\nv 1 1 0\nv 0 1 0\n\nf 1 2 3\nf 1/1 3/3/3 4//4\n", "sq.obj");
    ASSERT_EQ(mesh.vertices.size(), 4u);
    ASSERT_EQ(mesh.faces.size(), 2u);
    EXPECT_EQ(mesh.faces[1][1], 2u);
    EXPECT_EQ(mesh.faces[1][2], 3u);
}

std::string objError(const char* text) {
    try {
        parseObj(text, "m.obj");
    } catch (const ParseError& e) {
        return formatParseError(e);
    }
    return "no error";
}

TEST(ObjReader, ErrorsNameTheObjFileLineAndColumn) {
    EXPECT_EQ(objError("v 0 0 0\nvt 0 0\n"), "m.obj:2:1: error: expected 'v', 'f' or a '#' comment, found 'vt'");
    EXPECT_EQ(objError("v 0 0 x\n"), "m.obj:1:7: error: expected a number in a vertex, found 'x'");
    EXPECT_EQ(objError("v 0 0 0\nf 1 1 2\n"), "m.obj:2:7: error: vertex index 2 is out of range: the file has 1 vertices");
    EXPECT_EQ(objError("v 0 0 0\nf 1 1\n"), "m.obj:2:6: error: a face line is 'f i j k' (a triangle), found 2 indices");
    EXPECT_EQ(objError("v 0 0 0\nf 0 1 1\n"), "m.obj:2:3: error: expected a vertex index from 1 in a face, found '0'");
    EXPECT_EQ(objError("v 1 2\n"), "m.obj:1:6: error: a vertex line is 'v x y z', found 2 numbers");
}

}  // namespace
}  // namespace rt
