// rayParameterOf (ray_parameter.h): the exact t rounded once to float, also where the double
// t cannot tell which way to round; and render()'s -t image: that value at a hit, +inf on a
// miss.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "raytracer/intersection_method.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/ray_parameter.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"
#include "raytracer/sphere.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::number;

// A camera at z = 10 looking down -z; its ray on the axis hits a sphere of radius r at the
// origin at t = 10 - r exactly.
struct AxisHit {
    OrthographicCamera camera{SceneVec3(0, 0, 10), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), SceneNumber(2.0)};
    Material material{glm::vec3(1.0f)};
    Sphere sphere;
    Ray ray;
    Hit hit;

    explicit AxisHit(const char* radius, IntersectionMethod method = IntersectionMethod::Exact)
        : sphere(SceneVec3(0, 0, 0), number(radius), &material), ray(axisRay(camera, method)) {
        EXPECT_TRUE(sphere.intersect(ray, hit, camera.getTMin()));
    }
    static Ray axisRay(OrthographicCamera& camera, IntersectionMethod method) {
        camera.setArithmetic(arithmeticOf(method));
        return camera.generateRay(ScreenSample{1, 1, 2});
    }
    float t() const { return rayParameterOf(ray, hit, camera.getTMin()); }
};

constexpr float kNine = 9.0f;
const float kAboveNine = std::nextafter(9.0f, 10.0f);  // 9 + 2^-20

TEST(RayParameter, RepresentableTIsExact) {
    EXPECT_EQ(AxisHit("1").t(), 9.0f);
    EXPECT_EQ(AxisHit("0.5").t(), 9.5f);
    EXPECT_EQ(AxisHit("11").t(), -1.0f);  // the camera inside the sphere: its near side, behind
}

TEST(RayParameter, NearestFloatToADecimalT) {
    // 10 - 0.1 = 9.9, between two floats; the nearer one.
    EXPECT_EQ(AxisHit("0.1").t(), 9.9f);
    EXPECT_EQ(AxisHit("0.3").t(), 9.7f);
}

// 1 - 2^-21 puts t = 9 + 2^-21 exactly halfway between 9 and 9 + 2^-20: a tie, to the even 9.
// 10^-21 more or less moves t off the midpoint by far less than a double can see (the double
// nearest the radius is 1 - 2^-21 itself), so only the exact t rounds it the right way.
TEST(RayParameter, RoundsTheExactTNotTheDouble) {
    EXPECT_EQ(AxisHit("0.999999523162841796875").t(), kNine);       // the tie: even
    EXPECT_EQ(AxisHit("0.999999523162841796874").t(), kAboveNine);  // just above halfway
    EXPECT_EQ(AxisHit("0.999999523162841796876").t(), kNine);       // just below
}

TEST(RayParameter, OtherMethodsRoundTheirOwnT) {
    // The double method's t is the double 9 + 2^-21 (the radius rounded): float() ties to 9.
    EXPECT_EQ(AxisHit("0.999999523162841796874", IntersectionMethod::DoubleGeometric).t(), kNine);
    EXPECT_EQ(AxisHit("0.5", IntersectionMethod::FloatAlgebraic).t(), 9.5f);
}

TEST(RayParameter, RenderWritesTAtHitsAndInfinityElsewhere) {
    Scene scene = parseScene(R"(OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }
Background { color 0 0 0 }
Materials { numMaterials 1 PhongMaterial { diffuseColor 1 0 0 } }
Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 0.999999523162841796874 } }
)", "scene.txt");
    RenderSettings settings;
    settings.width = 6;
    settings.height = 6;
    settings.color = true;
    settings.rayParameter = true;
    const RenderedImages images = render(scene, settings);
    ASSERT_EQ(images.rayParameter.width(), 6);
    ASSERT_EQ(images.rayParameter.height(), 6);
    int hits = 0;
    for (int y = 0; y < 6; ++y) {
        for (int x = 0; x < 6; ++x) {
            const float t = images.rayParameter.row(y)[x];
            const bool background = images.color.row(y)[3 * x] == 0;
            if (background) {
                EXPECT_EQ(t, std::numeric_limits<float>::infinity()) << x << "," << y;
                continue;
            }
            ++hits;
            // The same as rayParameterOf on the pixel's own ray.
            const Ray ray = scene.camera->generateRay(pixelSample(x, 5 - y, 6, 6));
            Hit hit;
            ASSERT_TRUE(scene.root->intersect(ray, hit, scene.camera->getTMin()));
            EXPECT_EQ(t, rayParameterOf(ray, hit, scene.camera->getTMin())) << x << "," << y;
            EXPECT_GE(t, kNine);
            EXPECT_LE(t, 10.0f);
        }
    }
    EXPECT_GT(hits, 0);
    EXPECT_LT(hits, 36);
}

TEST(RayParameter, NotRenderedUnlessAskedFor) {
    Scene scene = parseScene("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }\n"
                             "Group { numObjects 0 }\n", "scene.txt");
    RenderSettings settings;
    settings.width = 2;
    settings.height = 2;
    EXPECT_EQ(render(scene, settings).rayParameter.width(), 0);
}

}  // namespace
}  // namespace rt
