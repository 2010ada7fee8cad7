#include "raytracer/scene_parser.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <optional>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/tokenizer.h"

namespace rt {

namespace {

// The grammar, one member function per rule:
//   scene       := ( camera | background | materials | group )*      each at most once
//   camera      := "OrthographicCamera" "{" "center" vec3 "direction" vec3 "up" vec3
//                  "size" number "}"
//   background  := "Background" "{" ( "color" vec3 | "ambientLight" vec3 )* "}"
//                  each key at most once, in any order (the course's defaults: grey, black)
//   materials   := "Materials" "{" "numMaterials" count material* "}"
//   material    := ( "PhongMaterial" | "Material" ) "{" [ "diffuseColor" vec3 ] "}"
//   group       := "Group" "{" "numObjects" count ( materialIndex | sphere | group )* "}"
//   materialIndex := "MaterialIndex" count
//   sphere      := "Sphere" "{" "center" vec3 "radius" number "}"
class SceneParser {
public:
    SceneParser(std::string_view text, const std::string& fileName) : m_tokens(text, fileName) {}

    Scene parseScene();

private:
    void parseCamera();
    void parseBackground();
    void parseMaterials();
    void parseMaterial();
    Group& parseGroup(int depth);
    void parseMaterialIndex();
    Sphere& parseSphere();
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
    bool m_sawMaterials = false;
};

Scene SceneParser::parseScene() {
    while (m_tokens.peek().kind != Token::Kind::End) {
        const Token& t = m_tokens.peek();
        if (t.kind != Token::Kind::Word)
            fail(t, "expected 'OrthographicCamera', 'Background', 'Materials' or 'Group', found " +
                        describe(t));
        if (t.text == "OrthographicCamera") {
            if (m_scene.camera) fail(t, "a second 'OrthographicCamera': a scene has one camera");
            parseCamera();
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
            fail(t, "expected 'OrthographicCamera', 'Background', 'Materials' or 'Group', found " +
                        describe(t));
        }
    }
    const Token end = m_tokens.peek();
    if (!m_scene.camera) fail(end, "the scene has no 'OrthographicCamera'");
    if (!m_scene.root) fail(end, "the scene has no 'Group'");
    return std::move(m_scene);
}

void SceneParser::parseCamera() {
    const Token keyword = m_tokens.next();
    expectOpen(keyword);
    const Token centerKw = expectKeyword("center");
    const SceneVec3 center = parseVec3(centerKw);
    const Token directionKw = expectKeyword("direction");
    const SceneVec3 direction = parseVec3(directionKw);
    const Token upKw = expectKeyword("up");
    const SceneVec3 up = parseVec3(upKw);
    const Token sizeKw = expectKeyword("size");
    const Token sizeToken = m_tokens.peek();
    const SceneNumber size = parseNumber(sizeKw);
    if (!(size.value > 0)) fail(sizeToken, "camera size must be positive, found " + describe(sizeToken));
    try {
        m_scene.camera = std::make_unique<OrthographicCamera>(center, direction, up, size);
    } catch (const InvalidCamera& e) {
        const Token& at = e.field() == InvalidCamera::Field::Direction ? directionKw
                          : e.field() == InvalidCamera::Field::Up      ? upKw
                          : e.field() == InvalidCamera::Field::Size    ? sizeKw
                                                                        : centerKw;
        fail(at, e.what());
    }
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
    Color diffuse(glm::vec3(1.0f));  // white unless given
    const Token& t = m_tokens.peek();
    if (t.kind == Token::Kind::Word && t.text == "diffuseColor") {
        const Token kw = m_tokens.next();
        diffuse = Color(parseVec3(kw, false));
    }
    expectClose(keyword);
    m_scene.materials.push_back(std::make_unique<Material>(diffuse));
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
    for (;;) {
        const Token& t = m_tokens.peek();
        if (t.kind != Token::Kind::Word) break;
        if (t.text == "MaterialIndex") {
            parseMaterialIndex();
            continue;
        }
        if (t.text != "Sphere" && t.text != "Group")
            fail(t, "expected 'Sphere', 'Group', 'MaterialIndex' or '}', found " + describe(t));
        if (filled == count)
            fail(t, "more objects than numObjects " + std::to_string(count));
        Object3D* object = t.text == "Sphere" ? static_cast<Object3D*>(&parseSphere())
                                              : static_cast<Object3D*>(&parseGroup(depth + 1));
        group.addObject(filled++, object);
    }
    if (filled != count)
        fail(m_tokens.peek(), "numObjects is " + std::to_string(count) + " but " +
                                  std::to_string(filled) + " objects are given");
    expectClose(keyword);
    return group;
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
    const Token keyword = m_tokens.next();
    if (!m_currentMaterial) fail(keyword, "a 'Sphere' before any 'MaterialIndex'");
    expectOpen(keyword);
    const Token centerKw = expectKeyword("center");
    const SceneVec3 center = parseVec3(centerKw);
    const Token radiusKw = expectKeyword("radius");
    const Token radiusToken = m_tokens.peek();
    const SceneNumber radius = parseNumber(radiusKw);
    if (!(radius.value > 0)) fail(radiusToken, "sphere radius must be positive, found " + describe(radiusToken));
    expectClose(keyword);
    return m_scene.spheres.emplace_back(center, radius, m_currentMaterial);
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

Scene loadScene(const std::string& path) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused below).
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw InputError("cannot open scene '" + path + "': " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        const bool isDir = S_ISDIR(st.st_mode);
        ::close(fd);
        throw InputError("cannot read scene '" + path + "': " +
                         (isDir ? "it is a directory" : "not a regular file"));
    }
    // A scene is text: a million spheres take under 100 MB. Anything near the size of memory
    // is refused before a byte is read.
    constexpr long long kMaxSceneBytes = 4LL << 30;
    if (st.st_size > kMaxSceneBytes) {
        ::close(fd);
        throw InputError("cannot read scene '" + path + "': it is " +
                         std::to_string(st.st_size >> 20) + " MiB, and scenes are limited to " +
                         std::to_string(kMaxSceneBytes >> 20) + " MiB");
    }
    std::string text;
    text.resize(static_cast<size_t>(st.st_size));
    size_t got = 0;
    while (got < text.size()) {
        const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int err = errno;
            ::close(fd);
            throw InputError("cannot read scene '" + path + "': " + std::strerror(err));
        }
        if (n == 0) break;
        got += static_cast<size_t>(n);
    }
    ::close(fd);
    text.resize(got);
    return parseScene(text, path);
}

}  // namespace rt
