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

// readPlainSphere reads eight digits at a time where the text goes on far enough (padding), and
// otherwise as readPlainSphereBlock does: either way, exactly the blocks readPlainSphereBlock
// reads, to the same doubles.
void expectSameAsBlock(const std::string& block) {
    for (const std::string& text : {block, block + std::string(400, ' ') + "}"}) {
        const auto expected = readPlainSphereBlock(text, 0);
        PlainSphere sphere;
        const bool read = readPlainSphere(text, 0, sphere);
        ASSERT_EQ(read, expected.has_value()) << block;
        if (!read) continue;
        for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(std::signbit(sphere.center[i]), std::signbit(expected->center[i].value)) << block;
            EXPECT_EQ(sphere.center[i], expected->center[i].value) << block;
        }
        EXPECT_EQ(sphere.radius, expected->radius.value) << block;
        EXPECT_EQ(sphere.end, expected->end) << block;
    }
}

TEST(PlainSphereBlock, ReadsEightDigitsAtATimeToTheSameDoubles) {
    std::mt19937_64 rng(6837);
    for (int i = 0; i < 20000; ++i) {
        // Mostly single spaces (the usual spelling, which has a shortcut), sometimes others.
        const char* const gaps[] = {" ", " ", " ", " ", " ", "  ", "\t", " \n  "};
        auto gap = [&] { return std::string(gaps[rng() % 8]); };
        std::string block = rng() % 4 ? "Sphere { center" : "Sphere" + gap() + "{" + gap() + "center";
        for (int k = 0; k < 4; ++k) {
            if (k == 3) block += gap() + "radius";
            char buf[64];
            const int decimals = static_cast<int>(rng() % 17);  // past 15 digits in all: the rules'
            const double x = (static_cast<double>(rng() % 20000001) - 1e7) / static_cast<double>(1 + rng() % 100000);
            std::snprintf(buf, sizeof buf, "%s%.*f", rng() % 8 == 0 ? "+" : "", decimals, k == 3 ? std::abs(x) : x);
            block += gap() + buf;
        }
        block += gap() + "}";
        expectSameAsBlock(block);
        // And with one byte changed: a digit, a sign, a point, a space, a brace or a letter.
        std::string changed = block;
        changed[7 + rng() % (block.size() - 7)] = "0123456789-+. \t{}ex"[rng() % 20];
        expectSameAsBlock(changed);
    }
}

TEST(PlainSphereBlock, ReadsTheBlocksOfEveryOtherTestAlikeWhenPadded) {
    for (const char* text : {
             "Sphere { center 1 2 3 radius 0 }", "Sphere { center 1 2 3 radius -0 }", "Sphere { center 1e2 2 3 radius 1 }",
             "Sphere { center 12345678 2 3 radius 1 }", "Sphere { center 1234567 2 3 radius 1.12345678 }",
             "Sphere { center 1234567.1234567 2 3 radius 1.1234567 }", "Sphere { center 1 2 3 radius 1.0000000000000001 }",
             "Sphere { center .5 5. -.5 radius +.5 }", "Sphere{center\t1\r\n2 3\fradius\v4}",
             "Sphere { center 9.739035 -0.911849 9.508334 radius 0.0106238 }",
             "Sphere { center 9007199254740993 2 3 radius 1 }", "Sphere { center 1 2 3 radius 123456789012345 }",
             "Sphere { center 1 2 3 radius 0.000000000000001 }", "Sphere { center 1 2 3 radius .1234567890123456 }",
             "Sphere { center 1234567.12345678 0.12345678901234 -0.123456789012345 radius 1 }",
             "Sphere { center 0.00000000000001 12345678.5 3 radius 0.000000000000001 }",
             "Sphere { center 1 2 3 radius  1 }", "Sphere {  center 1 2 3 radius 1 }", "Sphere { center  1 2 3 radius 1 }",
             "Sphere { center 1 2 3 radius 1 }", "Sphere { center 1 2 3 radius 1}", "Sphere { center 1 2 3 radius\t1 }",
             "Sphere { center 1 2 3radius 1 }", "Sphere { center 1 2 radius 1 }", "Sphere { center 1{2 3 radius 1 }",
             "Sphere { center . 2 3 radius 1 }", "Sphere { center - 2 3 radius 1 }", "Sphere { center 1 2 3 radius 1x }"})
        expectSameAsBlock(text);
    // A block whose '}' is further than a plain block's window: neither reads it.
    expectSameAsBlock("Sphere { center 1 2 3 radius 1" + std::string(300, ' ') + "}");
    // Blocks whose '}' is at the window's edge, or just past it, after spaces anywhere.
    for (size_t spaces = 180; spaces < 260; ++spaces)
        for (const int where : {0, 1, 2, 3, 4, 5}) {
            std::string gaps[6] = {" ", " ", " ", " ", " ", " "};
            gaps[where] = std::string(spaces, ' ');
            expectSameAsBlock("Sphere {" + gaps[0] + "center 1.2345678 -2.25" + gaps[1] + "3.5" + gaps[2] + "radius" +
                              gaps[3] + "0.0106238" + gaps[4] + "}" + gaps[5]);
        }
}

}  // namespace
}  // namespace rt
