// render() and depthByte() (renderer.h): the depth byte decided exactly where 255 (dmax - t)
// / (dmax - dmin) is an integer, clamping, the pixel layout of the images, and images that are
// the same whatever the number of threads.
#include <gtest/gtest.h>

#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "raytracer/depth_origin.h"
#include "raytracer/exact.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"

namespace rt {
namespace {

SceneNumber number(const char* text) {
    SceneNumber n;
    EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok) << text;
    return n;
}

// A camera 10 above the origin looking down -z; a sphere of radius r at the origin is hit on
// the axis at t = 10 - r exactly.
struct AxisHit {
    OrthographicCamera camera{SceneVec3(0, 0, 10), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), SceneNumber(2.0)};
    Material material{glm::vec3(1.0f)};
    Sphere sphere;
    Ray ray;
    Hit hit;

    explicit AxisHit(const char* radius, const char* cameraZ = "10")
        : camera{SceneVec3(number("0"), number("0"), number(cameraZ)), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0),
                 SceneNumber(2.0)},
          sphere(SceneVec3(0, 0, 0), number(radius), &material), ray(camera.generateRay(ScreenSample{1, 1, 2})) {
        EXPECT_TRUE(sphere.intersect(ray, hit, camera.getTMin()));
    }
    int depth(const char* dmin, const char* dmax) {
        return depthByte(ray, hit, DepthRange{number(dmin), number(dmax)}, camera.getTMin());
    }
};

// 255 (10 - t) = 255 r is an integer for r = 0.2, 0.4, 0.6, 0.8: no rounding may lose it.
TEST(DepthByte, ExactWhereTheScaledDepthIsAnInteger) {
    EXPECT_EQ(AxisHit("0.2").depth("9", "10"), 51);
    EXPECT_EQ(AxisHit("0.4").depth("9", "10"), 102);
    EXPECT_EQ(AxisHit("0.6").depth("9", "10"), 153);
    EXPECT_EQ(AxisHit("0.8").depth("9", "10"), 204);
    EXPECT_EQ(AxisHit("0.1").depth("9", "10"), 25);  // 25.5
    EXPECT_EQ(AxisHit("1").depth("8", "12"), 191);   // 255 * 3 / 4 = 191.25
    EXPECT_EQ(AxisHit("0.5").depth("-2", "14.5"), 77);  // 255 * 5 / 16.5 = 77.27...
}

// A hit measured from a depth origin (a plane grid's) that the mapping was not built for: its
// byte is that of its t, not of its offset (t = 9.5 = 9 + 0.5: 127, where the offset gave 255).
TEST(DepthByte, OfAHitFromAnotherOriginIsThatOfItsT) {
    AxisHit axis("0.5");
    ASSERT_EQ(axis.hit.getT(), 9.5);
    EXPECT_EQ(axis.depth("9", "10"), 127);
    const DepthOrigin origin(exact::Rational(9), exact::Rational(1));
    axis.hit.setFromOrigin(&origin, Bounded{0.5, 0.0}, Bounded{9.5, 0.0}, &axis.material, &axis.sphere,
                           axis.hit.getIntersectionPoint());
    EXPECT_EQ(axis.depth("9", "10"), 127);
}

// A window narrower than the spacing of the doubles near it: the decimals decide, not their
// doubles (which are equal here, or 0.125 apart at 10^15).
TEST(DepthByte, ExactInAWindowNarrowerThanADouble) {
    // t = 9; 255 (9.0000000000000002 - 9) / 3e-16 = 170, and reversed 255 (1e-16 / 3e-16) = 85.
    EXPECT_EQ(AxisHit("1").depth("8.9999999999999999", "9.0000000000000002"), 170);
    EXPECT_EQ(AxisHit("1").depth("9.0000000000000002", "8.9999999999999999"), 85);
    EXPECT_EQ(AxisHit("1").depth("8.99999999999999999999", "9.00000000000000000001"), 127);  // 127.5
    // t = 10^15 - 1: 255 (999999999999999.3 - t) / 0.5 = 153 exactly, and 255 - 1 / 2 = 80.
    EXPECT_EQ(AxisHit("1", "1e15").depth("999999999999998.8", "999999999999999.3"), 153);
    EXPECT_EQ(AxisHit("1", "1e15").depth("1e15", "999999999999998.5"), 85);
    EXPECT_EQ(AxisHit("1", "1e15").depth("999999999999998.7", "999999999999999.2"), 102);
}

TEST(DepthByte, ReversedRange) {
    // int(255 (9 - t) / (9 - 10)) = int(255 (1 - r))
    EXPECT_EQ(AxisHit("0.2").depth("10", "9"), 204);
    EXPECT_EQ(AxisHit("0.6").depth("10", "9"), 102);
}

TEST(DepthByte, ClampsToTheByteRange) {
    EXPECT_EQ(AxisHit("0.6").depth("9.5", "10"), 255);  // 306
    EXPECT_EQ(AxisHit("0.6").depth("9", "9.3"), 0);     // behind dmax
    EXPECT_EQ(AxisHit("0.6").depth("9.4", "10"), 255);  // exactly at dmin
    EXPECT_EQ(AxisHit("0.6").depth("8", "9.4"), 0);     // exactly at dmax
}

const char* const kScene = R"(OrthographicCamera { center -0.5 -0.5 10 direction 0 0 -1 up 0 1 0 size 2 }
Background { color 0.5 0 1 }
Materials { numMaterials 2
    PhongMaterial { diffuseColor 0.1 0.2 0.3 }
    PhongMaterial { diffuseColor 1 1 1 } }
Group { numObjects 2
    MaterialIndex 0 Sphere { center 0 0 0 radius 0.6 }
    MaterialIndex 1 Sphere { center -1 0 5 radius 0.2 } }
)";

// 2x2 pixels sample the centres (1/4,1/4), (3/4,1/4), (1/4,3/4) and (3/4,3/4) of the screen,
// at ray origins (-1,-1), (0,-1), (-1,0) and (0,0) (the camera sits at (-1/2,-1/2)): the top row of the image (j = 1) sees the small
// white sphere at (-1,0) (t = 4.8, nearer than dmin) and the big one on the axis (t = 9.4).
TEST(Render, PixelLayoutColoursAndDepth) {
    Scene scene = parseScene(kScene, "scene.txt");
    RenderSettings settings;
    settings.width = 2;
    settings.height = 2;
    settings.depth = DepthRange{number("9"), number("10")};
    const RenderedImages images = render(scene, settings);
    ASSERT_EQ(images.color.width(), 2);
    ASSERT_EQ(images.color.height(), 2);
    const uint8_t* top = images.color.row(0);
    const uint8_t* bottom = images.color.row(1);
    EXPECT_EQ(std::vector<uint8_t>(top, top + 6), (std::vector<uint8_t>{255, 255, 255, 25, 51, 76}));
    EXPECT_EQ(std::vector<uint8_t>(bottom, bottom + 6), (std::vector<uint8_t>{127, 0, 255, 127, 0, 255}));
    const uint8_t* depthTop = images.depth.row(0);
    const uint8_t* depthBottom = images.depth.row(1);
    EXPECT_EQ(std::vector<uint8_t>(depthTop, depthTop + 6), (std::vector<uint8_t>{255, 255, 255, 153, 153, 153}));
    EXPECT_EQ(std::vector<uint8_t>(depthBottom, depthBottom + 6), (std::vector<uint8_t>{0, 0, 0, 0, 0, 0}));
}

TEST(Render, OnlyTheImagesAskedFor) {
    Scene scene = parseScene(kScene, "scene.txt");
    RenderSettings settings;
    settings.width = 3;
    settings.height = 2;
    settings.color = false;
    settings.depth = DepthRange{number("9"), number("10")};
    const RenderedImages images = render(scene, settings);
    EXPECT_EQ(images.color.width(), 0);
    EXPECT_EQ(images.depth.width(), 3);
    EXPECT_EQ(images.depth.height(), 2);
}

TEST(Render, SameImagesWhateverTheThreadCount) {
    std::string text = "OrthographicCamera { center 0 0 10 direction 0.1 -0.2 -1 up 0 1 0 size 7 }\n"
                       "Materials { numMaterials 3 PhongMaterial { diffuseColor 1 0 0 }"
                       " PhongMaterial { diffuseColor 0 1 0 } PhongMaterial { } }\n"
                       "Group { numObjects 60\n";
    for (int i = 0; i < 60; ++i) {
        text += "MaterialIndex " + std::to_string(i % 3) + " Sphere { center " + std::to_string((i * 37) % 11 - 5) +
                "." + std::to_string(i % 10) + " " + std::to_string((i * 53) % 9 - 4) + " " +
                std::to_string(i % 7 - 3) + " radius 0." + std::to_string(3 + i % 7) + " }\n";
    }
    text += "}\n";
    RenderSettings settings;
    settings.width = 97;
    settings.height = 61;
    settings.depth = DepthRange{number("5"), number("14")};
    settings.threads = 1;
    Scene one = parseScene(text, "scene.txt");
    const RenderedImages single = render(one, settings);
    settings.threads = 4;
    Scene four = parseScene(text, "scene.txt");
    const RenderedImages parallel = render(four, settings);
    const size_t bytes = 97 * 61 * 3;
    EXPECT_EQ(std::vector<uint8_t>(single.color.data(), single.color.data() + bytes),
              std::vector<uint8_t>(parallel.color.data(), parallel.color.data() + bytes));
    EXPECT_EQ(std::vector<uint8_t>(single.depth.data(), single.depth.data() + bytes),
              std::vector<uint8_t>(parallel.depth.data(), parallel.depth.data() + bytes));
    // Something was hit, and something was not.
    int hitPixels = 0;
    for (size_t k = 0; k < bytes; k += 3) hitPixels += single.depth.data()[k] != 0;
    EXPECT_GT(hitPixels, 500);
    EXPECT_LT(hitPixels, 97 * 61);
}

// Moving an orthographic camera back along its axis, with the depth range moved alike, changes
// no byte of either image, however far (the hits are then measured from a depth origin: the
// depth bytes come from offsets to it and from dmax minus it).
TEST(Render, MovingTheCameraBackAlongItsAxisChangesNoByte) {
    auto scene = [](const std::string& z) {
        std::string text = "OrthographicCamera { center 0.5 -0.25 " + z + " direction 0 0 -1 up 0 1 0 size 7 }\n"
                           "Materials { numMaterials 2 PhongMaterial { diffuseColor 1 0 0 }"
                           " PhongMaterial { diffuseColor 0 1 0 } }\nGroup { numObjects 40\n";
        for (int i = 0; i < 40; ++i)
            text += "MaterialIndex " + std::to_string(i % 2) + " Sphere { center " + std::to_string((i * 37) % 11 - 5) +
                    "." + std::to_string(i % 10) + " " + std::to_string((i * 53) % 9 - 4) + " " +
                    std::to_string(i % 7 - 3) + ".25 radius 0." + std::to_string(3 + i % 7) + " }\n";
        return text + "}\n";
    };
    auto renderAt = [&](const std::string& z, const char* dmin, const char* dmax) {
        RenderSettings settings;
        settings.width = 61;
        settings.height = 47;
        settings.depth = DepthRange{number(dmin), number(dmax)};
        Scene s = parseScene(scene(z), "scene.txt");
        const RenderedImages images = render(s, settings);
        const size_t bytes = 61 * 47 * 3;
        return std::pair{std::vector<uint8_t>(images.color.data(), images.color.data() + bytes),
                         std::vector<uint8_t>(images.depth.data(), images.depth.data() + bytes)};
    };
    const auto near = renderAt("10", "5.5", "14");
    const auto far = renderAt("100000000000000000010", "100000000000000000005.5", "100000000000000000014");
    const auto farthest = renderAt("9" + std::string(97, '0') + "10", ("9" + std::string(97, '0') + "05.5").c_str(),
                                   ("9" + std::string(97, '0') + "14").c_str());
    EXPECT_EQ(far, near);
    EXPECT_EQ(farthest, near);
    int shades = 0;  // the depth image is not trivially flat
    for (size_t k = 1; k < near.second.size(); ++k) shades += near.second[k] != near.second[k - 1];
    EXPECT_GT(shades, 100);
}

// An object whose intersection fails (as an exact fallback out of memory would) for rays in
// the lower half of the picture.
class FailingBelowTheMiddle final : public Object3D {
public:
    bool intersect(const Ray& r, Hit&, float) override {
        if (r.planeV() < 0) throw std::bad_alloc();
        return false;
    }
    BoundingBox boundingBox() const override { return BoundingBox{{-1, -1, -1}, {1, 1, 1}}; }
    glm::dvec3 normalAt(const Ray&, const Hit&, float) const override { return glm::dvec3(0, 0, 1); }
};

// A worker that throws stops the render and its exception reaches the caller, whichever
// thread it was and however many there are: no std::terminate, no hang.
TEST(Render, AFailingWorkerFailsTheRender) {
    for (int threads : {1, 2, 7}) {
        FailingBelowTheMiddle failing;
        Group group(1);
        group.addObject(0, &failing);
        Scene scene;
        scene.camera = std::make_unique<OrthographicCamera>(SceneVec3(0, 0, 10), SceneVec3(0, 0, -1),
                                                            SceneVec3(0, 1, 0), SceneNumber(4.0));
        scene.root = &group;
        RenderSettings settings;
        settings.width = 64;
        settings.height = 64;
        settings.threads = threads;
        EXPECT_THROW(render(scene, settings), std::bad_alloc) << threads << " threads";
    }
}

}  // namespace
}  // namespace rt
