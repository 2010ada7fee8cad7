// A long run of spheres is read in parts (sphere_run.h), yet the parse is the rules': the same
// spheres and materials, and every error where one pass reports it, wherever in the run it is.
#include <gtest/gtest.h>

#include <string>

#include "raytracer/diagnostics.h"
#include "raytracer/scene_parser.h"
#include "raytracer/sphere_run.h"
#include "test_run_scenes.h"

namespace rt {
namespace {

constexpr int kSpheres = 60000;  // about 3.5 MB: more than one part on a machine of two processors

std::string sphereText(int k) {
    return "Sphere { center " + std::to_string(k % 1000) + ".25 -" + std::to_string(k / 1000) + ".5 0.125 radius 0.0" +
           std::to_string(1 + k % 9) + " }";
}

// kSpheres spheres (test::runScene), the text of sphere `odd` replaced by oddText.
std::string scene(int numObjects, int odd = -1, const std::string& oddText = "") {
    return test::runScene(numObjects, kSpheres, sphereText, odd, oddText);
}

using test::parseErrorOf;
using test::runLineOf;

TEST(SphereRun, ReadsTheSpheresAndMaterialsOfTheRules) {
    const Scene s = parseScene(scene(kSpheres), "s.txt");
    ASSERT_EQ(s.sphereCount(), static_cast<size_t>(kSpheres));
    ASSERT_EQ(s.root->getNumFilled(), kSpheres);
    for (const int k : {0, 1, 6, 7, 29999, 30000, 45678, kSpheres - 1}) {
        const auto* sphere = dynamic_cast<const Sphere*>(s.root->getObject(k));
        ASSERT_NE(sphere, nullptr);
        EXPECT_EQ(sphere->getCenter().x, (k % 1000) + 0.25) << k;
        EXPECT_EQ(sphere->getCenter().y, -(k / 1000) - 0.5) << k;
        EXPECT_EQ(sphere->getRadius(), (1 + k % 9) / 100.0) << k;
        EXPECT_EQ(sphere->exactRadius().exact, ExactValue::fromDecimal(1 + k % 9, -2)) << k;
        EXPECT_EQ(sphere->getMaterial(), s.materials[static_cast<size_t>(k / 7 % 3)].get()) << k;
    }
}

// A part far from the run's only MaterialIndex, or from the one in effect before the group, has
// that material.
TEST(SphereRun, APartFarFromTheMaterialIndexHasItsMaterial) {
    std::string spheres;
    for (int k = 0; k < kSpheres; ++k) spheres += "Sphere { center " + std::to_string(k % 1000) + ".25 1 2 radius 0.5 }\n";
    const std::string head =
        "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n"
        "Materials { numMaterials 3 Material { } Material { } Material { } }\n";
    const std::string n = std::to_string(kSpheres);
    for (const bool inGroup : {true, false}) {
        // The MaterialIndex first in the run, or before the group (materials carry across groups).
        const std::string s = inGroup ? head + "Group {\nnumObjects " + n + "\nMaterialIndex 2\n" + spheres + "}\n"
                                      : head + "Group { numObjects 2 MaterialIndex 2 Sphere { center 0 0 0 radius 1 }\n"
                                               "Group {\nnumObjects " + n + "\n" + spheres + "} }\n";
        const Scene scene = parseScene(s, "s.txt");
        const Group* group = inGroup ? scene.root : dynamic_cast<const Group*>(scene.root->getObject(1));
        ASSERT_NE(group, nullptr);
        ASSERT_EQ(group->getNumFilled(), kSpheres);
        for (const int k : {0, kSpheres / 2, kSpheres - 1})
            EXPECT_EQ(group->getObject(k)->getMaterial(), scene.materials[2].get()) << k << " " << inGroup;
    }
}

// Whatever stops a part is read by the rules, in any part: other objects, spellings that are
// not plain, errors (with the line and column of one pass).
TEST(SphereRun, LeavesWhatItCannotReadToTheRules) {
    for (const int k : {5, 31000, 55555}) {
        const std::string at = "s.txt:" + std::to_string(runLineOf(k)) + ":";
        EXPECT_EQ(parseScene(scene(kSpheres, k, "Sphere { center 1e1 2 3 radius 1 }"), "s.txt").sphereCount(),
                  static_cast<size_t>(kSpheres));
        EXPECT_EQ(parseScene(scene(kSpheres, k, "Transform { Translate 1 2 3 Sphere { center 1 2 3 radius 1 } }"),
                             "s.txt").root->getNumFilled(),
                  kSpheres);
        EXPECT_EQ(parseErrorOf(scene(kSpheres, k, "Sphere { center 1 2 3 radius -1 }")),
                  at + "30: error: sphere radius must be positive, found '-1'");
        EXPECT_EQ(parseErrorOf(scene(kSpheres, k, "MaterialIndex 3 Sphere { center 1 2 3 radius 1 }")),
                  at + "15: error: material index 3 is out of range: there are 3 materials (0 to 2)");
        EXPECT_EQ(parseErrorOf(scene(kSpheres, k, "Sphere { center 1 2 3 radius 1 } }")),
                  at + "34: error: numObjects is " + std::to_string(kSpheres) + " but " + std::to_string(k + 1) +
                      " objects are given");
        // One object too many: reported at the first sphere past numObjects.
        EXPECT_EQ(parseErrorOf(scene(k)), "s.txt:" + std::to_string(runLineOf(k)) + ":1: error: more objects than numObjects " +
                                         std::to_string(k));
    }
}

// A "Sphere" where a part would start that is no object of the run: the part before it does not
// end there, so the guess is dropped.
TEST(SphereRun, AGuessedStartInsideSomethingElseIsDropped) {
    const std::string t = "Sphere { center 1 2 3 radius 1 }\n" + std::string(3 << 20, ' ') +
                          "Plane { normal Sphere 1 0 offset 0 }\nSphere { center 1 2 3 radius 1 }\n";
    const Material material(glm::vec3(1.0f));
    const std::vector<std::unique_ptr<Material>> none;
    const SphereRunParts parts = readSphereRunInParts(t, 0, {none, &material});
    ASSERT_FALSE(parts.runs.empty());
    EXPECT_EQ(parts.runs[0].spheres.size(), 1u);
    EXPECT_FALSE(parts.runs[0].reachedUntil);
    EXPECT_EQ(t.substr(parts.runs[0].stop, 5), "Plane");
}

}  // namespace
}  // namespace rt
