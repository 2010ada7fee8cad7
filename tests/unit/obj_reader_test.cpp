// obj_reader.h, beyond the course's examples: faces naming vertices given further down, which
// out-of-range index is reported, and the column of the first word too many.
#include <gtest/gtest.h>

#include <string>

#include "raytracer/diagnostics.h"
#include "raytracer/obj_reader.h"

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

}  // namespace
}  // namespace rt
