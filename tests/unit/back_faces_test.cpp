// backFacesPossible: a perspective camera sees a sphere's back only from inside it (or on it),
// and only the exact method's hits are known to be the near root.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <vector>

#include "raytracer/back_faces.h"
#include "raytracer/intersection_method.h"
#include "raytracer/object3d.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/perspective_camera.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"

namespace rt {
namespace {

const std::string kMaterial = "Materials { numMaterials 1 Material { diffuseColor 1 0.5 0.25 } }\n"
                              "Background { color 0 0 0 }\n";

std::string perspectiveAt(const std::string& center) {
    return "PerspectiveCamera { center " + center + " direction 0 0 -1 up 0 1 0 angle 60 }\n" + kMaterial;
}

std::string sphereGroup(const std::string& spheres, int count) {
    return "Group { numObjects " + std::to_string(count) + " MaterialIndex 0 " + spheres + " }\n";
}

// An object of a kind the analysis has never heard of, which answers for itself (and counts
// how often it was asked).
class SelfDeclared final : public Object3D {
public:
    explicit SelfDeclared(bool showsNone) : m_showsNone(showsNone) {}
    bool intersect(const Ray&, Hit&, float) override { return false; }
    BoundingBox boundingBox() const override { return {}; }
    glm::dvec3 normalAt(const Ray&, const Hit&, float) const override { return {0, 0, 1}; }
    bool showsNoBackFaces(const Viewpoint& viewpoint) const override {
        asked.fetch_add(1, std::memory_order_relaxed);
        lastNearerRootCounts = viewpoint.nearerRootCounts;
        return m_showsNone;
    }
    mutable std::atomic<int> asked{0};
    mutable bool lastNearerRootCounts = false;

private:
    bool m_showsNone;
};

bool possible(const std::string& text, IntersectionMethod method = IntersectionMethod::Exact) {
    Scene scene = parseScene(text, "scene.txt");
    scene.camera->setArithmetic(arithmeticOf(method));
    return backFacesPossible(scene);
}

TEST(BackFaces, PerspectiveCameraOutsideEverySphereSeesNone) {
    const std::string spheres = sphereGroup(
        "Sphere { center 0 0 0 radius 1 } Sphere { center 3 0 -2 radius 0.5 } Sphere { center 0 0 9 radius 0.999 }", 3);
    EXPECT_FALSE(possible(perspectiveAt("0 0 10") + spheres));
}

TEST(BackFacesAreSeenFrom, InsideASphere) {
    EXPECT_TRUE(possible(perspectiveAt("0 0 10") +
                         sphereGroup("Sphere { center 0 0 0 radius 1 } Sphere { center 0 0 9.5 radius 1 }", 2)));
}

TEST(BackFacesAreSeenFrom, ASphereThroughTheCentre) {
    // On the sphere: not strictly outside.
    EXPECT_TRUE(possible(perspectiveAt("0 0 10") + sphereGroup("Sphere { center 0 0 0 radius 10 }", 1)));
    // Outside by 10^-18: the doubles cannot tell (10.000000000000000001 rounds to 10), so the
    // camera may as well be inside.
    EXPECT_TRUE(possible(perspectiveAt("0 0 10.000000000000000001") + sphereGroup("Sphere { center 0 0 0 radius 10 }", 1)));
    EXPECT_FALSE(possible(perspectiveAt("0 0 10.0001") + sphereGroup("Sphere { center 0 0 0 radius 10 }", 1)));
}

TEST(BackFacesAreSeenFrom, InsideASphereOfALongRun) {
    std::string spheres;
    const int count = 20000;
    for (int k = 0; k < count; ++k) {
        const bool around = k == count - 3;  // one sphere around the camera, late in the run
        spheres += around ? "Sphere { center 0 0 10 radius 2 }\n"
                          : "Sphere { center " + std::to_string(k % 100) + " " + std::to_string(k / 100) + " -5 radius 0.25 }\n";
    }
    const std::string text = perspectiveAt("0 0 10") + sphereGroup(spheres, count);
    ASSERT_FALSE(parseScene(text, "scene.txt").sphereRuns.empty());  // the run's own storage is read
    EXPECT_TRUE(possible(text));
}

TEST(BackFacesArePossible, UnderAMethodOtherThanExact) {
    // Its hits are not decided exactly: one taken for the far root is shaded as a back face.
    const std::string text = perspectiveAt("0 0 10") + sphereGroup("Sphere { center 0 0 0 radius 1 }", 1);
    EXPECT_FALSE(possible(text));
    EXPECT_TRUE(possible(text, IntersectionMethod::Robust));
    EXPECT_TRUE(possible(text, IntersectionMethod::FloatAlgebraic));
}

TEST(BackFacesArePossible, WhereANormalBoundMightNotBeFinite) {
    // A coordinate above 2^100 (a radius below 2^-500 too, which the scene format cannot
    // write): shading may fall back to the doubles' own test, which is left to decide.
    EXPECT_TRUE(possible(perspectiveAt("0 0 10") + sphereGroup("Sphere { center 0 0 -1e31 radius 1 }", 1)));
    EXPECT_TRUE(possible(perspectiveAt("0 0 1e31") + sphereGroup("Sphere { center 0 0 0 radius 1 }", 1)));
    EXPECT_FALSE(possible(perspectiveAt("0 0 10") + sphereGroup("Sphere { center 0 0 -1e29 radius 1e-99 }", 1)));
}

TEST(BackFacesArePossible, WithAnObjectOtherThanASphere) {
    EXPECT_TRUE(possible(perspectiveAt("0 0 10") + sphereGroup("Plane { normal 0 0 1 offset -5 }", 1)));
}

TEST(BackFaces, OrthographicCameraSeesNoSpheresBack) {
    // tmin is minus infinity: the near root counts, even with the camera inside.
    EXPECT_FALSE(possible("OrthographicCamera { center 0 0 0 direction 0 0 -1 up 0 1 0 size 2 }\n" + kMaterial +
                          sphereGroup("Sphere { center 0 0 0 radius 5 }", 1)));
}

TEST(BackFaces, BelowATransformTheObjectSpaceOriginCounts) {
    // Sphere radius 1 stretched to z in [-20, 20]: the camera at z = 10 is inside.
    EXPECT_TRUE(possible(perspectiveAt("0 0 10") +
                         sphereGroup("Transform { Scale 1 1 20 Sphere { center 0 0 0 radius 1 } }", 1)));
    // Radius 20 shrunk to 2: the camera at z = 10 is outside (in object space at z = 100).
    EXPECT_FALSE(possible(perspectiveAt("0 0 10") +
                          sphereGroup("Transform { UniformScale 0.1 Sphere { center 0 0 0 radius 20 } }", 1)));
    // Nested, with a group between: (0, 0, 12) - (0, 0, 10), then z / 3: 2/3, inside the
    // unit sphere (the inner frame alone would put it at 4, outside).
    EXPECT_TRUE(possible(perspectiveAt("0 0 12") +
                         sphereGroup("Transform { Translate 0 0 10 Group { numObjects 1 "
                                     "Transform { Scale 1 1 3 Sphere { center 0 0 0 radius 1 } } } }", 1)));
    EXPECT_FALSE(possible(perspectiveAt("0 0 14") +
                          sphereGroup("Transform { Translate 0 0 10 Group { numObjects 1 "
                                      "Transform { Scale 1 1 3 Sphere { center 0 0 0 radius 1 } } } }", 1)));
    // A sphere beside the transforms counts too.
    EXPECT_TRUE(possible(perspectiveAt("0 0 10") +
                         sphereGroup("Transform { UniformScale 0.1 Sphere { center 0 0 0 radius 20 } } "
                                     "Sphere { center 0 0 10 radius 1 }", 2)));
}

TEST(BackFacesArePossible, BelowAnIllConditionedTransform) {
    EXPECT_TRUE(possible(perspectiveAt("0 0 10") +
                         sphereGroup("Transform { Scale 1 1 1e-6 Sphere { center 0 0 0 radius 1 } }", 1)));
}

TEST(BackFacesArePossible, BelowATransformUnderAnOrthographicCamera) {
    // As before: a transformed sphere's shading there keeps its normal.
    EXPECT_TRUE(possible("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 2 }\n" + kMaterial +
                         sphereGroup("Transform { UniformScale 2 Sphere { center 0 0 0 radius 1 } }", 1)));
}

TEST(BackFaces, EachObjectAnswersForItself) {
    // The root's only object replaced by one of a kind the analysis does not know: its own
    // answer decides, under either camera.
    for (const std::string& camera : {perspectiveAt("0 0 10"),
                                     "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 2 }\n" + kMaterial}) {
        for (const bool showsNone : {true, false}) {
            Scene scene = parseScene(camera + sphereGroup("Sphere { center 0 0 0 radius 1 }", 1), "scene.txt");
            scene.camera->setArithmetic(arithmeticOf(IntersectionMethod::Exact));
            SelfDeclared object(showsNone);
            scene.root->addObject(0, &object);
            EXPECT_EQ(backFacesPossible(scene), !showsNone) << camera;
            EXPECT_EQ(object.asked.load(), 1);
            EXPECT_EQ(object.lastNearerRootCounts, scene.camera->getTMin() < 0) << camera;
        }
    }
}

TEST(BackFaces, ALongListIsWalkedInPartsAndStopsAtOneThatMayShowABack) {
    // More than two parts' worth (2^18 each): the walk is split, and a part that finds one
    // object that may show a back face stops the others.
    SelfDeclared none(true), may(false);
    const size_t n = 3 * (size_t{1} << 18) + 5;
    std::vector<Object3D*> objects(n, &none);
    objects[7] = nullptr;  // an empty slot is skipped
    Viewpoint viewpoint;
    const auto objectAt = [&objects](size_t i) -> const Object3D* { return objects[i]; };
    EXPECT_TRUE(allShowNoBackFaces(n, objectAt, viewpoint));
    EXPECT_EQ(none.asked.load(), static_cast<int>(n - 1));
    for (const size_t at : {size_t{0}, n / 2, n - 1}) {
        objects[at] = &may;
        EXPECT_FALSE(allShowNoBackFaces(n, objectAt, viewpoint)) << at;
        objects[at] = &none;
    }
    EXPECT_EQ(may.asked.load(), 3);
}

TEST(BackFaces, ASphereShowsNoneWhereTheNearerRootCountsOrFromOutside) {
    Viewpoint nearer;
    nearer.nearerRootCounts = true;
    nearer.origin = {0, 0, 0};  // unused: inside, yet the nearer root is its front
    EXPECT_TRUE(sphereShowsNoBackFaces(nearer, {0, 0, 0}, 5));
    Viewpoint at;
    at.origin = {0, 0, 3};
    EXPECT_FALSE(sphereShowsNoBackFaces(at, {0, 0, 0}, 5));  // inside
    EXPECT_TRUE(sphereShowsNoBackFaces(at, {0, 0, 0}, 2.5));   // outside
    EXPECT_FALSE(sphereShowsNoBackFaces(at, {0, 0, 0}, 3));    // on it
    at.originError = 0.75;                                     // the exact point may be at 2.25
    EXPECT_FALSE(sphereShowsNoBackFaces(at, {0, 0, 0}, 2.5));
}

TEST(BackFaces, APerspectiveCameraHasOneViewpointAnOrthographicNone) {
    const Scene perspective = parseScene(perspectiveAt("1 2 10") + sphereGroup("Sphere { center 0 0 0 radius 1 }", 1), "scene.txt");
    ASSERT_TRUE(perspective.camera->singleViewpoint());
    EXPECT_EQ(*perspective.camera->singleViewpoint(), glm::dvec3(1, 2, 10));
    const Scene orthographic = parseScene("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 2 }\n" +
                                              kMaterial + sphereGroup("Sphere { center 0 0 0 radius 1 }", 1),
                                          "scene.txt");
    EXPECT_FALSE(orthographic.camera->singleViewpoint());
}

TEST(BackFaces, RenderFromInsideASphereIsBlackFromOutsideItsColour) {
    auto centrePixel = [](const std::string& text) {
        Scene scene = parseScene(text, "scene.txt");
        RenderSettings settings;
        settings.width = settings.height = 3;
        const RenderedImages images = render(scene, settings);
        const uint8_t* p = images.color.row(1) + 3;
        return std::array<int, 3>{p[0], p[1], p[2]};
    };
    const std::string sphere = sphereGroup("Sphere { center 0 0 0 radius 2 }", 1);
    EXPECT_EQ(centrePixel(perspectiveAt("0 0 1") + sphere), (std::array<int, 3>{0, 0, 0}));
    EXPECT_EQ(centrePixel(perspectiveAt("0 0 10") + sphere), (std::array<int, 3>{255, 127, 63}));
    const std::string stretched = sphereGroup("Transform { Scale 1 1 20 Sphere { center 0 0 0 radius 1 } }", 1);
    EXPECT_EQ(centrePixel(perspectiveAt("0 0 10") + stretched), (std::array<int, 3>{0, 0, 0}));
    EXPECT_EQ(centrePixel(perspectiveAt("0 0 30") + stretched), (std::array<int, 3>{255, 127, 63}));
}

}  // namespace
}  // namespace rt
