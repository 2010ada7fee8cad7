#include "raytracer/scene_parser.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <optional>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"
#include "raytracer/exact.h"
#include "raytracer/quadric_run.h"
#include "raytracer/scene_grammar.h"
#include "raytracer/sphere.h"
#include "raytracer/sphere_run.h"
#include "raytracer/text_file.h"
#include "raytracer/tokenizer.h"

namespace rt {

// The grammar of the scene's structure, one member function per rule (the rules of objects
// and cameras are in their own files, listed in scene_grammar.h's table):
//   scene       := ( camera | background | lights | materials | fog | group )*   each at most once
//   camera      := any camera rule (cameraRules())
//   background  := "Background" "{" ( "color" vec3 | "ambientLight" vec3 )* "}"
//                  each key at most once, in any order (the course's defaults: grey, black)
//   lights      := "Lights" "{" "numLights" count light* "}"
//   light       := "DirectionalLight" "{" "direction" vec3 "color" vec3 "}"
//   materials   := "Materials" "{" "numMaterials" count material* "}"
//   material    := ( "PhongMaterial" | "Material" ) "{" ( "diffuseColor" vec3
//                  | "specularColor" vec3 | "exponent" number )* "}"     each at most once
//   group       := "Group" "{" "numObjects" count ( materialIndex | object )* "}"
//   object      := any object rule (objectRules(), which include group)
//   materialIndex := "MaterialIndex" count
//   fog         := "Fog" "{" "color" vec3 "near" number "far" number "}"

namespace {

// 'A', 'B', ... joined with sep, the last with lastSep.
template <class Rules>
std::string keywordList(const Rules& rules, const char* sep, const char* lastSep) {
    std::string list;
    for (size_t i = 0; i < rules.size(); ++i) {
        if (i > 0) list += i + 1 == rules.size() ? lastSep : sep;
        list += '\'';
        list += rules[i]->keyword;
        list += '\'';
    }
    return list;
}

const std::string& topLevelExpected() {
    static const std::string text =
        "expected " + keywordList(cameraRules(), ", ", ", ") + ", 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found ";
    return text;
}

const std::string& cameraKeywords() {
    static const std::string text = keywordList(cameraRules(), ", ", " or ");
    return text;
}

// Objects left in a group from which a run of spheres is read in parts (parseSphereRun).
constexpr int kLongRun = 4096;

}  // namespace

const std::string& objectKeywordList() {
    static const std::string text = keywordList(objectRules(), ", ", ", ");
    return text;
}

const ObjectRule* findObjectRule(std::string_view keyword) {
    for (const ObjectRule* rule : objectRules())
        if (rule->keyword == keyword) return rule;
    return nullptr;
}

const CameraRule* findCameraRule(std::string_view keyword) {
    for (const CameraRule* rule : cameraRules())
        if (rule->keyword == keyword) return rule;
    return nullptr;
}

Scene SceneParser::parseScene() {
    while (m_tokens.peek().kind != Token::Kind::End) {
        const Token& t = m_tokens.peek();
        if (t.kind != Token::Kind::Word) fail(t, topLevelExpected() + describe(t));
        if (const CameraRule* camera = findCameraRule(t.text)) {
            if (m_scene.camera) fail(t, "a second camera '" + std::string(t.text) + "': a scene has one camera");
            camera->parse(*this);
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
            fail(t, topLevelExpected() + describe(t));
        }
    }
    const Token end = m_tokens.peek();
    if (!m_scene.camera) fail(end, "the scene has no camera (" + cameraKeywords() + ")");
    if (!m_scene.root) fail(end, "the scene has no 'Group'");
    return std::move(m_scene);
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
    SceneNumber exponent = 1.0;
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
            exponent = e;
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
    bool readRun = false, readQuadricRun = false;
    for (;;) {
        const Token& t = m_tokens.peek();
        if (t.kind != Token::Kind::Word) break;
        if (!readRun && count - filled >= kLongRun && (t.text == "Sphere" || t.text == "MaterialIndex")) {
            readRun = true;  // once a group: if the run stops early, the rules read the rest
            parseSphereRun(group, filled, count);
            continue;
        }
        if (!readQuadricRun && count - filled >= kLongRun && (t.text == "Cylinder" || t.text == "Cone")) {
            readQuadricRun = true;  // the same for cylinders and cones
            parseQuadricRun(group, filled, count);
            continue;
        }
        if (t.text == "MaterialIndex") {
            parseMaterialIndex();
            continue;
        }
        const Token objectKw = t;
        if (filled == count && findObjectRule(objectKw.text))
            fail(objectKw, "more objects than numObjects " + std::to_string(count));
        Object3D* object = parseObject(depth);
        if (!object) fail(objectKw, "expected " + objectKeywordList() + ", 'MaterialIndex' or '}', found " + describe(objectKw));
        group.addObject(filled++, object);
    }
    if (filled != count)
        fail(m_tokens.peek(), "numObjects is " + std::to_string(count) + " but " +
                                  std::to_string(filled) + " objects are given");
    expectClose(keyword);
    return group;
}

Object3D* SceneParser::parseObject(int depth) {
    const ObjectRule* rule = findObjectRule(m_tokens.peek().text);
    return rule ? &rule->parse(*this, depth) : nullptr;
}

void SceneParser::parseSphereRun(Group& group, int& filled, int count) {
    const std::string_view text = m_tokens.text();
    const RunMaterials materials{m_scene.materials, m_currentMaterial};
    SphereRunParts parts = readSphereRunInParts(text, m_tokens.offsetOf(m_tokens.peek()), materials);
    // Part by part, as the rules would read them: a part counts only if the one before ended
    // exactly where it starts. The first item the rules must see (a sphere with no material,
    // one too many, or whatever stopped a part) is where they take over.
    size_t resumeAt = parts.starts[0];
    for (size_t p = 0; p < parts.runs.size(); ++p) {
        SphereRun& run = parts.runs[p];
        const size_t room = static_cast<size_t>(count - filled);
        if (run.spheres.size() > room) {
            // More objects than numObjects (an error): the part again, up to the one too many.
            run = readSphereRun(text, parts.starts[p], p + 1 < parts.runs.size() ? parts.starts[p + 1] : std::string_view::npos,
                                {m_scene.materials, run.startMaterial}, room);
        }
        group.addObjects(filled, run.spheres);
        filled += static_cast<int>(run.spheres.size());
        m_scene.sphereRuns.push_back(std::move(run.spheres));
        m_currentMaterial = run.material;
        resumeAt = run.stop;
        if (!run.reachedUntil) break;
    }
    m_tokens.resumeAt(resumeAt);
}

// A run of cylinders and cones (parseQuadricRun), part by part, as the rules would read them: a
// part counts only if the one before ended exactly where it starts. The first item the rules
// must see (one with no material or one too many, or whatever stopped a part) is where they
// take over: returns its offset, with current the material in effect there. itemsOf(run) lists
// a part's items; add(item, material) adds one. (Sphere runs carry their materials themselves,
// parseSphereRun.)
template <typename Parts, typename ItemsOf, typename Add>
size_t SceneParser::takeRunParts(Parts& parts, const ItemsOf& itemsOf, int& filled, int count, const Add& add) {
    auto material = [&](int32_t index) {
        return index < 0 ? m_currentMaterial : m_scene.materials[static_cast<size_t>(index)].get();
    };
    size_t resumeAt = parts.starts[0];
    for (auto& run : parts.runs) {
        for (auto& item : itemsOf(run)) {
            const Material* m = material(item.material);
            if (!m || filled == count) {
                m_currentMaterial = m;
                return item.offset;
            }
            ++filled;
            add(item, m);
        }
        m_currentMaterial = material(run.material);
        resumeAt = run.stop;
        if (!run.reachedUntil) break;
    }
    return resumeAt;
}

void SceneParser::parseQuadricRun(Group& group, int& filled, int count) {
    QuadricRunParts parts = readQuadricRunInParts(m_tokens.text(), m_tokens.offsetOf(m_tokens.peek()), m_scene.materials.size());
    m_tokens.resumeAt(takeRunParts(
        parts, [](QuadricRun& run) -> auto& { return run.solids; }, filled, count,
        [&](QuadricRun::Item& item, const Material* m) {
            item.solid->setMaterial(m);
            group.addObject(filled - 1, m_scene.otherObjects.emplace_back(std::move(item.solid)).get());
        }));
    m_scene.backFacesPossible = true;
}

const Material* SceneParser::currentMaterial(const Token& keyword) const {
    if (!m_currentMaterial) fail(keyword, "a '" + std::string(keyword.text) + "' before any 'MaterialIndex'");
    return m_currentMaterial;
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

Scene parseScene(std::string_view text, const std::string& fileName) {
    return SceneParser(text, fileName).parseScene();
}

Scene loadScene(const std::string& path) {
    const MappedTextFile file(path, "scene");
    try {
        Scene scene = parseScene(file.text(), path);
        file.checkUnchanged();
        return scene;
    } catch (...) {
        file.checkUnchanged();  // an error in zeros where the file was cut: say that instead
        throw;
    }
}

}  // namespace rt
