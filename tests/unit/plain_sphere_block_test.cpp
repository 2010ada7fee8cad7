// readPlainSphereBlock: the sphere blocks it reads are read exactly as the grammar's rules read
// them, and every block it does not read is left to those rules.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "raytracer/plain_sphere_block.h"
#include "raytracer/scene_number.h"

namespace rt {
namespace {

SceneNumber parsed(const std::string& text) {
    SceneNumber n;
    EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok) << text;
    return n;
}

void expectSame(const SceneNumber& a, const SceneNumber& b, const std::string& text) {
    EXPECT_EQ(std::signbit(a.value), std::signbit(b.value)) << text;
    EXPECT_EQ(a.value, b.value) << text;
    EXPECT_TRUE(a.exact == b.exact) << text;
}

TEST(PlainSphereBlock, ReadsNumbersAsParseSceneNumberDoes) {
    std::mt19937_64 rng(6837);
    const char* fixed[] = {"0", "-0", "+0.000", "-0.0", "1", "-1", "0.5", ".5", "5.", "+7.25", "-0.0106238",
                           "123456789012345", "0.00000000000001", "99999.9999999999", "007.700"};
    std::vector<std::string> numbers(std::begin(fixed), std::end(fixed));
    for (int i = 0; i < 2000; ++i) {
        char buf[64];
        const int decimals = static_cast<int>(rng() % 9);  // at most 7 + 8 = 15 digits
        const double x = (static_cast<double>(rng() % 2000001) - 1e6) / static_cast<double>(1 + rng() % 1000);
        std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
        numbers.push_back(buf);
    }
    for (const std::string& x : numbers) {
        const std::string text = "Sphere { center " + x + " " + x + " " + x + " radius 0.25 }";
        const auto block = readPlainSphereBlock(text, 0);
        ASSERT_TRUE(block) << text;
        for (const SceneNumber& c : block->center) {
            expectSame(c, parsed(x), x);
            EXPECT_TRUE(isShortestDecimal(c)) << x;  // what Sphere's constructor from a block takes for granted
        }
        expectSame(block->radius, parsed("0.25"), "0.25");
        EXPECT_EQ(block->end, text.size());
    }
}

TEST(PlainSphereBlock, ReadsAnySpacingTheTokenizerReads) {
    const std::string text = "xx Sphere{center\t1\r\n2 3\fradius\v4}Sphere";
    const auto block = readPlainSphereBlock(text, 3);
    ASSERT_TRUE(block);
    EXPECT_EQ(block->center[2].value, 3);
    EXPECT_EQ(block->radius.value, 4);
    EXPECT_EQ(text.substr(block->end), "Sphere");
}

// Anything else goes to the parser's rules: errors, exponents, long numbers, other layouts.
TEST(PlainSphereBlock, LeavesEverythingElseToTheRules) {
    for (const char* text : {
             "Sphere { center 1 2 3 radius 0 }", "Sphere { center 1 2 3 radius -1 }",
             "Sphere { center 1 2 3 radius -0 }", "Sphere { center 1e2 2 3 radius 1 }",
             "Sphere { center 1 2 3 radius 1E0 }", "Sphere { center 1 2 3 radius 1.0000000000000001 }",
             "Sphere { center 1234567890123456 2 3 radius 1 }",
             "Sphere { center 0.00000000000000000000001 2 3 radius 1 }", "Sphere { center 1 2 3radius 1 }",
             "Sphere { center 1 2 radius 1 }", "Sphere { center 1 2 3 4 radius 1 }", "Sphere { radius 1 center 1 2 3 }",
             "Sphere { center 1 2 3 radius 1 ", "Sphere { center 1 2 3 radius 1", "Sphere { center 1 2 3 radius 1x }",
             "Sphere { center 1..2 2 3 radius 1 }", "Sphere { center . 2 3 radius 1 }", "Sphere { center - 2 3 radius 1 }",
             "Sphere { center 1 2 3 radius 1 } ", "Sphere { Center 1 2 3 radius 1 }", "Sphere center 1 2 3 radius 1 }",
             "Sphere { center1 2 3 radius 1 }", "Sphere { center 1{2 3 radius 1 }", "Sphere { center inf 2 3 radius 1 }",
             "Sphere { center 100000000000000000000 2 3 radius 1 }", "Spheres { center 1 2 3 radius 1 }"}) {
        const std::string s(text);
        const auto block = readPlainSphereBlock(s, 0);
        // One case reads (a trailing space after the brace is the next token's concern).
        if (s == "Sphere { center 1 2 3 radius 1 } ") {
            EXPECT_TRUE(block);
            continue;
        }
        EXPECT_FALSE(block) << text;
    }
}

}  // namespace
}  // namespace rt
