// The scene parser: every rule of the grammar, whitespace of every kind, and every error with
// its whole message and position ("file:line:col: error: ..."), as src/scene_parser.cpp
// words it.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "raytracer/diagnostics.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/scene_parser.h"
#include "test_temp_dir.h"

namespace rt {
namespace {

// The message parseScene throws for text, or "(parsed)".
std::string errorOf(std::string_view text, const std::string& file = "scene.txt") {
    try {
        parseScene(text, file);
    } catch (const ParseError& e) {
        EXPECT_EQ(formatParseError(e), e.what());
        return e.what();
    }
    return "(parsed)";
}

// A camera with one field per line, each keyword at column 5 (lines first .. first + 5).
std::string camera(const std::string& center = "0 0 10", const std::string& direction = "0 0 -1",
                   const std::string& up = "0 1 0", const std::string& size = "5") {
    return "OrthographicCamera {\n"
           "    center " + center + "\n"
           "    direction " + direction + "\n"
           "    up " + up + "\n"
           "    size " + size + "\n"
           "}\n";
}

// Lines 1-6 a camera, line 7 two materials; the group's text starts on line 8.
std::string withGroup(const std::string& group) {
    return camera() +
           "Materials { numMaterials 2 PhongMaterial { diffuseColor 1 0 0 } PhongMaterial { } }\n" +
           group;
}

int materialIndexOf(const Scene& scene, const Material* m) {
    for (size_t i = 0; i < scene.materials.size(); ++i)
        if (scene.materials[i].get() == m) return static_cast<int>(i);
    return -1;
}

void describeGroup(const Scene& scene, const Group& group, std::ostream& out) {
    out << "Group(" << group.getNumObjects() << ")[";
    for (int i = 0; i < group.getNumObjects(); ++i) {
        if (i) out << ", ";
        const Object3D* o = group.getObject(i);
        if (const auto* s = dynamic_cast<const Sphere*>(o)) {
            out << "Sphere(" << s->getCenter().x << " " << s->getCenter().y << " "
                << s->getCenter().z << " r " << s->getRadius() << " m"
                << materialIndexOf(scene, s->getMaterial()) << ")";
        } else if (const auto* g = dynamic_cast<const Group*>(o)) {
            describeGroup(scene, *g, out);
        } else {
            out << "?";
        }
    }
    out << "]";
}

// Everything the parser produced, as one line per part.
std::string describe(const Scene& scene) {
    std::ostringstream out;
    out.precision(17);
    if (const auto* c = dynamic_cast<const OrthographicCamera*>(scene.camera.get())) {
        out << "camera center " << c->getCenter().x << " " << c->getCenter().y << " "
            << c->getCenter().z << " direction " << c->getDirection().x << " "
            << c->getDirection().y << " " << c->getDirection().z << " up " << c->getUp().x << " "
            << c->getUp().y << " " << c->getUp().z << " size " << c->getSize() << "\n";
    } else {
        out << "camera ?\n";
    }
    const auto& bg = scene.background.bytes;
    out << "background " << int(bg[0]) << " " << int(bg[1]) << " " << int(bg[2]) << "\n";
    for (const auto& m : scene.materials) {
        const auto& b = m->diffuse().bytes;
        out << "material " << int(b[0]) << " " << int(b[1]) << " " << int(b[2]) << "\n";
    }
    if (scene.root) describeGroup(scene, *scene.root, out);
    out << "\n";
    return out.str();
}

const char* const kFullScene = R"(OrthographicCamera {
    center 0 0 10
    direction 0 0 -2
    up 0 1 1
    size 5.5
}

Background { color 0.1 0.2 1 }

Materials {
    numMaterials 3
    PhongMaterial { diffuseColor 1 0 0 }
    PhongMaterial { }
    PhongMaterial {
        diffuseColor 0 0.5 -1
    }
}

Group {
    numObjects 3
    MaterialIndex 1
    Sphere { center 1 2 3 radius 0.5 }
    Group {
        numObjects 2
        Sphere { center -1 0 0 radius 1 }
        MaterialIndex 2
        Group { numObjects 0 }
    }
    Sphere { center 0 0 -1e3 radius 2.5e2 }
}
)";

const char* const kFullSceneDescription =
    "camera center 0 0 10 direction 0 0 -1 up 0 1 0 size 5.5\n"
    "background 25 51 255\n"
    "material 255 0 0\n"
    "material 255 255 255\n"
    "material 0 127 0\n"
    "Group(3)[Sphere(1 2 3 r 0.5 m1), Group(2)[Sphere(-1 0 0 r 1 m1), Group(0)[]], "
    "Sphere(0 0 -1000 r 250 m2)]\n";

TEST(SceneParser, ParsesEveryRule) {
    const Scene scene = parseScene(kFullScene, "scene.txt");
    EXPECT_EQ(describe(scene), kFullSceneDescription);
    EXPECT_EQ(scene.spheres.size(), 3u);
    EXPECT_EQ(scene.groups.size(), 3u);
    ASSERT_NE(scene.root, nullptr);
    EXPECT_EQ(scene.root->getNumFilled(), 3);
}

// A material without diffuseColor is white; MaterialIndex is parser state, carried into a
// nested group and out of it again.
TEST(SceneParser, MaterialDefaultsAndMaterialIndexAcrossGroups) {
    const Scene scene = parseScene(withGroup("Group { numObjects 3\n"
                                             "  MaterialIndex 1\n"
                                             "  Group { numObjects 2\n"
                                             "    Sphere { center 0 0 0 radius 1 }\n"
                                             "    MaterialIndex 0\n"
                                             "    Sphere { center 0 0 1 radius 1 }\n"
                                             "  }\n"
                                             "  Sphere { center 0 0 2 radius 1 }\n"
                                             "  MaterialIndex 1 MaterialIndex 0\n"
                                             "  Sphere { center 0 0 3 radius 1 }\n"
                                             "}\n"),
                                   "scene.txt");
    EXPECT_EQ(scene.materials[1]->getDiffuseColor(), glm::vec3(1.0f));
    EXPECT_EQ(scene.materials[1]->diffuse().bytes, (std::array<uint8_t, 3>{255, 255, 255}));
    std::ostringstream out;
    describeGroup(scene, *scene.root, out);
    EXPECT_EQ(out.str(),
              "Group(3)[Group(2)[Sphere(0 0 0 r 1 m1), Sphere(0 0 1 r 1 m0)], "
              "Sphere(0 0 2 r 1 m0), Sphere(0 0 3 r 1 m0)]");
}

TEST(SceneParser, BlocksInAnyOrderAndBackgroundOptional) {
    const Scene scene = parseScene("Materials { numMaterials 1 PhongMaterial { } }\n"
                                   "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n" +
                                       camera(),
                                   "scene.txt");
    // The course parser's default background is grey (0.5, 0.5, 0.5): 127 each.
    EXPECT_EQ(scene.background.bytes, (std::array<uint8_t, 3>{127, 127, 127}));
    EXPECT_EQ(scene.spheres.size(), 1u);
    ASSERT_NE(scene.camera, nullptr);
}

TEST(SceneParser, BackgroundKeysAreOptionalAndInAnyOrder) {
    const std::string objects = "Materials { numMaterials 0 }\nGroup { numObjects 0 }\n";
    const Scene empty = parseScene(camera() + "Background { }\n" + objects, "scene.txt");
    EXPECT_EQ(empty.background.bytes, (std::array<uint8_t, 3>{127, 127, 127}));
    EXPECT_EQ(empty.ambientLight.bytes, (std::array<uint8_t, 3>{0, 0, 0}));
    const Scene both = parseScene(
        camera() + "Background { ambientLight 0.2 0.2 0.2 color 0.1 0.7 1 }\n" + objects, "scene.txt");
    EXPECT_EQ(both.background.bytes, (std::array<uint8_t, 3>{25, 178, 255}));
    EXPECT_EQ(both.ambientLight.bytes, (std::array<uint8_t, 3>{51, 51, 51}));
    const Scene ambientOnly =
        parseScene(camera() + "Background { ambientLight 1 0 0 }\n" + objects, "scene.txt");
    EXPECT_EQ(ambientOnly.background.bytes, (std::array<uint8_t, 3>{127, 127, 127}));
}

TEST(SceneParser, MaterialIsAnotherNameForPhongMaterial) {
    // The course's assignment-1 and -2 parsers read "Material"; its scene files write
    // "PhongMaterial". Both are accepted, mixed too.
    const Scene scene = parseScene(camera() +
                                       "Materials { numMaterials 2 Material { diffuseColor 0.1 0.2 0.3 }\n"
                                       "  PhongMaterial { } }\nGroup { numObjects 0 }\n",
                                   "scene.txt");
    ASSERT_EQ(scene.materials.size(), 2u);
    EXPECT_EQ(scene.materials[0]->diffuse().bytes, (std::array<uint8_t, 3>{25, 51, 76}));
    EXPECT_EQ(scene.materials[1]->diffuse().bytes, (std::array<uint8_t, 3>{255, 255, 255}));
}

TEST(SceneParser, ConformanceSceneSevenParses) {
    // scene1_07.txt as the course ships it: tabs and trailing spaces.
    const char* text =
        "\nOrthographicCamera {\n    center 0 0 0\n    direction 0 0 -1  \n    up 0 1 0\n    size 5\n}\n\n"
        "Background { color 0 0 0 }\n\nMaterials {\n    numMaterials 3\n    PhongMaterial {\n"
        "        diffuseColor 1 1 0\n    }\n    PhongMaterial {\n        diffuseColor 0 1 1\n    }\n"
        "    PhongMaterial {\n        diffuseColor 1 0 1\n    }\n}\n\nGroup {\n    numObjects 3\n"
        "    MaterialIndex 0\n    Sphere {\n\tcenter -1 0 -1\n        radius 1 \n    }\n"
        "    MaterialIndex 1\n    Sphere {\n\tcenter 0 0 0\n        radius 1 \n    }\n"
        "    MaterialIndex 2\n    Sphere {\n\tcenter 1 0 1\n        radius 1 \n    }\n}\n";
    const Scene scene = parseScene(text, "scene1_07.txt");
    EXPECT_EQ(describe(scene),
              "camera center 0 0 0 direction 0 0 -1 up 0 1 0 size 5\n"
              "background 0 0 0\n"
              "material 255 255 0\nmaterial 0 255 255\nmaterial 255 0 255\n"
              "Group(3)[Sphere(-1 0 -1 r 1 m0), Sphere(0 0 0 r 1 m1), Sphere(1 0 1 r 1 m2)]\n");
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    size_t pos = 0;
    while ((pos = s.find(from, pos)) != std::string::npos) {
        s.replace(pos, from.size(), to);
        pos += to.size();
    }
    return s;
}

TEST(SceneParser, CrlfAndTabsParseTheSame) {
    const std::string crlf = replaceAll(kFullScene, "\n", "\r\n");
    EXPECT_EQ(describe(parseScene(crlf, "scene.txt")), kFullSceneDescription);
    const std::string tabs = replaceAll(kFullScene, " ", "\t");
    EXPECT_EQ(describe(parseScene(tabs, "scene.txt")), kFullSceneDescription);
    const std::string mixed = replaceAll(replaceAll(kFullScene, "\n", "\r\n\t"), " ", " \t\f\v");
    EXPECT_EQ(describe(parseScene(mixed, "scene.txt")), kFullSceneDescription);
    EXPECT_EQ(describe(parseScene(replaceAll(kFullScene, "\n", "\r"), "scene.txt")),
              kFullSceneDescription);
}

TEST(SceneParser, CrlfErrorsHaveTheSamePositions) {
    const std::string lf = withGroup("Group {\n    numObjects 1\n    MaterialIndex 0\n    Sphere { center 0 0 0 radus 1 }\n}\n");
    const std::string expected = "scene.txt:11:27: error: expected 'radius', found 'radus'";
    EXPECT_EQ(errorOf(lf), expected);
    EXPECT_EQ(errorOf(replaceAll(lf, "\n", "\r\n")), expected);
}

TEST(SceneParser, ATabIsOneColumn) {
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0\n\tSphere { center 0 0 0\n\t\tradus 1 } }\n")),
              "scene.txt:10:3: error: expected 'radius', found 'radus'");
}

TEST(SceneParser, ParseErrorKeepsItsParts) {
    try {
        parseScene("OrthographicCamera {\n  centre 0 0 0", "dir/my scene.txt");
        FAIL() << "parsed";
    } catch (const ParseError& e) {
        EXPECT_EQ(e.loc().file, "dir/my scene.txt");
        EXPECT_EQ(e.loc().line, 2);
        EXPECT_EQ(e.loc().column, 3);
        EXPECT_EQ(e.message(), "expected 'center', found 'centre'");
        EXPECT_STREQ(e.what(), "dir/my scene.txt:2:3: error: expected 'center', found 'centre'");
    }
}

// ---- Every error. ----

TEST(SceneParserError, MisspelledKeyword) {
    EXPECT_EQ(errorOf("Materials { numMaterials 1 PhongMaterial { } }\n"
                      "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0\n"
                      "    radus 1 } }\n"),
              "scene.txt:3:5: error: expected 'radius', found 'radus'");
    EXPECT_EQ(errorOf(camera("0 0 0", "0 0 -1", "0 1 0", "5") + "Background { colour 1 0 0 }"),
              "scene.txt:7:14: error: expected 'color', 'ambientLight' or '}', found 'colour'");
    EXPECT_EQ(errorOf(camera("0 0 0", "0 0 -1", "0 1 0", "5") + "Background { color 1 0 0 color 0 0 0 }"),
              "scene.txt:7:26: error: a second 'color' in 'Background'");
    EXPECT_EQ(errorOf(camera("0 0 0", "0 0 -1", "0 1 0", "5") +
                      "Background { ambientLight 1 0 0 ambientLight 0 0 0 }"),
              "scene.txt:7:33: error: a second 'ambientLight' in 'Background'");
    EXPECT_EQ(errorOf("Materials { numMaterial 1 }"),
              "scene.txt:1:13: error: expected 'numMaterials', found 'numMaterial'");
    EXPECT_EQ(errorOf("Group { numobjects 1 }"),
              "scene.txt:1:9: error: expected 'numObjects', found 'numobjects'");
}

TEST(SceneParserError, UnknownTopLevelKeyword) {
    EXPECT_EQ(errorOf("SpotLight { }"),
              "scene.txt:1:1: error: expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', "
              "'Materials', 'Fog' or 'Group', found 'SpotLight'");
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 0 }\n  Light { }\n")),
              "scene.txt:9:3: error: expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', "
              "'Materials', 'Fog' or 'Group', found 'Light'");
    EXPECT_EQ(errorOf("  {"),
              "scene.txt:1:3: error: expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', "
              "'Materials', 'Fog' or 'Group', found '{'");
}

TEST(SceneParserError, TrailingTokenAfterTheScene) {
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 0 }\n}\n")),
              "scene.txt:9:1: error: expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', "
              "'Materials', 'Fog' or 'Group', found '}'");
}

TEST(SceneParserError, UnknownObjectInAGroup) {
    EXPECT_EQ(errorOf(withGroup("Group {\n    numObjects 1\n    MaterialIndex 0\n    Cube { }\n}\n")),
              "scene.txt:11:5: error: expected 'Sphere', 'Plane', 'Triangle', 'TriangleMesh', 'Cylinder', 'Cone', 'Group', 'Transform', 'MaterialIndex' or '}', found 'Cube'");
}

TEST(SceneParserError, UnknownMaterial) {
    EXPECT_EQ(errorOf("Materials {\n  numMaterials 1\n  Lambert { }\n}"),
              "scene.txt:3:3: error: expected 'PhongMaterial', 'Material' or '}', found 'Lambert'");
}

TEST(SceneParserError, UnknownMaterialField) {
    EXPECT_EQ(errorOf("Materials {\n  numMaterials 1\n  PhongMaterial {\n    shininess 1\n  }\n}"),
              "scene.txt:4:5: error: expected 'diffuseColor', 'specularColor', 'exponent' or '}', found "
              "'shininess'");
}

TEST(SceneParserError, MissingBrace) {
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0\n  Sphere center 0 0 0 radius 1 }\n}\n")),
              "scene.txt:9:10: error: expected '{' after 'Sphere', found 'center'");
    EXPECT_EQ(errorOf("OrthographicCamera center"),
              "scene.txt:1:20: error: expected '{' after 'OrthographicCamera', found 'center'");
    EXPECT_EQ(errorOf("Background }"),
              "scene.txt:1:12: error: expected '{' after 'Background', found '}'");
}

TEST(SceneParserError, ExtraValueBeforeClosingBrace) {
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0\n  Sphere { center 0 0 0 radius 1 2 }\n}\n")),
              "scene.txt:9:34: error: expected '}' to close 'Sphere' (line 9), found '2'");
    EXPECT_EQ(errorOf("OrthographicCamera {\n center 0 0 0\n direction 0 0 1\n up 0 1 0\n size 1 1\n}"),
              "scene.txt:5:9: error: expected '}' to close 'OrthographicCamera' (line 1), found '1'");
}

TEST(SceneParserError, CameraFieldsOutOfOrder) {
    EXPECT_EQ(errorOf("OrthographicCamera {\n    direction 0 0 -1\n    center 0 0 0\n"),
              "scene.txt:2:5: error: expected 'center', found 'direction'");
    EXPECT_EQ(errorOf("OrthographicCamera {\n    center 0 0 0\n    direction 0 0 -1\n    size 1\n"),
              "scene.txt:4:5: error: expected 'up', found 'size'");
}

TEST(SceneParserError, TruncatedFile) {
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius")),
              "scene.txt:8:66: error: expected a number after 'radius', found end of file");
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius\n")),
              "scene.txt:9:1: error: expected a number after 'radius', found end of file");
    EXPECT_EQ(errorOf("OrthographicCamera {"),
              "scene.txt:1:21: error: expected 'center', found end of file");
    EXPECT_EQ(errorOf("OrthographicCamera"),
              "scene.txt:1:19: error: expected '{' after 'OrthographicCamera', found end of file");
    EXPECT_EQ(errorOf(withGroup("Group {\n  numObjects 1\n  MaterialIndex 0\n  Sphere { center 0 0 0 radius 1 }\n")),
              "scene.txt:12:1: error: expected '}' to close 'Group' (line 8), found end of file");
    EXPECT_EQ(errorOf("Group { numObjects"),
              "scene.txt:1:19: error: expected a count after 'numObjects', found end of file");
    EXPECT_EQ(errorOf("Materials { numMaterials 1 PhongMaterial { diffuseColor 1 1"),
              "scene.txt:1:60: error: expected a number after 'diffuseColor', found end of file");
    EXPECT_EQ(errorOf("Materials { numMaterials 1 PhongMaterial {"),
              "scene.txt:1:43: error: expected '}' to close 'PhongMaterial' (line 1), found end of file");
}

TEST(SceneParserError, TooFewObjects) {
    EXPECT_EQ(errorOf(withGroup("Group {\n  numObjects 3\n  MaterialIndex 0\n"
                                "  Sphere { center 0 0 0 radius 1 }\n  Sphere { center 0 0 1 radius 1 }\n}\n")),
              "scene.txt:13:1: error: numObjects is 3 but 2 objects are given");
}

TEST(SceneParserError, TooManyObjects) {
    EXPECT_EQ(errorOf(withGroup("Group {\n  numObjects 1\n  MaterialIndex 0\n"
                                "  Sphere { center 0 0 0 radius 1 }\n  Sphere { center 0 0 1 radius 1 }\n}\n")),
              "scene.txt:12:3: error: more objects than numObjects 1");
    EXPECT_EQ(errorOf(withGroup("Group {\n  numObjects 0\n  Group { numObjects 0 }\n}\n")),
              "scene.txt:10:3: error: more objects than numObjects 0");
}

TEST(SceneParserError, NumMaterialsMismatch) {
    EXPECT_EQ(errorOf("Materials {\n  numMaterials 3\n  PhongMaterial { }\n  PhongMaterial { }\n}\n"),
              "scene.txt:5:1: error: numMaterials is 3 but 2 materials are given");
    EXPECT_EQ(errorOf("Materials {\n  numMaterials 1\n  PhongMaterial { }\n  PhongMaterial { }\n}\n"),
              "scene.txt:4:3: error: more materials than numMaterials 1");
    EXPECT_EQ(errorOf("Materials { numMaterials 0 PhongMaterial { } }"),
              "scene.txt:1:28: error: more materials than numMaterials 0");
}

TEST(SceneParserError, MaterialIndexOutOfRange) {
    EXPECT_EQ(errorOf(withGroup("Group {\n  numObjects 1\n  MaterialIndex 2\n")),
              "scene.txt:10:17: error: material index 2 is out of range: there are 2 materials (0 to 1)");
    EXPECT_EQ(errorOf("Materials { numMaterials 1 PhongMaterial { } }\nGroup { numObjects 1 MaterialIndex 1"),
              "scene.txt:2:36: error: material index 1 is out of range: there are 1 materials (0 to 0)");
    EXPECT_EQ(errorOf("Group { numObjects 1 MaterialIndex 0 }"),
              "scene.txt:1:36: error: material index 0 is out of range: no materials are defined before it");
    EXPECT_EQ(errorOf("Group { numObjects 1 MaterialIndex -1 }"),
              "scene.txt:1:36: error: expected a non-negative whole number after 'MaterialIndex', found '-1'");
    EXPECT_EQ(errorOf("Group { numObjects 1 MaterialIndex 1.0 }"),
              "scene.txt:1:36: error: expected a non-negative whole number after 'MaterialIndex', found '1.0'");
    EXPECT_EQ(errorOf("Group { numObjects 1 MaterialIndex }"),
              "scene.txt:1:36: error: expected a count after 'MaterialIndex', found '}'");
}

TEST(SceneParserError, SphereBeforeAnyMaterialIndex) {
    EXPECT_EQ(errorOf(withGroup("Group {\n  numObjects 1\n  Sphere { center 0 0 0 radius 1 }\n}\n")),
              "scene.txt:10:3: error: a 'Sphere' before any 'MaterialIndex'");
}

TEST(SceneParserError, NonNumericNumber) {
    EXPECT_EQ(errorOf(camera("0 x 0")),
              "scene.txt:2:14: error: expected a number after 'center', found 'x'");
    EXPECT_EQ(errorOf(camera("0 0 1,5")),
              "scene.txt:2:16: error: expected a number after 'center', found '1,5'");
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius }")),
              "scene.txt:8:67: error: expected a number after 'radius', found '}'");
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 { radius 1 }")),
              "scene.txt:8:58: error: expected a number after 'center', found '{'");
    EXPECT_EQ(errorOf("Background { color 1 0x10 0 }"),
              "scene.txt:1:22: error: expected a number after 'color', found '0x10'");
}

TEST(SceneParserError, InfinityAndNanAreNotNumbers) {
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius inf }")),
              "scene.txt:8:67: error: expected a number after 'radius', found 'inf'");
    EXPECT_EQ(errorOf(camera("nan 0 0")),
              "scene.txt:2:12: error: expected a number after 'center', found 'nan'");
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 -1", "0 1 0", "Infinity")),
              "scene.txt:5:10: error: expected a number after 'size', found 'Infinity'");
}

TEST(SceneParserError, NumberOutOfRange) {
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1e400 }")),
              "scene.txt:8:67: error: number '1e400' is out of range (beyond what a double holds)");
    EXPECT_EQ(errorOf(camera("1e-400 0 0")),
              "scene.txt:2:12: error: number '1e-400' is out of range (beyond what a double holds)");
    EXPECT_EQ(errorOf("Background { color 0 -2e308 0 }"),
              "scene.txt:1:22: error: number '-2e308' is out of range (beyond what a double holds)");
}

TEST(SceneParserError, ZeroDirection) {
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 0")),
              "scene.txt:3:5: error: camera direction must not be zero");
    EXPECT_EQ(errorOf(camera("0 0 10", "0 -0 0.0e5")),
              "scene.txt:3:5: error: camera direction must not be zero");
}

TEST(SceneParserError, UpParallelToDirection) {
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 -1", "0 0 3")),
              "scene.txt:4:5: error: camera up must not be zero or parallel to direction");
    EXPECT_EQ(errorOf(camera("0 0 10", "1 2 3", "-0.1 -0.2 -0.3")),
              "scene.txt:4:5: error: camera up must not be zero or parallel to direction");
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 -1", "0 0 0")),
              "scene.txt:4:5: error: camera up must not be zero or parallel to direction");
}

// Geometry is limited to magnitudes 1e-100 to 1e100 or 0 (scene_number.h); colours are not.
TEST(SceneParserError, GeometryBeyondTheLimits) {
    const std::string limit = " is out of range: geometry is limited to magnitudes from 1e-100 to 1e100 (or 0)";
    EXPECT_EQ(errorOf(camera("0 0 10", "1 0 0", "1 1e-300 0")), "scene.txt:4:10: error: number '1e-300'" + limit);
    EXPECT_EQ(errorOf(camera("0 2e100 10")), "scene.txt:2:14: error: number '2e100'" + limit);
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 -1", "0 1 0", "1e-101")), "scene.txt:5:10: error: number '1e-101'" + limit);
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1.5e100 }")),
              "scene.txt:8:67: error: number '1.5e100'" + limit);
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 -9.9e-101 0 radius 1 }")),
              "scene.txt:8:56: error: number '-9.9e-101'" + limit);
    // At the limits, and colours beyond them, the scene parses.
    const Scene scene = parseScene(camera("1e100 -1e-100 0", "0 0 -1", "0 1 0", "1e100") +
                                       "Background { color 1e200 -1e-200 0.5 }\n"
                                       "Materials { numMaterials 1 PhongMaterial { diffuseColor 1e-300 2 -7 } }\n"
                                       "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1e-100 } }\n",
                                   "scene.txt");
    EXPECT_EQ(scene.background.bytes, (std::array<uint8_t, 3>{255, 0, 127}));
    EXPECT_EQ(scene.materials[0]->diffuse().bytes, (std::array<uint8_t, 3>{0, 255, 0}));
    EXPECT_EQ(scene.spheres.front().getRadius(), 1e-100);
}

// 0.1 0.2 0.3 and 1 2 3 are parallel exactly, though their doubles are not.
TEST(SceneParserError, UpExactlyParallelInDecimal) {
    EXPECT_EQ(errorOf(camera("0 0 10", "0.1 0.2 0.3", "1 2 3")),
              "scene.txt:4:5: error: camera up must not be zero or parallel to direction");
}

TEST(SceneParserError, SizeNotPositive) {
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 -1", "0 1 0", "0")),
              "scene.txt:5:10: error: camera size must be positive, found '0'");
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 -1", "0 1 0", "-2.5")),
              "scene.txt:5:10: error: camera size must be positive, found '-2.5'");
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 -1", "0 1 0", "-0")),
              "scene.txt:5:10: error: camera size must be positive, found '-0'");
}

TEST(SceneParserError, RadiusNotPositive) {
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 0 }")),
              "scene.txt:8:67: error: sphere radius must be positive, found '0'");
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius -1 }")),
              "scene.txt:8:67: error: sphere radius must be positive, found '-1'");
    EXPECT_EQ(errorOf(withGroup("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius -0.0 }")),
              "scene.txt:8:67: error: sphere radius must be positive, found '-0.0'");
}

TEST(SceneParserError, MissingCamera) {
    EXPECT_EQ(errorOf("Materials { numMaterials 1 PhongMaterial { } }\n"
                      "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n"),
              "scene.txt:3:1: error: the scene has no camera ('OrthographicCamera' or 'PerspectiveCamera')");
    EXPECT_EQ(errorOf(""), "scene.txt:1:1: error: the scene has no camera ('OrthographicCamera' or 'PerspectiveCamera')");
    EXPECT_EQ(errorOf("  \n\t \r\n   "), "scene.txt:3:4: error: the scene has no camera ('OrthographicCamera' or 'PerspectiveCamera')");
}

TEST(SceneParserError, MissingGroup) {
    EXPECT_EQ(errorOf(camera() + "Background { color 0 0 0 }"),
              "scene.txt:7:27: error: the scene has no 'Group'");
}

TEST(SceneParserError, DuplicateBlocks) {
    EXPECT_EQ(errorOf(camera() + camera()),
              "scene.txt:7:1: error: a second camera 'OrthographicCamera': a scene has one camera");
    EXPECT_EQ(errorOf("Background { color 0 0 0 }\n  Background { color 1 1 1 }"),
              "scene.txt:2:3: error: a second 'Background'");
    EXPECT_EQ(errorOf("Materials { numMaterials 0 } Materials { numMaterials 0 }"),
              "scene.txt:1:30: error: a second 'Materials' block");
    EXPECT_EQ(errorOf("Group { numObjects 0 }\nGroup { numObjects 0 }"),
              "scene.txt:2:1: error: a second top-level 'Group': a scene has one");
}

TEST(SceneParserError, CountNotAWholeNumber) {
    EXPECT_EQ(errorOf("Group { numObjects -1 }"),
              "scene.txt:1:20: error: expected a non-negative whole number after 'numObjects', found '-1'");
    EXPECT_EQ(errorOf("Group { numObjects 1e3 }"),
              "scene.txt:1:20: error: expected a non-negative whole number after 'numObjects', found '1e3'");
    EXPECT_EQ(errorOf("Group { numObjects }"),
              "scene.txt:1:20: error: expected a count after 'numObjects', found '}'");
    EXPECT_EQ(errorOf("Group { numObjects 2000000001 }"),
              "scene.txt:1:20: error: count '2000000001' is too large (at most 2000000000)");
    EXPECT_EQ(errorOf("Materials { numMaterials 99999999999999999999999999 }"),
              "scene.txt:1:26: error: count '99999999999999999999999999' is too large (at most 2000000000)");
}

// Builds depth nested groups, one "Group {" per line from line 2, a sphere in the innermost.
std::string nestedGroups(int depth) {
    std::string text = "Materials { numMaterials 1 PhongMaterial { } }\n";
    for (int i = 0; i < depth; ++i) text += "Group { numObjects 1\n";
    text += "MaterialIndex 0 Sphere { center 0 0 0 radius 1 }\n";
    for (int i = 0; i < depth; ++i) text += "}\n";
    return text + camera();
}

TEST(SceneParserError, NestingDeeperThanTheLimit) {
    EXPECT_EQ(errorOf(nestedGroups(kMaxGroupNesting + 1)),
              "scene.txt:" + std::to_string(kMaxGroupNesting + 2) +
                  ":1: error: groups nested more than 1000 deep");
    EXPECT_EQ(errorOf(nestedGroups(100000)),
              "scene.txt:" + std::to_string(kMaxGroupNesting + 2) +
                  ":1: error: groups nested more than 1000 deep");
}

TEST(SceneParser, NestingAtTheLimitParsesAndRenders) {
    Scene scene = parseScene(nestedGroups(kMaxGroupNesting), "scene.txt");
    EXPECT_EQ(scene.groups.size(), static_cast<size_t>(kMaxGroupNesting));
    Hit h;
    EXPECT_TRUE(scene.root->intersect(Ray({0, 0, 10}, {0, 0, -1}), h, 0.0f));
    EXPECT_EQ(h.getT(), 9.0);
    EXPECT_EQ(h.getObject(), &scene.spheres.front());
}

// An untrusted count is not allocated: the mismatch is reported at once.
TEST(SceneParserError, HugeCountWithFewObjects) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(errorOf(withGroup("Group {\n  numObjects 2000000000\n  MaterialIndex 0\n"
                                "  Sphere { center 0 0 0 radius 1 }\n}\n")),
              "scene.txt:12:1: error: numObjects is 2000000000 but 1 objects are given");
    EXPECT_EQ(errorOf("Materials { numMaterials 2000000000 PhongMaterial { } }"),
              "scene.txt:1:55: error: numMaterials is 2000000000 but 1 materials are given");
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(ms, 500.0);
}

TEST(SceneParserError, MegabyteTokenIsCutShort) {
    const std::string token(1 << 20, 'a');
    EXPECT_EQ(errorOf(token),
              "scene.txt:1:1: error: expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', "
              "'Materials', 'Fog' or 'Group', found '" + std::string(40, 'a') + "' (1048576 bytes, shown in part)");
    const std::string digits(1 << 20, '7');
    EXPECT_EQ(errorOf(camera("0 0 " + digits)),
              "scene.txt:2:16: error: number '" + std::string(40, '7') +
                  "' (1048576 bytes, shown in part) has more than 1000 significant digits");
    const std::string junk = "x" + std::string((1 << 20) - 1, '\x80');
    EXPECT_EQ(errorOf(camera("0 0 " + junk)),
              "scene.txt:2:16: error: expected a number after 'center', found 'x" +
                  [] {
                      std::string s;
                      for (int i = 0; i < 39; ++i) s += "\\x80";
                      return s;
                  }() +
                  "' (1048576 bytes, shown in part)");
}

// Up to 40 bytes a token is shown whole; from 41 it is cut to 40 and its length stated.
TEST(SceneParserError, LongTokenBoundary) {
    const std::string prefix =
        "scene.txt:1:1: error: expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found '";
    EXPECT_EQ(errorOf(std::string(40, 'b')), prefix + std::string(40, 'b') + "'");
    EXPECT_EQ(errorOf(std::string(41, 'b')),
              prefix + std::string(40, 'b') + "' (41 bytes, shown in part)");
}

// Exact arithmetic costs in proportion to the digits: more than 1000 significant digits are
// refused, even when they make a plain 1.
TEST(SceneParserError, TooManySignificantDigits) {
    const std::string one = "1." + std::string(1 << 20, '0');
    EXPECT_EQ(errorOf(camera("0 0 10", "0 0 -1", "0 1 0", one)),
              "scene.txt:5:10: error: number '1." + std::string(38, '0') +
                  "' (1048578 bytes, shown in part) has more than 1000 significant digits");
    const std::string justEnough = "0." + std::string(999, '9');
    const Scene scene = parseScene(camera("0 0 10", "0 0 -1", "0 1 0", justEnough) + "Group { numObjects 0 }",
                                   "scene.txt");
    EXPECT_EQ(dynamic_cast<const OrthographicCamera&>(*scene.camera).getSize(), 1.0);
}

TEST(SceneParserError, BinaryGarbageIsEscaped) {
    EXPECT_EQ(errorOf(std::string("\x01\xff\x00zz\x7f", 6)),
              "scene.txt:1:1: error: expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', "
              "'Materials', 'Fog' or 'Group', found '\\x01\\xff\\x00zz\\x7f'");
    EXPECT_EQ(errorOf("Group { numObjects 1 'it\\s' }"),
              "scene.txt:1:22: error: expected 'Sphere', 'Plane', 'Triangle', 'TriangleMesh', 'Cylinder', 'Cone', 'Group', 'Transform', 'MaterialIndex' or '}', found "
              "'\\x27it\\x5cs\\x27'");
    EXPECT_EQ(errorOf(camera("0 0 d\xc3\xa9j\xc3\xa0")),
              "scene.txt:2:16: error: expected a number after 'center', found 'd\\xc3\\xa9j\\xc3\\xa0'");
    // A NUL byte does not end the text or the token.
    EXPECT_EQ(errorOf(camera() + std::string("Group { numObjects 0 }\0", 23)),
              "scene.txt:7:23: error: expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', "
              "'Materials', 'Fog' or 'Group', found '\\x00'");
}

// ---- loadScene ----

using testing::TempDir;

TEST(LoadScene, ReadsAFileAndNamesItInErrors) {
    TempDir dir;
    const std::string good = dir.path() + "/good.txt";
    testing::writeFile(good, kFullScene);
    EXPECT_EQ(describe(loadScene(good)), kFullSceneDescription);
    const std::string bad = dir.path() + "/bad.txt";
    testing::writeFile(bad, "Group { numObjects x }");
    try {
        loadScene(bad);
        ADD_FAILURE() << "parsed";
    } catch (const ParseError& e) {
        EXPECT_EQ(std::string(e.what()),
                  bad + ":1:20: error: expected a non-negative whole number after 'numObjects', found 'x'");
    }
}

TEST(LoadScene, MissingFileAndDirectory) {
    TempDir dir;
    const std::string missing = dir.path() + "/missing.txt";
    try {
        loadScene(missing);
        ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot open scene '" + missing + "': No such file or directory");
    }
    try {
        loadScene(dir.path());
        ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot read scene '" + dir.path() + "': it is a directory");
    }
    try {
        loadScene("/dev/null");
        ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot read scene '/dev/null': not a regular file");
    }
}

}  // namespace
}  // namespace rt

// ---- Assignment 2's grammar. ----

namespace rt {
namespace {

const char* const kPerspective = "PerspectiveCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 angle 30 }\n";
const char* const kOneMaterial = "Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }\n";

TEST(SceneParserAssignment2, EveryNewBlockParses) {
    const Scene scene = parseScene(std::string(kPerspective) +
                                       "Lights { numLights 2 DirectionalLight { direction -1 -1 -1 color 1 1 1 }\n"
                                       "  DirectionalLight { direction 0 0 -1 color 0.5 0 0 } }\n"
                                       "Background { color 0 0 0 ambientLight 0.1 0.1 0.1 }\n" + kOneMaterial +
                                       "Group { numObjects 4 MaterialIndex 0\n"
                                       "  Plane { normal 0 1 0 offset -1 }\n"
                                       "  Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 }\n"
                                       "  Transform { Translate 1 2 3 Scale 1 2 1 XRotate 30 Rotate { 1 1 0 45 }\n"
                                       "    UniformScale 0.5 Matrix { 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 }\n"
                                       "    Sphere { center 0 0 0 radius 1 } }\n"
                                       "  Transform { Group { numObjects 0 } } }\n",
                                   "scene.txt");
    EXPECT_EQ(scene.lights.size(), 2u);
    EXPECT_NEAR(scene.lights[0].towardLight.x, 1 / std::sqrt(3.0), 1e-15);
    EXPECT_EQ(scene.otherObjects.size(), 3u);  // the plane and two transforms
    EXPECT_EQ(scene.triangles.size(), 1u);
    EXPECT_TRUE(scene.backFacesPossible);
    EXPECT_EQ(scene.camera->getTMin(), 0.0f);
}

TEST(SceneParserAssignment2, Errors) {
    EXPECT_EQ(errorOf("PerspectiveCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 angle 180 }"),
              "scene.txt:1:67: error: camera angle must be between 0 and 180 degrees (exclusive)");
    EXPECT_EQ(errorOf("Lights { numLights 2 DirectionalLight { direction 0 0 -1 color 1 1 1 } }"),
              "scene.txt:1:72: error: numLights is 2 but 1 lights are given");
    EXPECT_EQ(errorOf("Lights { numLights 1 DirectionalLight { direction 0 0 0 color 1 1 1 } }"),
              "scene.txt:1:41: error: light direction must not be zero");
    EXPECT_EQ(errorOf(std::string(kOneMaterial) + "Group { numObjects 1 MaterialIndex 0\n"
                                                  "  Transform { Scale 1 0 1 Sphere { center 0 0 0 radius 1 } } }"),
              "scene.txt:3:3: error: the transform's matrix is singular");
    EXPECT_EQ(errorOf(std::string(kOneMaterial) + "Group { numObjects 1 MaterialIndex 0\n  Transform { Scale 1 1 1 } }"),
              "scene.txt:3:27: error: expected a transformation or an object ('Sphere', 'Plane', 'Triangle', "
              "'TriangleMesh', 'Cylinder', 'Cone', 'Group', 'Transform'), found '}'");
    EXPECT_EQ(errorOf(std::string(kOneMaterial) + "Group { numObjects 1 MaterialIndex 0\n  Plane { normal 0 0 0 offset 1 } }"),
              "scene.txt:3:11: error: plane normal must not be zero");
    EXPECT_EQ(errorOf(std::string(kOneMaterial) + "Group { numObjects 1\n  Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 } }"),
              "scene.txt:3:3: error: a 'Triangle' before any 'MaterialIndex'");
    EXPECT_EQ(errorOf(std::string(kOneMaterial) + "Group { numObjects 1 MaterialIndex 0\n  TriangleMesh { obj_file no_such_mesh.obj } }"),
              "scene.txt:3:27: error: cannot open mesh 'no_such_mesh.obj': No such file or directory");
    EXPECT_EQ(errorOf(std::string(kOneMaterial) + "Group { numObjects 1 MaterialIndex 0\n"
                                                  "  Transform { Rotate { 0 0 0 30 } Sphere { center 0 0 0 radius 1 } } }"),
              "scene.txt:3:24: error: rotation axis must not be zero");
}

}  // namespace
}  // namespace rt

namespace rt {
namespace {

TEST(SceneParserAssignment3, PhongMaterialKeysInAnyOrderWithDefaults) {
    const Scene scene = parseScene(camera() +
                                       "Materials { numMaterials 3\n"
                                       "  PhongMaterial { exponent 20 specularColor 0.5 0.5 0.5 diffuseColor 1 0 0 }\n"
                                       "  PhongMaterial { specularColor 1 1 1 }\n"
                                       "  Material { } }\nGroup { numObjects 0 }\n",
                                   "scene.txt");
    EXPECT_EQ(scene.materials[0]->exponent(), 20.0);
    EXPECT_EQ(scene.materials[0]->specular().bytes, (std::array<uint8_t, 3>{127, 127, 127}));
    EXPECT_EQ(scene.materials[1]->diffuse().bytes, (std::array<uint8_t, 3>{255, 255, 255}));
    EXPECT_EQ(scene.materials[1]->exponent(), 1.0);
    EXPECT_FALSE(scene.materials[2]->hasSpecular());
    EXPECT_EQ(errorOf("Materials { numMaterials 1 PhongMaterial { exponent 2 exponent 3 } }"),
              "scene.txt:1:55: error: a second 'exponent' in 'PhongMaterial'");
    EXPECT_EQ(errorOf("Materials { numMaterials 1 PhongMaterial { exponent -1 } }"),
              "scene.txt:1:53: error: exponent must be from 0 to 1000000, found '-1'");
    EXPECT_EQ(errorOf("Materials { numMaterials 1 PhongMaterial { reflectiveColor 1 1 1 } }"),
              "scene.txt:1:44: error: expected 'diffuseColor', 'specularColor', 'exponent' or '}', found "
              "'reflectiveColor'");
}

}  // namespace
}  // namespace rt
