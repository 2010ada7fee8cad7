// The seed's extra credit, by metamorphic tests that need no reference renderer: a cylinder
// seen along its axis and a cone seen from its apex give exactly a sphere's colour image; a
// cylinder seen from the side covers exactly the pixels whose centres lie in its rectangle;
// fog blends a sphere's nearest point exactly as the formula says. Plus the errors of their
// grammar.
#include <gtest/gtest.h>

#include <string>

#include "raytracer/diagnostics.h"
#include "raytracer/intersection_method.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"

namespace rt {
namespace {

// An axis-aligned camera over [-2, 2]^2 at 64x64: pixel centres are odd multiples of 1/32.
// Objects centred on (1/32, 1/32) have samples at multiples of 1/16 from their axis: a radius
// of 1.25 = 20/16 puts the 12 samples with a^2 + b^2 = 400 (3-4-5 triples) exactly on the rim.
const std::string kCamera = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }\n"
                            "Background { color 0 0 0 }\n"
                            "Materials { numMaterials 1 Material { diffuseColor 0.7 0.2 0.1 } }\n";

Image colorOf(const std::string& objects, int w = 64, int h = 64,
              IntersectionMethod method = IntersectionMethod::Exact) {
    Scene scene = parseScene(kCamera + "Group { numObjects 1 MaterialIndex 0 " + objects + " }\n", "scene.txt");
    scene.camera->setArithmetic(arithmeticOf(method));
    RenderSettings settings;
    settings.width = w;
    settings.height = h;
    return render(scene, settings).color;
}

int differing(const Image& a, const Image& b) {
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width() * 3; x += 3)
            if (a.row(y)[x] != b.row(y)[x] || a.row(y)[x + 1] != b.row(y)[x + 1] || a.row(y)[x + 2] != b.row(y)[x + 2])
                ++n;
    return n;
}

int lit(const Image& a) {
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width() * 3; x += 3) n += (a.row(y)[x] | a.row(y)[x + 1] | a.row(y)[x + 2]) != 0;
    return n;
}

TEST(ExtraCredit, CylinderAlongItsAxisIsTheSpheresImage) {
    const Image sphere = colorOf("Sphere { center 0.03125 0.03125 0 radius 1.25 }");
    const Image cylinder = colorOf("Cylinder { base 0.03125 0.03125 -1 top 0.03125 0.03125 1 radius 1.25 }");
    EXPECT_GT(lit(sphere), 1200);
    EXPECT_EQ(differing(sphere, cylinder), 0);
    // Seen from the other end too, and with the axis reversed.
    const Image reversed = colorOf("Cylinder { base 0.03125 0.03125 1 top 0.03125 0.03125 -3 radius 1.25 }");
    EXPECT_EQ(differing(sphere, reversed), 0);
}

// Rays parallel to the axis make the side's quadratic degenerate (A = 0), which the bounded
// filter used to leave undecided at every pixel: the exact method then paid exact arithmetic
// for each ray, and the other methods, which count an undecided cylinder as missed, lost the
// whole cylinder. Every method sees the disc.
TEST(ExtraCredit, CylinderAlongItsAxisIsSeenByEveryMethod) {
    const Image sphere = colorOf("Sphere { center 0.03125 0.03125 0 radius 1.25 }");
    for (const IntersectionMethod m : {IntersectionMethod::Robust, IntersectionMethod::DoubleGeometric,
                                       IntersectionMethod::FloatAlgebraic}) {
        const Image cylinder =
            colorOf("Cylinder { base 0.03125 0.03125 -1 top 0.03125 0.03125 1 radius 1.25 }", 64, 64, m);
        // Only the rim's exact tangencies may differ (there the doubles decide).
        EXPECT_LE(differing(sphere, cylinder), 12);
        EXPECT_GT(lit(cylinder), 1200);
    }
}

TEST(ExtraCredit, ConeFromItsApexIsTheSpheresImage) {
    const Image sphere = colorOf("Sphere { center 0.03125 0.03125 0 radius 1.25 }");
    const Image cone = colorOf("Cone { base 0.03125 0.03125 -1 apex 0.03125 0.03125 3 radius 1.25 }");
    EXPECT_EQ(differing(sphere, cone), 0);
    // From the base side the disc is what is seen: the same picture.
    const Image fromBase = colorOf("Cone { base 0.03125 0.03125 1 apex 0.03125 0.03125 -3 radius 1.25 }");
    EXPECT_EQ(differing(sphere, fromBase), 0);
}

TEST(ExtraCredit, CylinderFromTheSideCoversExactlyItsRectangle) {
    // Axis along x from -1 to 1.5, radius 0.5 around y = 1/32: the rectangle |y - 1/32| <= 0.5,
    // -1 <= x <= 1.5, whose edges pass exactly through pixel centres (x = -1 + 1/32 ... and
    // y = 1/32 +- 8/16).
    const Image image = colorOf("Cylinder { base -0.96875 0.03125 0 top 1.53125 0.03125 0 radius 0.5 }");
    int expected = 0, wrong = 0;
    for (int row = 0; row < 64; ++row)
        for (int i = 0; i < 64; ++i) {
            const int j = 63 - row;
            // Sample (u, v) = ((2i + 1) / 32 - 2, (2j + 1) / 32 - 2), in 32nds: 2i + 1 - 64.
            const int u32 = 2 * i + 1 - 64, v32 = 2 * j + 1 - 64;
            const bool inside = u32 >= -31 && u32 <= 49 && v32 - 1 >= -16 && v32 - 1 <= 16;
            const bool on = (image.row(row)[3 * i] | image.row(row)[3 * i + 1] | image.row(row)[3 * i + 2]) != 0;
            expected += inside;
            wrong += inside != on;
        }
    EXPECT_GT(expected, 600);
    EXPECT_EQ(wrong, 0);
}

TEST(ExtraCredit, FogBlendsTheNearestPointExactly) {
    // The sphere's nearest point, on the axis through a pixel centre, is at t = 10 - 1.25 = 8.75;
    // with near 8 and far 9.5, f = 0.5: (0.5 (0.7, 0.2, 0.1) + 0.5 (0.1, 0.1, 0.9)) 255 =
    // (102, 38.25, 127.5) -> (102, 38, 127).
    Scene scene = parseScene(kCamera + "Fog { color 0.1 0.1 0.9 near 8 far 9.5 }\n"
                                       "Group { numObjects 1 MaterialIndex 0 Sphere { center 0.03125 0.03125 0 radius 1.25 } }\n",
                             "scene.txt");
    RenderSettings settings;
    settings.width = 64;
    settings.height = 64;
    const Image image = render(scene, settings).color;
    const uint8_t* centre = image.row(63 - 32) + 3 * 32;  // pixel (32, 32): sample (1/32, 1/32)
    EXPECT_EQ(centre[0], 102);
    EXPECT_EQ(centre[1], 38);
    EXPECT_EQ(centre[2], 127);
    const uint8_t* corner = image.row(0);  // the background is left as it is
    EXPECT_EQ(corner[0] | corner[1] | corner[2], 0);
}

std::string errorOf(const std::string& text) {
    try {
        parseScene(text, "scene.txt");
    } catch (const ParseError& e) {
        return e.what();
    }
    return "(parsed)";
}

TEST(ExtraCredit, Errors) {
    const std::string group = kCamera + "Group { numObjects 1 MaterialIndex 0\n";
    EXPECT_EQ(errorOf(group + "Cylinder { base 0 0 0 top 0 0 0 radius 1 } }"),
              "scene.txt:5:23: error: cylinder base and top must differ");
    EXPECT_EQ(errorOf(group + "Cone { base 0 0 0 apex 0 0 1 radius 0 } }"),
              "scene.txt:5:37: error: cone radius must be positive, found '0'");
    EXPECT_EQ(errorOf(group + "Cone { base 0 0 0 apex 0 0 0 radius 1 } }"),
              "scene.txt:5:19: error: cone base and apex must differ");
    EXPECT_EQ(errorOf(kCamera + "Fog { color 1 1 1 near 2 far 2.0 }\n"), "scene.txt:4:30: error: fog near must differ from far, both are '2.0'");
    EXPECT_EQ(errorOf(kCamera + "Fog { color 1 1 1 near 2 far 3 }\nFog { color 1 1 1 near 2 far 3 }\n"),
              "scene.txt:5:1: error: a second 'Fog' block");
}

}  // namespace
}  // namespace rt
