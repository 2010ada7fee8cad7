// A long run of cylinders and cones is read plainly and in parts (quadric_run.h), yet the parse
// is the rules': the same solids, materials and errors; and a solid's rounded geometry is the
// same whether worked out in integers or in rationals (geometryOf).
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <typeinfo>

#include "raytracer/cone.h"
#include "raytracer/cylinder.h"
#include "raytracer/diagnostics.h"
#include "raytracer/exact.h"
#include "raytracer/quadric_run.h"
#include "raytracer/scene_parser.h"
#include "test_run_scenes.h"

namespace rt {
namespace {

constexpr int kSolids = 40000;  // about 3 MB: more than one part on a machine of two processors

std::string solidText(int k) {
    const std::string base = std::to_string(k % 1000) + ".25 -" + std::to_string(k / 1000) + ".5 0.125";
    const std::string end = std::to_string(k % 1000) + ".75 -" + std::to_string(k / 1000) + ".5 0." + std::to_string(k % 9);
    const std::string radius = "0.0" + std::to_string(1 + k % 9);
    return k % 2 == 0 ? "Cylinder { base " + base + " top " + end + " radius " + radius + " }"
                      : "Cone { base " + base + " apex " + end + " radius " + radius + " }";
}

// `solids` solids (test::runScene), the text of solid `odd` replaced by oddText.
std::string scene(int numObjects, int solids = kSolids, int odd = -1, const std::string& oddText = "") {
    return test::runScene(numObjects, solids, solidText, odd, oddText);
}

using test::parseErrorOf;
using test::runLineOf;

void expectSameBox(const BoundingBox& a, const BoundingBox& b, int k) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(a.min[i], b.min[i]) << k;
        EXPECT_EQ(a.max[i], b.max[i]) << k;
    }
}

TEST(QuadricRun, ReadsTheSolidsAndMaterialsOfTheRules) {
    const Scene s = parseScene(scene(kSolids), "s.txt");
    ASSERT_EQ(s.root->getNumFilled(), kSolids);
    EXPECT_TRUE(s.backFacesPossible);
    for (const int k : {0, 1, 6, 7, 19999, 20000, 33333, kSolids - 1}) {
        // The same solid read by the rules alone (a group too short for a run).
        const std::string alone = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n"
                                  "Materials { numMaterials 1 Material { } }\nGroup { numObjects 1 MaterialIndex 0 " +
                                  solidText(k) + " }\n";
        const Scene r = parseScene(alone, "r.txt");
        const Object3D* read = s.root->getObject(k);
        const Object3D* rules = r.root->getObject(0);
        ASSERT_NE(read, nullptr);
        EXPECT_EQ(typeid(*read), typeid(*rules)) << k;
        EXPECT_EQ(typeid(*read), k % 2 == 0 ? typeid(Cylinder) : typeid(Cone)) << k;
        expectSameBox(read->boundingBox(), rules->boundingBox(), k);
        EXPECT_EQ(read->getMaterial(), s.materials[static_cast<size_t>(k / 7 % 3)].get()) << k;
    }
}

// Whatever stops a part is read by the rules, in any part: other objects, spellings that are
// not plain, errors (with the line and column of one pass).
TEST(QuadricRun, LeavesWhatItCannotReadToTheRules) {
    for (const int k : {5, 21000, 39000}) {
        const std::string at = "s.txt:" + std::to_string(runLineOf(k)) + ":";
        EXPECT_EQ(parseScene(scene(kSolids, kSolids, k, "Cylinder { base 1e1 2 3 top 1 2 3 radius 1 }"), "s.txt")
                      .root->getNumFilled(),
                  kSolids);
        EXPECT_EQ(parseScene(scene(kSolids, kSolids, k, "Sphere { center 1 2 3 radius 1 }"), "s.txt").spheres.size(), 1u);
        EXPECT_EQ(parseErrorOf(scene(kSolids, kSolids, k, "Cylinder { base 1 2 3 top 1 2 3 radius 1 }")),
                  at + "23: error: cylinder base and top must differ");
        EXPECT_EQ(parseErrorOf(scene(kSolids, kSolids, k, "Cone { base 1 2 3 apex 1 2 3.0 radius 1 }")),
                  at + "19: error: cone base and apex must differ");
        EXPECT_EQ(parseErrorOf(scene(kSolids, kSolids, k, "Cone { base 1 2 3 apex 1 2 4 radius -1 }")),
                  at + "37: error: cone radius must be positive, found '-1'");
        EXPECT_EQ(parseErrorOf(scene(kSolids, kSolids, k, "Cone { base 1 2 3 top 1 2 4 radius 1 }")),
                  at + "19: error: expected 'apex', found 'top'");
        EXPECT_EQ(parseErrorOf(scene(kSolids, kSolids, k, "MaterialIndex 3 Cone { base 1 2 3 apex 1 2 4 radius 1 }")),
                  at + "15: error: material index 3 is out of range: there are 3 materials (0 to 2)");
        EXPECT_EQ(parseErrorOf(scene(kSolids, kSolids, k, "Cone { base 1 2 3 apex 1 2 4 radius 1 } }")),
                  at + "41: error: numObjects is " + std::to_string(kSolids) + " but " + std::to_string(k + 1) +
                      " objects are given");
        EXPECT_EQ(parseErrorOf(scene(k)), "s.txt:" + std::to_string(runLineOf(k)) + ":1: error: more objects than numObjects " +
                                         std::to_string(k));
    }
}

TEST(QuadricRun, PlainBlocksOnly) {
    const std::string plain = "Cone { base 1 2 3 apex 1 2 4 radius 0.5 }";
    const auto block = readPlainQuadricBlock(plain, 0);
    ASSERT_TRUE(block);
    EXPECT_TRUE(block->cone);
    EXPECT_EQ(block->end, plain.size());
    EXPECT_EQ(block->numbers.end.z.value, 4.0);
    for (const std::string other : {"Cone { base 1 2 3 top 1 2 4 radius 0.5 }", "Cylinder { base 1 2 3 top 1 2 4 radius 0 }",
                                    "Cylinder { base 1 2 3 top 1 2 3 radius 1 }", "Cylinder { base 1 2 3 top 1 2 4 radius 1e0 }",
                                    "Cylinder { top 1 2 4 base 1 2 3 radius 1 }", "Cylinder { base 1 2 3 top 1 2 4 radius 1 x }"})
        EXPECT_FALSE(readPlainQuadricBlock(other, 0)) << other;
}

// geometryOf's doubles are the exact values rounded once, however many digits and whatever
// the exponents: the integer route for decimals of few digits and the rationals for the rest
// agree with the rationals computed here.
TEST(QuadricGeometry, IsTheExactGeometryRoundedOnce) {
    std::mt19937_64 rng(6837);
    for (int iteration = 0; iteration < 20000; ++iteration) {
        auto number = [&] {
            // [-] digits with a point somewhere among them, sometimes an exponent.
            const size_t digits = 1 + rng() % 17;
            const size_t point = rng() % (digits + 1);
            std::string text;
            if (rng() % 2) text.push_back('-');
            for (size_t d = 0; d < digits; ++d) {
                if (d == point) text.push_back('.');
                text.push_back(static_cast<char>('0' + rng() % 10));
            }
            if (rng() % 4 == 0) {
                text.push_back('e');
                text.append(std::to_string(static_cast<int>(rng() % 41) - 20));
            }
            SceneNumber n;
            EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok) << text;
            return n;
        };
        WrittenQuadric w;
        w.base = SceneVec3(number(), number(), number());
        w.end = SceneVec3(number(), number(), number());
        w.radius = number();
        const QuadricGeometry g = geometryOf(w);
        exact::Rational axis2;
        for (int i = 0; i < 3; ++i) {
            const exact::Rational a = exact::toRational(w.end[i]) - exact::toRational(w.base[i]);
            EXPECT_EQ(g.axis[i], exact::nearestDouble(a)) << iteration;
            axis2 += a * a;
        }
        EXPECT_EQ(g.axis2, exact::nearestDouble(axis2)) << iteration;
        EXPECT_EQ(g.degenerate, axis2 == 0) << iteration;
        const exact::Rational r = exact::toRational(w.radius);
        EXPECT_EQ(g.radius2, exact::nearestDouble(r * r)) << iteration;
    }
}

}  // namespace
}  // namespace rt
