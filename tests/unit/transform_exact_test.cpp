// Exact decisions inside a Transform (transform.h): hit or miss, the nearest hit and ties
// against objects inside and outside transforms, and depth bytes, for each primitive. Every
// case here is one that doubles got wrong when the child was intersected in double from the
// rounded inverse (the rays and scenes were chosen so): a tangent or a rim exactly through a
// pixel centre, a tie at every pixel, a depth exactly on a byte boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <gmpxx.h>

#include <glm/geometric.hpp>

#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"
#include "raytracer/sphere.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::number;

constexpr const char* kMaterials =
    "Background { color 0 0 1 }\n"
    "Materials { numMaterials 2 Material { diffuseColor 1 0 0 } Material { diffuseColor 0 1 0 } }\n";

// An orthographic camera looking down -z from (x, y, 10), so a 1x1 image's one ray is the
// line through (x, y) along -z.
std::string lookingDownAt(const char* x, const char* y) {
    return std::string("OrthographicCamera { center ") + x + " " + y + " 10 direction 0 0 -1 up 0 1 0 size 1 }\n";
}

RenderedImages renderText(const std::string& text, int size, const char* dmin, const char* dmax) {
    Scene scene = parseScene(text, "scene.txt");
    RenderSettings settings;
    settings.width = size;
    settings.height = size;
    settings.depth = DepthRange{number(dmin), number(dmax)};
    return render(scene, settings);
}

enum class Seen { Red, Green, Background };

Seen colourAt(const Image& image, int i, int j) {
    const uint8_t* p = image.row(j) + 3 * i;
    if (p[0] == 255 && p[1] == 0 && p[2] == 0) return Seen::Red;
    if (p[0] == 0 && p[1] == 255 && p[2] == 0) return Seen::Green;
    EXPECT_TRUE(p[0] == 0 && p[1] == 0 && p[2] == 255) << "an unexpected colour";
    return Seen::Background;
}

// The one pixel of a 1x1 render: what it sees and its depth byte.
struct OnePixel {
    Seen seen;
    int depth;
};

OnePixel renderOne(const std::string& text, const char* dmin = "9", const char* dmax = "11") {
    const RenderedImages images = renderText(text, 1, dmin, dmax);
    return OnePixel{colourAt(images.color, 0, 0), images.depth.row(0)[0]};
}

std::string oneObject(const std::string& camera, const std::string& object) {
    return camera + kMaterials + "Group { numObjects 1 MaterialIndex 0 " + object + " }\n";
}

TEST(TransformExact, TangentToANonUniformlyScaledSphere) {
    // The ellipsoid's top is at y = 0.43 * 1.3 = 0.559 exactly: that ray touches it (closed
    // primitives), one 10^-20 above misses. Doubles missed the tangent (M^-1 rounded).
    const char* ellipsoid =
        "Transform { Translate 0.1 0 0 Scale 1 0.43 1 Sphere { center -0.1 0 0 radius 1.3 } }";
    EXPECT_EQ(renderOne(oneObject(lookingDownAt("0", "0.559"), ellipsoid)).seen, Seen::Red);
    EXPECT_EQ(renderOne(oneObject(lookingDownAt("0", "0.55900000000000000001"), ellipsoid)).seen,
              Seen::Background);
    // t = 10 exactly at the tangent: 255 (11 - 10) / 2 = 127.5.
    EXPECT_EQ(renderOne(oneObject(lookingDownAt("0", "0.559"), ellipsoid)).depth, 127);
}

TEST(TransformExact, DepthBytesExactlyOnABoundary) {
    // The axis meets the squashed sphere at t = 10 - z - s r: with z + s r = 0.2 or 0.8,
    // 255 (10 - t) is exactly 51 or 204 (doubles gave 50 and 203).
    const std::string camera = lookingDownAt("0", "0");
    EXPECT_EQ(renderOne(oneObject(camera, "Transform { Translate 0 0 0.11 Scale 1 1 0.3 Sphere { center 0 0 0 radius 0.3 } }"),
                        "9", "10").depth,
              51);
    EXPECT_EQ(renderOne(oneObject(camera, "Transform { Translate 0 0 0.722 Scale 1 1 0.13 Sphere { center 0 0 0 radius 0.6 } }"),
                        "9", "10").depth,
              204);
}

// A sphere written twice, once as a Transform of the unit sphere: the same t at every pixel,
// so the one earlier in the file is seen everywhere (doubles showed the later one at 128 of
// the 172 pixels covered, orthographic, and at 41 or 47 in perspective).
std::string twinSpheres(const std::string& camera, bool transformFirst, const char* z) {
    const std::string plain = std::string("Sphere { center 0.1 0.2 ") + z + " radius 0.7 }";
    const std::string transformed =
        std::string("Transform { Translate 0.1 0.2 ") + z + " UniformScale 0.7 Sphere { center 0 0 0 radius 1 } }";
    return camera + kMaterials + "Group { numObjects 2 MaterialIndex 0 " + (transformFirst ? transformed : plain) +
           " MaterialIndex 1 " + (transformFirst ? plain : transformed) + " }\n";
}

int countSeen(const Image& image, Seen what) {
    int n = 0;
    for (int j = 0; j < image.height(); ++j)
        for (int i = 0; i < image.width(); ++i) n += colourAt(image, i, j) == what;
    return n;
}

TEST(TransformExact, TiesWithAnUntransformedSphereGoToTheEarlierOne) {
    const std::string ortho = "OrthographicCamera { center 0.1 0.2 10 direction 0 0 -1 up 0 1 0 size 1.5 }\n";
    const std::string persp = "PerspectiveCamera { center 0 0 0 direction 0.1 0.2 -4.3 up 0 1 0 angle 25 }\n";
    for (const bool transformFirst : {false, true}) {
        const RenderedImages o = renderText(twinSpheres(ortho, transformFirst, "0.3"), 16, "9", "10");
        EXPECT_EQ(countSeen(o.color, Seen::Green), 0) << transformFirst;
        EXPECT_EQ(countSeen(o.color, Seen::Red), 256 - 84) << transformFirst;
        const RenderedImages p = renderText(twinSpheres(persp, transformFirst, "-4.3"), 16, "3", "5");
        EXPECT_EQ(countSeen(p.color, Seen::Green), 0) << transformFirst;
        EXPECT_EQ(countSeen(p.color, Seen::Red), 256 - 144) << transformFirst;
    }
}

TEST(TransformExact, APlaneInsideATransformTiesWithThePlainPlane) {
    // Scale 1 0.3 1 of y = -7 is y = -2.1: the two planes tie wherever the camera sees them,
    // and the earlier is seen, in either order (doubles showed the later one at 2 and at 114
    // of the pixels).
    const std::string camera = "PerspectiveCamera { center 0 0 0 direction 0 -0.3 -1 up 0 1 0 angle 60 }\n";
    const std::string transformed = "Transform { Scale 1 0.3 1 Plane { normal 0 1 0 offset -7 } }";
    const std::string plain = "Plane { normal 0 1 0 offset -2.1 }";
    for (const bool transformFirst : {true, false}) {
        const std::string text = camera + kMaterials + "Group { numObjects 2 MaterialIndex 0 " +
                                 (transformFirst ? transformed : plain) + " MaterialIndex 1 " +
                                 (transformFirst ? plain : transformed) + " }\n";
        const RenderedImages images = renderText(text, 16, "2", "12");
        EXPECT_EQ(countSeen(images.color, Seen::Green), 0) << transformFirst;
        EXPECT_GT(countSeen(images.color, Seen::Red), 100) << transformFirst;
    }
}

TEST(TransformExact, AnEdgeSharedWithAnUntransformedTriangle) {
    // The transformed triangle's edge from (0, 0) to (1, 1) goes to (0.1, 0.2)-(0.4, 0.9),
    // the other triangle's edge; the ray through its midpoint (0.25, 0.55) hits both at t = 10:
    // the earlier is seen (doubles missed the transformed one and showed the other).
    const std::string transformed =
        "Transform { Translate 0.1 0.2 0 Scale 0.3 0.7 1 Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 1 1 0 } }";
    const std::string plain = "Triangle { vertex0 0.1 0.2 0 vertex1 0.4 0.9 0 vertex2 0.1 0.9 0 }";
    const std::string camera = lookingDownAt("0.25", "0.55");
    const OnePixel first = renderOne(camera + kMaterials + "Group { numObjects 2 MaterialIndex 0 " + transformed +
                                     " MaterialIndex 1 " + plain + " }\n");
    EXPECT_EQ(first.seen, Seen::Red);
    EXPECT_EQ(first.depth, 127);
    const OnePixel second = renderOne(camera + kMaterials + "Group { numObjects 2 MaterialIndex 0 " + plain +
                                      " MaterialIndex 1 " + transformed + " }\n");
    EXPECT_EQ(second.seen, Seen::Red);
}

TEST(TransformExact, AGroupInsideATransformSeesTheEarlierTriangleOnTheirSharedEdge) {
    // Two triangles of one group (a mesh) share the diagonal of the unit square, which the
    // transform takes to (0.1, 0.2)-(0.4, 0.9): at the 19 points k/20 along it, in either
    // order, the earlier triangle is seen (doubles showed the later one at 17 of the 38).
    const std::string a = "Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 1 1 0 }";
    const std::string b = "Triangle { vertex0 0 0 0 vertex1 1 1 0 vertex2 0 1 0 }";
    for (int k = 1; k < 20; ++k) {
        const std::string x = std::to_string(100 + 15 * k), y = std::to_string(200 + 35 * k);
        const std::string camera = "OrthographicCamera { center " + x + "e-3 " + y +
                                   "e-3 10 direction 0 0 -1 up 0 1 0 size 1 }\n";
        for (const bool aFirst : {true, false}) {
            const std::string text = camera + kMaterials +
                                     "Group { numObjects 1 Transform { Translate 0.1 0.2 0 Scale 0.3 0.7 1 "
                                     "Group { numObjects 2 MaterialIndex 0 " + (aFirst ? a : b) +
                                     " MaterialIndex 1 " + (aFirst ? b : a) + " } } }\n";
            const OnePixel seen = renderOne(text);
            EXPECT_EQ(seen.seen, Seen::Red) << k << " " << aFirst;
            EXPECT_EQ(seen.depth, 127) << k << " " << aFirst;
        }
    }
}

TEST(TransformExact, NestedTransformsWithAMatrixOfDecimals) {
    // Matrix { 0.1 ... 0.43 ... } over Scale 7 1 1: the ellipsoid's top is at y = 0.43 * 0.7
    // = 0.301 exactly above x = 0.2, where no double product of the rounded matrices lands.
    const char* nested =
        "Transform { Matrix { 0.1 0 0 0.2  0 0.43 0 0  0 0 1 0  0 0 0 1 } "
        "Transform { Scale 7 1 1 Sphere { center 0 0 0 radius 0.7 } } }";
    const OnePixel top = renderOne(oneObject(lookingDownAt("0.2", "0.301"), nested), "8", "11");
    EXPECT_EQ(top.seen, Seen::Red);
    EXPECT_EQ(top.depth, 85);  // t = 10: 255 / 3
    EXPECT_EQ(renderOne(oneObject(lookingDownAt("0.2", "0.30100000000000000001"), nested)).seen, Seen::Background);
}

TEST(TransformExact, ARimOfATransformedCylinderAndCone) {
    // The top cap's rim of the scaled cylinder, at (0.3, 0) and (0, 0.7): hit at t = 9; the
    // base rim of the scaled cone at (0.3, 0): t = 10. Doubles could not tell, and a cylinder
    // or cone that cannot tell in doubles was a miss inside a transform.
    const char* cylinder = "Transform { Scale 0.3 0.7 1 Cylinder { base 0 0 0 top 0 0 1 radius 1 } }";
    const char* cone = "Transform { Scale 0.3 0.3 0.3 Cone { base 0 0 0 apex 0 0 1 radius 1 } }";
    const OnePixel side = renderOne(oneObject(lookingDownAt("0.3", "0"), cylinder), "8", "11");
    EXPECT_EQ(side.seen, Seen::Red);
    EXPECT_EQ(side.depth, 170);
    EXPECT_EQ(renderOne(oneObject(lookingDownAt("0", "0.7"), cylinder), "8", "11").depth, 170);
    EXPECT_EQ(renderOne(oneObject(lookingDownAt("0", "0.70000000000000000001"), cylinder)).seen, Seen::Background);
    const OnePixel rim = renderOne(oneObject(lookingDownAt("0.3", "0"), cone), "8", "11");
    EXPECT_EQ(rim.seen, Seen::Red);
    EXPECT_EQ(rim.depth, 85);
    EXPECT_EQ(renderOne(oneObject(lookingDownAt("0.30000000000000000001", "0"), cone)).seen, Seen::Background);
}

// A sphere's filtered test for a direction of any length (a Transform's object space)
// against exact evaluation: boundedDiscriminantAnyLength's (g/a, b/a) hold the exact values,
// and t = (-b - sqrt(b^2 - a c)) / a of the exact ray, at 320 bits, lies within the bound
// nearestT returns. Seeded per iteration; direction lengths from 1e-4 to 1e4, rays
// near the silhouette half of the time, doubles within the context's bounds of the exact ray.
TEST(TransformExact, SphereBoundHoldsForDirectionsOfAnyLength) {
    using Q = mpq_class;
    auto exactOf = [](double v) {
        Q q;
        mpq_set_d(q.get_mpq_t(), v);
        return q;
    };
    int hits = 0, uncertain = 0;
    for (int i = 0; i < 4000; ++i) {
        std::mt19937_64 rng(static_cast<uint64_t>(i));
        auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
        const double scale = std::pow(10.0, std::floor(uniform(-6, 6)));
        const double length = std::pow(10.0, uniform(-4, 4));
        glm::dvec3 dExact(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
        if (glm::length(dExact) < 0.1) dExact = glm::dvec3(0.3, -0.5, 0.8);
        dExact *= length / glm::length(dExact);
        const glm::dvec3 oExact(scale * uniform(-10, 10), scale * uniform(-10, 10), scale * uniform(-10, 10));
        const double directionError = i % 3 == 0 ? 0.0 : length * std::ldexp(1.0, -std::uniform_int_distribution<int>(20, 52)(rng));
        const double originError = i % 5 == 0 ? 0.0 : scale * std::ldexp(1.0, -std::uniform_int_distribution<int>(10, 52)(rng));
        // The doubles, within the bounds of the exact ray (whose coordinates are doubles too),
        // mostly at the bounds' ends: the bound must hold for the worst case.
        auto sign = [&] { return std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0 : -1.0; };
        const bool extreme = i % 8 != 7;
        glm::dvec3 d, o;
        for (int k = 0; k < 3; ++k) {
            d[k] = dExact[k] + directionError * (extreme ? sign() : uniform(-1, 1));
            o[k] = oExact[k] + originError * (extreme ? sign() : uniform(-1, 1));
        }
        const double radius = scale * std::pow(10.0, uniform(-3, 1));
        const glm::dvec3 unit = dExact / glm::length(dExact);
        const glm::dvec3 side(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
        const glm::dvec3 perpendicular = side - glm::dot(side, unit) * unit;
        const double offset =
            radius * (i % 4 == 0 ? 1 + uniform(-1e-12, 1e-12) : i % 2 == 0 ? 1 + uniform(-1e-6, 1e-6) : uniform(0, 2));
        glm::dvec3 c = oExact + uniform(-100, 100) * scale * unit;
        if (glm::length(perpendicular) > 0) c += perpendicular * (offset / glm::length(perpendicular));
        const Sphere sphere(c, radius, &test::red);

        RayContext context;
        context.arithmetic.exact = true;
        context.originError = originError;
        context.directionError = directionError;
        context.unitDirection = false;
        const auto t = sphere.nearestT(Ray(o, d, context, ScreenSample{}), test::kNoTMin);

        Q f[3], dq[3];
        for (int k = 0; k < 3; ++k) {
            f[k] = exactOf(oExact[k]) - exactOf(c[k]);
            dq[k] = exactOf(dExact[k]);
        }
        const Q a = dq[0] * dq[0] + dq[1] * dq[1] + dq[2] * dq[2];
        const Q b = f[0] * dq[0] + f[1] * dq[1] + f[2] * dq[2];
        const Q cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - exactOf(radius) * exactOf(radius);
        const Q disc = b * b - a * cc;
        // The bounds themselves: B = b / a and G = disc / a^2 (t = -B -+ sqrt(G)).
        const SphereDiscriminant bounded =
            boundedDiscriminantAnyLength(o, originError, d, directionError, c, radius);
        const Q exactB = b / a, exactG = disc / (a * a);
        ASSERT_LE(abs(exactOf(bounded.b.value) - exactB), exactOf(bounded.b.error)) << "seed " << i;
        ASSERT_LE(abs(exactOf(bounded.g.value) - exactG), exactOf(bounded.g.error)) << "seed " << i;
        uncertain += !bounded.g.certainlyPositive() && !bounded.g.certainlyNegative();
        if (!t) continue;  // a miss (exactly, or too close to tell without an exact ray)
        if (disc < 0 || !std::isfinite(t->error)) continue;
        ++hits;
        mpf_class root(disc, 320);
        root = sqrt(root);
        const mpf_class exactT = (mpf_class(-b, 320) - root) / mpf_class(a, 320);
        const mpf_class distance = abs(exactT - mpf_class(t->value, 320));
        ASSERT_LE(distance, mpf_class(t->error, 320) * (1 + 1e-20) + mpf_class(1e-300, 320))
            << "seed " << i << ": t = " << t->value << " +- " << t->error << ", exact " << exactT.get_d();
    }
    EXPECT_GT(hits, 1000);
    EXPECT_GT(uncertain, 100);  // the silhouette cases were exercised
}

}  // namespace
}  // namespace rt
