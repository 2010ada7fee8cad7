#include "raytracer/scene_parser.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <optional>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/cone.h"
#include "raytracer/correctly_rounded.h"
#include "raytracer/cylinder.h"
#include "raytracer/diagnostics.h"
#include "raytracer/matrix.h"
#include "raytracer/obj_reader.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/perspective_camera.h"
#include "raytracer/plain_sphere_block.h"
#include "raytracer/plane.h"
#include "raytracer/sphere_run.h"
#include "raytracer/text_file.h"
#include "raytracer/tokenizer.h"
#include "raytracer/transform.h"

namespace rt {

namespace {

bool parseObjectKeyword(std::string_view k) {
    return k == "Sphere" || k == "Group" || k == "Plane" || k == "Triangle" || k == "TriangleMesh" ||
           k == "Transform" || k == "Cylinder" || k == "Cone";
}

// The grammar, one member function per rule:
//   scene       := ( camera | background | lights | materials | fog | group )*   each at most once
//   camera      := "OrthographicCamera" "{" "center" vec3 "direction" vec3 "up" vec3
//                  "size" number "}"
//                | "PerspectiveCamera" "{" "center" vec3 "direction" vec3 "up" vec3
//                  "angle" number "}"                                       (degrees)
//   background  := "Background" "{" ( "color" vec3 | "ambientLight" vec3 )* "}"
//                  each key at most once, in any order (the course's defaults: grey, black)
//   lights      := "Lights" "{" "numLights" count light* "}"
//   light       := "DirectionalLight" "{" "direction" vec3 "color" vec3 "}"
//   materials   := "Materials" "{" "numMaterials" count material* "}"
//   material    := ( "PhongMaterial" | "Material" ) "{" ( "diffuseColor" vec3
//                  | "specularColor" vec3 | "exponent" number )* "}"     each at most once
//   group       := "Group" "{" "numObjects" count ( materialIndex | object )* "}"
//   object      := sphere | plane | triangle | triangleMesh | cylinder | cone | group | transform
//   materialIndex := "MaterialIndex" count
//   sphere      := "Sphere" "{" "center" vec3 "radius" number "}"
//   plane       := "Plane" "{" "normal" vec3 "offset" number "}"
//   triangle    := "Triangle" "{" "vertex0" vec3 "vertex1" vec3 "vertex2" vec3 "}"
//   triangleMesh := "TriangleMesh" "{" "obj_file" name "}"
//   cylinder    := "Cylinder" "{" "base" vec3 "top" vec3 "radius" number "}"
//   cone        := "Cone" "{" "base" vec3 "apex" vec3 "radius" number "}"
//   fog         := "Fog" "{" "color" vec3 "near" number "far" number "}"
//   transform   := "Transform" "{" ( "Scale" vec3 | "UniformScale" number | "Translate" vec3
//                  | "XRotate" number | "YRotate" number | "ZRotate" number
//                  | "Rotate" "{" vec3 number "}" | "Matrix" "{" number^16 "}" )* object "}"
class SceneParser {
public:
    SceneParser(std::string_view text, const std::string& fileName) : m_tokens(text, fileName) {}

    Scene parseScene();

private:
    void parseCamera();
    void parseBackground();
    void parseLights();
    void parseMaterials();
    void parseMaterial();
    Group& parseGroup(int depth);
    // A long run of plain Sphere blocks and MaterialIndex lines at the current token, read in
    // parts on threads of their own (sphere_run.h); stops before anything else.
    void parseSphereRun(Group& group, int& filled, int count);
    // One object of a group or a transform, named by the current token; nullptr if that is no
    // object keyword.
    Object3D* parseObject(int depth);
    void parseMaterialIndex();
    Sphere& parseSphere();
    Object3D& parsePlane();
    Object3D& parseTriangle();
    Group& parseTriangleMesh();
    Object3D& parseTransform(int depth);
    Object3D& parseCappedQuadric();  // Cylinder, Cone
    void parseFog();
    // The material of the next primitive: fails at keyword if no MaterialIndex came before.
    const Material* currentMaterial(const Token& keyword) const;
    // geometry: a coordinate, radius or size, limited to kMinGeometryMagnitude to
    // kMaxGeometryMagnitude (colours may be any finite number: they are only clamped).
    SceneVec3 parseVec3(const Token& after, bool geometry = true);
    SceneNumber parseNumber(const Token& after, bool geometry = true);
    int parseCount(const Token& after);

    Token expectKeyword(std::string_view keyword);
    void expectOpen(const Token& after);
    void expectClose(const Token& opener);
    [[noreturn]] void fail(const Token& at, const std::string& message) const {
        throw ParseError(m_tokens.locOf(at), message);
    }

    Tokenizer m_tokens;
    Scene m_scene;
    const Material* m_currentMaterial = nullptr;
    bool m_sawBackground = false;
    bool m_sawLights = false;
    bool m_sawFog = false;
    bool m_sawMaterials = false;
};

// Objects left in a group from which a run of spheres is read in parts (parseSphereRun).
constexpr int kLongRun = 4096;

constexpr const char* kTopLevel =
    "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found ";
constexpr const char* kObjects = "'Sphere', 'Plane', 'Triangle', 'TriangleMesh', 'Cylinder', 'Cone', 'Group', 'Transform'";


Scene SceneParser::parseScene() {
    while (m_tokens.peek().kind != Token::Kind::End) {
        const Token& t = m_tokens.peek();
        if (t.kind != Token::Kind::Word) fail(t, kTopLevel + describe(t));
        if (t.text == "OrthographicCamera" || t.text == "PerspectiveCamera") {
            if (m_scene.camera) fail(t, "a second camera '" + std::string(t.text) + "': a scene has one camera");
            parseCamera();
        } else if (t.text == "Fog") {
            if (m_sawFog) fail(t, "a second 'Fog' block");
            parseFog();
        } else if (t.text == "Lights") {
            if (m_sawLights) fail(t, "a second 'Lights' block");
            parseLights();
        } else if (t.text == "Background") {
            if (m_sawBackground) fail(t, "a second 'Background'");
            parseBackground();
        } else if (t.text == "Materials") {
            if (m_sawMaterials) fail(t, "a second 'Materials' block");
            parseMaterials();
        } else if (t.text == "Group") {
            if (m_scene.root) fail(t, "a second top-level 'Group': a scene has one");
            m_scene.root = &parseGroup(1);
        } else {
            fail(t, kTopLevel + describe(t));
        }
    }
    const Token end = m_tokens.peek();
    if (!m_scene.camera) fail(end, "the scene has no camera ('OrthographicCamera' or 'PerspectiveCamera')");
    if (!m_scene.root) fail(end, "the scene has no 'Group'");
    return std::move(m_scene);
}

void SceneParser::parseCamera() {
    const Token keyword = m_tokens.next();
    const bool perspective = keyword.text == "PerspectiveCamera";
    expectOpen(keyword);
    const Token centerKw = expectKeyword("center");
    const SceneVec3 center = parseVec3(centerKw);
    const Token directionKw = expectKeyword("direction");
    const SceneVec3 direction = parseVec3(directionKw);
    const Token upKw = expectKeyword("up");
    const SceneVec3 up = parseVec3(upKw);
    const Token lastKw = expectKeyword(perspective ? "angle" : "size");
    const Token lastToken = m_tokens.peek();
    const SceneNumber last = parseNumber(lastKw);
    if (!perspective && !(last.value > 0))
        fail(lastToken, "camera size must be positive, found " + describe(lastToken));
    try {
        if (perspective) {
            m_scene.camera = std::make_unique<PerspectiveCamera>(center, direction, up, last);
            m_scene.backFacesPossible = true;  // tmin 0: from inside, a sphere's far side
        } else {
            m_scene.camera = std::make_unique<OrthographicCamera>(center, direction, up, last);
        }
    } catch (const InvalidCamera& e) {
        const Token& at = e.field() == InvalidCamera::Field::Direction ? directionKw
                          : e.field() == InvalidCamera::Field::Up      ? upKw
                          : e.field() == InvalidCamera::Field::Size    ? lastKw
                          : e.field() == InvalidCamera::Field::Angle   ? lastToken
                                                                        : centerKw;
        fail(at, e.what());
    }
    expectClose(keyword);
}

void SceneParser::parseLights() {
    const Token keyword = m_tokens.next();
    m_sawLights = true;
    expectOpen(keyword);
    const Token countKw = expectKeyword("numLights");
    const int count = parseCount(countKw);
    while (m_tokens.peek().kind == Token::Kind::Word) {
        const Token light = m_tokens.next();
        if (light.text != "DirectionalLight") fail(light, "expected 'DirectionalLight' or '}', found " + describe(light));
        if (static_cast<int>(m_scene.lights.size()) == count)
            fail(light, "more lights than numLights " + std::to_string(count));
        expectOpen(light);
        const Token directionKw = expectKeyword("direction");
        const SceneVec3 direction = parseVec3(directionKw);
        const Token colorKw = expectKeyword("color");
        const SceneVec3 color = parseVec3(colorKw, false);
        try {
            m_scene.lights.push_back(makeDirectionalLight(direction, color));
        } catch (const std::invalid_argument& e) {
            fail(directionKw, e.what());
        }
        expectClose(light);
    }
    if (static_cast<int>(m_scene.lights.size()) != count)
        fail(m_tokens.peek(), "numLights is " + std::to_string(count) + " but " +
                                  std::to_string(m_scene.lights.size()) + " lights are given");
    expectClose(keyword);
}

void SceneParser::parseBackground() {
    const Token keyword = m_tokens.next();
    m_sawBackground = true;
    expectOpen(keyword);
    // The course's parser reads keys until '}', each optional, in any order. We are stricter
    // in one way: a key given twice is an error (the course keeps the last), since a scene
    // that says two things about its background is more likely a mistake than a choice.
    bool sawColor = false, sawAmbient = false;
    while (m_tokens.peek().kind == Token::Kind::Word) {
        const Token key = m_tokens.next();
        if (key.text == "color") {
            if (sawColor) fail(key, "a second 'color' in 'Background'");
            sawColor = true;
            m_scene.background = Color(parseVec3(key, false));
        } else if (key.text == "ambientLight") {
            if (sawAmbient) fail(key, "a second 'ambientLight' in 'Background'");
            sawAmbient = true;
            m_scene.ambientLight = Color(parseVec3(key, false));
        } else {
            fail(key, "expected 'color', 'ambientLight' or '}', found " + describe(key));
        }
    }
    expectClose(keyword);
}

void SceneParser::parseMaterials() {
    const Token keyword = m_tokens.next();
    m_sawMaterials = true;
    expectOpen(keyword);
    const Token countKw = expectKeyword("numMaterials");
    const int count = parseCount(countKw);
    while (m_tokens.peek().kind == Token::Kind::Word) {
        const Token& t = m_tokens.peek();
        // The course's scene files write PhongMaterial; its assignment-1 and -2 parsers read
        // Material. Both mean the same.
        if (t.text != "PhongMaterial" && t.text != "Material")
            fail(t, "expected 'PhongMaterial', 'Material' or '}', found " + describe(t));
        if (static_cast<int>(m_scene.materials.size()) == count)
            fail(t, "more materials than numMaterials " + std::to_string(count));
        parseMaterial();
    }
    if (static_cast<int>(m_scene.materials.size()) != count)
        fail(m_tokens.peek(), "numMaterials is " + std::to_string(count) + " but " +
                                  std::to_string(m_scene.materials.size()) +
                                  " materials are given");
    expectClose(keyword);
}

void SceneParser::parseMaterial() {
    const Token keyword = m_tokens.next();
    expectOpen(keyword);
    // Keys optional, in any order, each at most once (the course reads them until '}').
    Color diffuse(glm::vec3(1.0f));  // white unless given
    Color specular;                  // black
    double exponent = 1.0;
    bool sawDiffuse = false, sawSpecular = false, sawExponent = false;
    while (m_tokens.peek().kind == Token::Kind::Word) {
        const Token key = m_tokens.next();
        auto once = [&](bool& seen) {
            if (seen) fail(key, "a second '" + std::string(key.text) + "' in '" + std::string(keyword.text) + "'");
            seen = true;
        };
        if (key.text == "diffuseColor") {
            once(sawDiffuse);
            diffuse = Color(parseVec3(key, false));
        } else if (key.text == "specularColor") {
            once(sawSpecular);
            specular = Color(parseVec3(key, false));
        } else if (key.text == "exponent") {
            once(sawExponent);
            const Token value = m_tokens.peek();
            const SceneNumber e = parseNumber(key, false);
            if (!(e.value >= 0) || e.value > 1e6)
                fail(value, "exponent must be from 0 to 1000000, found " + describe(value));
            exponent = e.value;
        } else {
            fail(key, "expected 'diffuseColor', 'specularColor', 'exponent' or '}', found " + describe(key));
        }
    }
    expectClose(keyword);
    m_scene.materials.push_back(std::make_unique<Material>(diffuse, specular, exponent));
}

Group& SceneParser::parseGroup(int depth) {
    const Token keyword = m_tokens.next();
    if (depth > kMaxGroupNesting)
        fail(keyword, "groups nested more than " + std::to_string(kMaxGroupNesting) + " deep");
    expectOpen(keyword);
    const Token countKw = expectKeyword("numObjects");
    const int count = parseCount(countKw);
    Group& group = m_scene.groups.emplace_back(count);
    int filled = 0;
    bool readRun = false;
    for (;;) {
        const Token& t = m_tokens.peek();
        if (t.kind != Token::Kind::Word) break;
        if (!readRun && count - filled >= kLongRun && (t.text == "Sphere" || t.text == "MaterialIndex")) {
            readRun = true;  // once a group: if the run stops early, the rules read the rest
            parseSphereRun(group, filled, count);
            continue;
        }
        if (t.text == "MaterialIndex") {
            parseMaterialIndex();
            continue;
        }
        const Token objectKw = t;
        if (filled == count && parseObjectKeyword(objectKw.text))
            fail(objectKw, "more objects than numObjects " + std::to_string(count));
        Object3D* object = parseObject(depth);
        if (!object) fail(objectKw, std::string("expected ") + kObjects + ", 'MaterialIndex' or '}', found " + describe(objectKw));
        group.addObject(filled++, object);
    }
    if (filled != count)
        fail(m_tokens.peek(), "numObjects is " + std::to_string(count) + " but " +
                                  std::to_string(filled) + " objects are given");
    expectClose(keyword);
    return group;
}

Object3D* SceneParser::parseObject(int depth) {
    const std::string_view k = m_tokens.peek().text;
    if (k == "Sphere") return &parseSphere();
    if (k == "Group") return &parseGroup(depth + 1);
    if (k == "Plane") return &parsePlane();
    if (k == "Triangle") return &parseTriangle();
    if (k == "TriangleMesh") return &parseTriangleMesh();
    if (k == "Transform") return &parseTransform(depth);
    if (k == "Cylinder" || k == "Cone") return &parseCappedQuadric();
    return nullptr;
}

void SceneParser::parseSphereRun(Group& group, int& filled, int count) {
    const std::string_view text = m_tokens.text();
    const SphereRunParts parts = readSphereRunInParts(text, m_tokens.offsetOf(m_tokens.peek()), m_scene.materials.size());
    auto material = [&](int32_t index) {
        return index < 0 ? m_currentMaterial : m_scene.materials[static_cast<size_t>(index)].get();
    };
    // Part by part, as the rules would read them: a part counts only if the one before ended
    // exactly where it starts. The first item the rules must see (a sphere with no material
    // or one too many, or whatever stopped a part) is where they take over.
    size_t resumeAt = parts.starts[0];
    for (const SphereRun& run : parts.runs) {
        for (const SphereRun::Item& item : run.spheres) {
            const Material* m = material(item.material);
            if (!m || filled == count) {
                m_currentMaterial = m;
                m_tokens.resumeAt(item.offset);
                return;
            }
            group.addObject(filled++, &m_scene.spheres.emplace_back(item.center, item.radius, m, Sphere::ShortestDecimals{}));
        }
        m_currentMaterial = material(run.material);
        resumeAt = run.stop;
        if (!run.reachedUntil) break;
    }
    m_tokens.resumeAt(resumeAt);
}

const Material* SceneParser::currentMaterial(const Token& keyword) const {
    if (!m_currentMaterial) fail(keyword, "a '" + std::string(keyword.text) + "' before any 'MaterialIndex'");
    return m_currentMaterial;
}

Object3D& SceneParser::parsePlane() {
    const Token keyword = m_tokens.next();
    const Material* material = currentMaterial(keyword);
    expectOpen(keyword);
    const Token normalKw = expectKeyword("normal");
    const SceneVec3 normal = parseVec3(normalKw);
    const Token offsetKw = expectKeyword("offset");
    const SceneNumber offset = parseNumber(offsetKw);
    expectClose(keyword);
    try {
        m_scene.otherObjects.push_back(std::make_unique<Plane>(normal, offset, material));
    } catch (const std::invalid_argument& e) {
        fail(normalKw, e.what());
    }
    m_scene.backFacesPossible = true;
    return *m_scene.otherObjects.back();
}

Object3D& SceneParser::parseTriangle() {
    const Token keyword = m_tokens.next();
    const Material* material = currentMaterial(keyword);
    expectOpen(keyword);
    const SceneVec3 a = parseVec3(expectKeyword("vertex0"));
    const SceneVec3 b = parseVec3(expectKeyword("vertex1"));
    const SceneVec3 c = parseVec3(expectKeyword("vertex2"));
    expectClose(keyword);
    m_scene.backFacesPossible = true;
    return m_scene.triangles.emplace_back(a, b, c, material);
}

Group& SceneParser::parseTriangleMesh() {
    const Token keyword = m_tokens.next();
    const Material* material = currentMaterial(keyword);
    expectOpen(keyword);
    expectKeyword("obj_file");
    const Token nameToken = m_tokens.next();
    if (nameToken.kind != Token::Kind::Word) fail(nameToken, "expected a file name after 'obj_file', found " + describe(nameToken));
    const std::string name(nameToken.text);
    // The course opens it from the working directory; a scene kept beside its meshes works
    // from anywhere: the scene's own directory first, then the working directory.
    std::string path = name;
    if (name[0] != '/') {
        const size_t slash = m_tokens.fileName().rfind('/');
        const std::string besideScene = slash == std::string::npos ? name : m_tokens.fileName().substr(0, slash + 1) + name;
        struct stat st {};
        path = ::stat(besideScene.c_str(), &st) == 0 ? besideScene : name;
    }
    ObjMesh mesh;
    try {
        mesh = loadObj(path);
    } catch (const InputError& e) {
        fail(nameToken, e.what());
    }
    expectClose(keyword);
    Group& group = m_scene.groups.emplace_back(static_cast<int>(mesh.faces.size()));
    int index = 0;
    for (const auto& f : mesh.faces)
        group.addObject(index++, &m_scene.triangles.emplace_back(mesh.vertices[f[0]], mesh.vertices[f[1]],
                                                                 mesh.vertices[f[2]], material));
    m_scene.backFacesPossible = true;
    return group;
}

Object3D& SceneParser::parseCappedQuadric() {
    const Token keyword = m_tokens.next();
    const bool cylinder = keyword.text == "Cylinder";
    const Material* material = currentMaterial(keyword);
    expectOpen(keyword);
    const Token baseKw = expectKeyword("base");
    const SceneVec3 base = parseVec3(baseKw);
    const Token endKw = expectKeyword(cylinder ? "top" : "apex");
    const SceneVec3 end = parseVec3(endKw);
    const Token radiusKw = expectKeyword("radius");
    const Token radiusToken = m_tokens.peek();
    const SceneNumber radius = parseNumber(radiusKw);
    if (!(radius.value > 0))
        fail(radiusToken, std::string(cylinder ? "cylinder" : "cone") + " radius must be positive, found " +
                              describe(radiusToken));
    expectClose(keyword);
    try {
        if (cylinder)
            m_scene.otherObjects.push_back(std::make_unique<Cylinder>(base, end, radius, material));
        else
            m_scene.otherObjects.push_back(std::make_unique<Cone>(base, end, radius, material));
    } catch (const std::invalid_argument& e) {
        fail(endKw, e.what());
    }
    m_scene.backFacesPossible = true;
    return *m_scene.otherObjects.back();
}

void SceneParser::parseFog() {
    const Token keyword = m_tokens.next();
    m_sawFog = true;
    expectOpen(keyword);
    const Token colorKw = expectKeyword("color");
    const SceneVec3 color = parseVec3(colorKw, false);
    const Token nearKw = expectKeyword("near");
    const SceneNumber nearValue = parseNumber(nearKw);
    const Token farKw = expectKeyword("far");
    const Token farToken = m_tokens.peek();
    const SceneNumber farValue = parseNumber(farKw);
    if (exact::toRational(nearValue) == exact::toRational(farValue))
        fail(farToken, "fog near must differ from far, both are " + describe(farToken));
    expectClose(keyword);
    m_scene.fog = Fog{Color(color), nearValue, farValue};
}

Object3D& SceneParser::parseTransform(int depth) {
    const Token keyword = m_tokens.next();
    if (depth + 1 > kMaxGroupNesting)
        fail(keyword, "groups nested more than " + std::to_string(kMaxGroupNesting) + " deep");
    expectOpen(keyword);
    // The course's order: each transform listed is multiplied on the right, so the last one
    // is applied to the object first; a Matrix is multiplied on the left (COURSE.md 2.2).
    ExactMatrix m = ExactMatrix::identity();
    auto rational = [](const SceneNumber& n) { return exact::toRational(n); };
    for (;;) {
        const Token t = m_tokens.peek();
        if (t.kind != Token::Kind::Word) fail(t, std::string("expected a transformation or an object (") + kObjects + "), found " + describe(t));
        if (t.text == "Scale") {
            const Token kw = m_tokens.next();
            const SceneVec3 v = parseVec3(kw);
            m = m * ExactMatrix::scale(rational(v.x), rational(v.y), rational(v.z));
        } else if (t.text == "UniformScale") {
            const Token kw = m_tokens.next();
            const exact::Rational f = rational(parseNumber(kw));
            m = m * ExactMatrix::scale(f, f, f);
        } else if (t.text == "Translate") {
            const Token kw = m_tokens.next();
            const SceneVec3 v = parseVec3(kw);
            m = m * ExactMatrix::translate(rational(v.x), rational(v.y), rational(v.z));
        } else if (t.text == "XRotate" || t.text == "YRotate" || t.text == "ZRotate") {
            const Token kw = m_tokens.next();
            const SineCosine sc = sineCosineOfDegrees(parseNumber(kw, false));
            m = m * (kw.text[0] == 'X'   ? ExactMatrix::rotateX(sc.sine, sc.cosine)
                     : kw.text[0] == 'Y' ? ExactMatrix::rotateY(sc.sine, sc.cosine)
                                         : ExactMatrix::rotateZ(sc.sine, sc.cosine));
        } else if (t.text == "Rotate") {
            const Token kw = m_tokens.next();
            expectOpen(kw);
            const Token axisToken = m_tokens.peek();
            const SceneVec3 axis = parseVec3(kw);
            const SceneNumber angle = parseNumber(kw, false);
            expectClose(kw);
            // The axis normalised (COURSE.md section 9, rule 5), rounded once.
            const exact::Rational ax = rational(axis.x), ay = rational(axis.y), az = rational(axis.z);
            const exact::Rational length2 = ax * ax + ay * ay + az * az;
            if (length2 == 0) fail(axisToken, "rotation axis must not be zero");
            const exact::Rational axisExact[3] = {ax, ay, az};
            const auto unit = exact::unitVector(axisExact);
            const SineCosine sc = sineCosineOfDegrees(angle);
            m = m * ExactMatrix::rotate(glm::dvec3(unit[0], unit[1], unit[2]), sc.sine, sc.cosine);
        } else if (t.text == "Matrix") {
            const Token kw = m_tokens.next();
            expectOpen(kw);
            ExactMatrix given;
            for (int row = 0; row < 4; ++row)
                for (int column = 0; column < 4; ++column) given.at(row, column) = rational(parseNumber(kw));
            expectClose(kw);
            m = given * m;
        } else {
            break;
        }
    }
    const Token objectKw = m_tokens.peek();
    Object3D* child = parseObject(depth);
    if (!child) fail(objectKw, std::string("expected a transformation or an object (") + kObjects + "), found " + describe(objectKw));
    expectClose(keyword);
    try {
        m_scene.otherObjects.push_back(std::make_unique<Transform>(m, child));
    } catch (const std::invalid_argument& e) {
        fail(keyword, e.what());
    }
    m_scene.backFacesPossible = true;
    return *m_scene.otherObjects.back();
}

void SceneParser::parseMaterialIndex() {
    const Token keyword = m_tokens.next();
    const Token indexToken = m_tokens.peek();
    const int index = parseCount(keyword);
    if (index >= static_cast<int>(m_scene.materials.size()))
        fail(indexToken, "material index " + std::to_string(index) + " is out of range: " +
                             (m_scene.materials.empty()
                                  ? std::string("no materials are defined before it")
                                  : "there are " + std::to_string(m_scene.materials.size()) +
                                        " materials (0 to " +
                                        std::to_string(m_scene.materials.size() - 1) + ")"));
    m_currentMaterial = m_scene.materials[static_cast<size_t>(index)].get();
}

Sphere& SceneParser::parseSphere() {
    if (m_currentMaterial) {
        if (const auto plain = readPlainSphereBlock(m_tokens.text(), m_tokens.offsetOf(m_tokens.peek()))) {
            m_tokens.resumeAt(plain->end);
            return m_scene.spheres.emplace_back(plain->centerValue(), plain->radius.value, m_currentMaterial,
                                                Sphere::ShortestDecimals{});
        }
    }
    const Token keyword = m_tokens.next();
    const Material* material = currentMaterial(keyword);
    expectOpen(keyword);
    const Token centerKw = expectKeyword("center");
    const SceneVec3 center = parseVec3(centerKw);
    const Token radiusKw = expectKeyword("radius");
    const Token radiusToken = m_tokens.peek();
    const SceneNumber radius = parseNumber(radiusKw);
    if (!(radius.value > 0)) fail(radiusToken, "sphere radius must be positive, found " + describe(radiusToken));
    expectClose(keyword);
    return m_scene.spheres.emplace_back(center, radius, material);
}

SceneVec3 SceneParser::parseVec3(const Token& after, bool geometry) {
    const SceneNumber x = parseNumber(after, geometry);
    const SceneNumber y = parseNumber(after, geometry);
    const SceneNumber z = parseNumber(after, geometry);
    return SceneVec3(x, y, z);
}

SceneNumber SceneParser::parseNumber(const Token& after, bool geometry) {
    const Token t = m_tokens.next();
    SceneNumber number;
    const NumberStatus status =
        t.kind == Token::Kind::Word ? parseSceneNumber(t.text, number) : NumberStatus::NotANumber;
    if (status == NumberStatus::NotANumber)
        fail(t, "expected a number after '" + std::string(after.text) + "', found " + describe(t));
    if (status == NumberStatus::OutOfRange)
        fail(t, "number " + describe(t) + " is out of range (beyond what a double holds)");
    if (status == NumberStatus::TooManyDigits)
        fail(t, "number " + describe(t) + " has more than " + std::to_string(kMaxSignificantDigits) +
                    " significant digits");
    if (geometry && !isGeometryMagnitude(number.value))
        fail(t, "number " + describe(t) +
                    " is out of range: geometry is limited to magnitudes from 1e-100 to 1e100 (or 0)");
    return number;
}

int SceneParser::parseCount(const Token& after) {
    const Token t = m_tokens.next();
    if (t.kind != Token::Kind::Word || t.text.empty())
        fail(t, "expected a count after '" + std::string(after.text) + "', found " + describe(t));
    long long value = 0;
    for (char c : t.text) {
        if (c < '0' || c > '9')
            fail(t, "expected a non-negative whole number after '" + std::string(after.text) +
                        "', found " + describe(t));
        value = value * 10 + (c - '0');
        if (value > 2'000'000'000)
            fail(t, "count " + describe(t) + " is too large (at most 2000000000)");
    }
    return static_cast<int>(value);
}

Token SceneParser::expectKeyword(std::string_view keyword) {
    const Token t = m_tokens.next();
    if (t.kind != Token::Kind::Word || t.text != keyword)
        fail(t, "expected '" + std::string(keyword) + "', found " + describe(t));
    return t;
}

void SceneParser::expectOpen(const Token& after) {
    const Token t = m_tokens.next();
    if (t.kind != Token::Kind::OpenBrace)
        fail(t, "expected '{' after '" + std::string(after.text) + "', found " + describe(t));
}

void SceneParser::expectClose(const Token& opener) {
    const Token t = m_tokens.next();
    if (t.kind != Token::Kind::CloseBrace)
        fail(t, "expected '}' to close '" + std::string(opener.text) + "' (line " +
                    std::to_string(m_tokens.locOf(opener).line) + "), found " + describe(t));
}

}  // namespace

Scene parseScene(std::string_view text, const std::string& fileName) {
    return SceneParser(text, fileName).parseScene();
}

Scene loadScene(const std::string& path) { return parseScene(readTextFile(path, "scene"), path); }

}  // namespace rt
