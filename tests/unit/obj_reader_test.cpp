// obj_reader.h, beyond the course's examples: faces naming vertices given further down, which
// out-of-range index is reported, and the column of the first word too many.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include "raytracer/diagnostics.h"
#include "raytracer/obj_reader.h"
#include "raytracer/text_file.h"
#include "test_temp_dir.h"

namespace rt {
namespace {

std::string errorOf(const std::string& text) {
    try {
        parseObj(text, "m.obj");
    } catch (const ParseError& e) {
        return formatParseError(e);
    }
    return "no error";
}

TEST(ObjReaderOnePass, FacesMayNameVerticesGivenLater) {
    const ObjMesh mesh = parseObj("f 3 1 2\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "m.obj");
    ASSERT_EQ(mesh.vertices.size(), 3u);
    ASSERT_EQ(mesh.faces.size(), 1u);
    EXPECT_EQ(mesh.faces[0][0], 2u);
    EXPECT_EQ(mesh.vertices.positions[1].x, 1.0);
}

TEST(ObjReaderOnePass, TheFirstIndexOutOfRangeInTheFileIsReported) {
    EXPECT_EQ(errorOf("v 0 0 0\nf 1 5 1\nf 9 1 1\nv 1 1 1\n"),
              "m.obj:2:5: error: vertex index 5 is out of range: the file has 2 vertices");
    EXPECT_EQ(errorOf("v 0 0 0\nf 1 1 99999999999\n"),
              "m.obj:2:7: error: vertex index 99999999999 is out of range: the file has 1 vertices");
}

TEST(ObjReaderOnePass, ABadLineComesBeforeAnyIndexOutOfRange) {
    EXPECT_EQ(errorOf("f 1 2 5\nv 0 0 x\n"), "m.obj:2:7: error: expected a number in a vertex, found 'x'");
}

TEST(ObjReaderOnePass, ExtraWordsArePointedAtWhereTheyStart) {
    EXPECT_EQ(errorOf("v 0 0 0\nf 1 1 1 1 1 1\n"), "m.obj:2:9: error: a face line is 'f i j k' (a triangle), found 6 indices");
    EXPECT_EQ(errorOf("v 0 0 0 \t 7 8\n"), "m.obj:1:11: error: a vertex line is 'v x y z', found 5 numbers");
}

// A mesh of several megabytes, so that it is parsed in parts: comments, blank lines, CRLF,
// 'i/j/k' faces and faces naming vertices given further down.
std::string largeObj(int n) {
    std::string text = "# a test mesh\n";
    for (int k = 0; k < n; ++k) {
        text += "v " + std::to_string(k % 997) + ".125 -" + std::to_string(k % 13) + "e-1 0.1" + std::to_string(k % 7) + "\r\n";
        if (k % 3 == 2) text += "f " + std::to_string(k + 1) + "/1/1 " + std::to_string(k) + " \t" + std::to_string(k + 2) + "\n";
        if (k % 1000 == 0) text += "\n   # a comment\n";
    }
    text += "v 1 2 3";
    return text;
}

TEST(ObjReaderInParallel, GivesTheMeshOfTheOnePassReader) {
    const std::string text = largeObj(150000);
    ASSERT_GT(text.size(), size_t{4} << 20);
    const ObjMesh one = parseObj(text, "m.obj");
    const ObjMesh parts = parseObjInParallel(text, "m.obj");
    ASSERT_EQ(parts.vertices.size(), one.vertices.size());
    ASSERT_EQ(parts.faces.size(), one.faces.size());
    for (size_t i = 0; i < one.vertices.size(); ++i) {
        ASSERT_EQ(parts.vertices.positions[i], one.vertices.positions[i]) << i;
        ASSERT_TRUE(parts.vertices.exact[i] == one.vertices.exact[i]) << i;
    }
    for (size_t i = 0; i < one.faces.size(); ++i) ASSERT_EQ(parts.faces[i], one.faces[i]) << i;
}

// loadObj maps a large file, or copies it while another mapping (a scene's) holds the guard
// against truncation: the same mesh either way, the one parseObj reads from its text.
TEST(ObjReaderFile, MappedOrCopiedGivesTheMeshOfItsText) {
    testing::TempDir dir;
    const std::string text = largeObj(20000);
    ASSERT_GT(text.size(), MappedTextFile::kCopiedBelow);
    std::ofstream(dir.file("m.obj"), std::ios::binary) << text;
    std::ofstream(dir.file("scene.txt"), std::ios::binary) << std::string(MappedTextFile::kCopiedBelow, ' ');
    const ObjMesh one = parseObj(text, "m.obj");
    for (const bool sceneMapped : {false, true}) {
        std::optional<MappedTextFile> scene;
        if (sceneMapped) scene.emplace(dir.file("scene.txt"), "scene");
        EXPECT_EQ(MappedTextFile(dir.file("m.obj"), "mesh").truncationSafe(), !sceneMapped);
        const ObjMesh loaded = loadObj(dir.file("m.obj"));
        ASSERT_EQ(loaded.vertices.size(), one.vertices.size());
        ASSERT_EQ(loaded.faces.size(), one.faces.size());
        for (size_t i = 0; i < one.vertices.size(); ++i) {
            ASSERT_EQ(loaded.vertices.positions[i], one.vertices.positions[i]) << i;
            ASSERT_TRUE(loaded.vertices.exact[i] == one.vertices.exact[i]) << i;
        }
        for (size_t i = 0; i < one.faces.size(); ++i) ASSERT_EQ(loaded.faces[i], one.faces[i]) << i;
    }
}

TEST(ObjReaderInParallel, ReportsTheFirstErrorAsTheOnePassReaderDoes) {
    const std::string text = largeObj(150000);
    auto errorInParallel = [](const std::string& t) {
        try {
            parseObjInParallel(t, "m.obj");
        } catch (const ParseError& e) {
            return formatParseError(e);
        }
        return std::string("no error");
    };
    // Late in the file (the second part), an index out of range earlier than a bad line, a
    // number too long for the fast path, a vertex named by a face before it.
    for (const std::string& bad : {text + "\nvt 0 0\n", text.substr(0, text.size() / 2) + "\nf 1 2 0\n" + text.substr(text.size() / 2),
                                   "f 1 1 999999\n" + text + "\nv 1 x 2\n", text + "\nv 1.00000000000000000000001 2 3\n",
                                   "f 1 2 200000\n" + text})
        EXPECT_EQ(errorInParallel(bad), errorOf(bad));
    EXPECT_EQ(errorInParallel(text + "\nv 1.00000000000000000000001 2 3\n"), "no error");
    EXPECT_EQ(parseObjInParallel(text + "\nv 1.00000000000000000000001 2 3\n", "m.obj").vertices.exact.back()[0].kind(),
              ExactValue::Kind::LongDecimal);
}

// The fast path reads plain decimals itself: every such form (signs, leading and trailing
// zeros, no digits on one side of the point, zero, 15 and 16 digits) and the words next to
// them give the one-pass reader's doubles and exact values, bit for bit.
TEST(ObjReaderInParallel, PlainDecimalsAreTheOnePassReadersNumbers) {
    const char* const numbers[] = {"0", "-0", "-0.000", "+1.5", "5.", ".5", "-.25", "000123.4500", "0.050",
                                   "123456789012345", "1234567890.12345", "1234567890123456", "1234567890.123456",
                                   "0.000000000000001", "0.0000000000000001", "0.1e1", "7E-3", "3.14159265358979",
                                   "-99999.9999999999", "0.3", "1e-99", "12345678901234567890"};
    std::string text;
    for (const char* a : numbers)
        for (const char* b : {"1", "0.1"}) text += std::string("v ") + a + " " + b + "\t" + a + "\r\n";
    const ObjMesh one = parseObj(text, "m.obj");
    const ObjMesh parts = parseObjInParallel(text, "m.obj");
    ASSERT_EQ(parts.vertices.size(), one.vertices.size());
    for (size_t i = 0; i < one.vertices.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(std::bit_cast<uint64_t>(parts.vertices.positions[i][k]), std::bit_cast<uint64_t>(one.vertices.positions[i][k]))
                << numbers[i / 2];
            EXPECT_TRUE(parts.vertices.exact[i][static_cast<size_t>(k)] == one.vertices.exact[i][static_cast<size_t>(k)])
                << numbers[i / 2];
        }
    for (const char* bad : {"1.5.", "1.5x", "--1", "+", ".", "1..2", "-"}) {
        const std::string t = std::string("v 1 ") + bad + " 2\n";
        auto error = [&](bool parallel) {
            try {
                parallel ? parseObjInParallel(t, "m.obj") : parseObj(t, "m.obj");
            } catch (const ParseError& e) {
                return formatParseError(e);
            }
            return std::string("no error");
        };
        EXPECT_EQ(error(true), error(false)) << bad;
        EXPECT_NE(error(true), "no error") << bad;
    }
}

// The fast path scans words without cutting lines first: every way a word or a line may end
// (at a space, a tab, '\r', the text's end with no newline), and the index forms it accepts or
// leaves to the one-pass reader, give the one-pass reader's mesh or its error.
TEST(ObjReaderInParallel, WordAndLineEndsAsTheOnePassReaderSees) {
    auto outcome = [](const ObjMesh& m) {
        std::string out;
        for (size_t i = 0; i < m.vertices.size(); ++i)
            for (int k = 0; k < 3; ++k) {
                out += std::to_string(m.vertices.positions[i][k]);
                out += ',';
            }
        for (const auto& f : m.faces)
            for (const uint32_t index : f) {
                out += std::to_string(index);
                out += ' ';
            }
        return out;
    };
    auto result = [&](bool parallel, const std::string& t) {
        try {
            return outcome(parallel ? parseObjInParallel(t, "m.obj") : parseObj(t, "m.obj"));
        } catch (const ParseError& e) {
            return formatParseError(e);
        }
    };
    const std::string vertices = "v 0 0 0\nv 1 0 0\n\tv 0 1 0\r\n";
    for (const char* tail :
         {"f 1 2 3", "f 1 2 3\n", "f 1 2 3 \r\n# end", "f\t1/2\t2//3 3/x/y\n", "f 0001 02 3\n", "f 00000000000000000001 2 3\n",
          "f 1x 2 3\n", "f 1 2 4\n", "f 0 1 2\n", "f 1 2\n", "f 1 2 3 1\n", "f 1 2 3/\n", "f /1 2 3\n", "f -1 2 3\n",
          "f 1 2 99999999999999999999999\n", "v 1 2\n", "v 1 2 3 4\n", "v 1 2 3 # c\n", "v 1 2 x\n", "v 1e-200 2 3\n",
          "v 1 2 3", "# only a comment", "\n\n  \n", "vv 1 2 3\n", "f1 2 3\n", "v 1 2 3\r", "f 1 2 3\r"})
        {
        const std::string text = vertices + std::string(tail);
        EXPECT_EQ(result(true, text), result(false, text)) << tail;
    }
}

}  // namespace
}  // namespace rt
