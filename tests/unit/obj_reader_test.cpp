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

}  // namespace
}  // namespace rt
