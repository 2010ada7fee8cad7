// Reading the world-path scenes (embree_world_scene.h).
//
// Where no Transform appears, a Group's structure does not matter to a flat-shaded
// image (the current material persists across groups, in file order), so the text after
// the small sections is cut into chunks at token boundaries and read in parallel, as
// embree_scene.cpp does for spheres; a chunk's material is carried in by a prefix pass.
// With Transforms the scene is read serially by recursive descent, composing each
// Transform's matrix as our renderer does (each transform listed on the right, a
// Matrix on the left). An .obj file is read in parallel chunks of whole lines.

#include "embree_world_scene.h"

#include "embree_scene_text.h"

#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string_view>

namespace embree_world {

namespace {

using embree_baseline::Cursor;
using embree_baseline::fail;
using embree_baseline::MappedFile;
using embree_baseline::parseNumber;
using embree_baseline::tokenBoundaryFrom;

void readCamera(Cursor& c, WorldCamera& cam, CameraKind kind) {
    embree_baseline::CameraFrame frame;
    embree_baseline::readCamera(c, frame, kind == CameraKind::Perspective ? &cam.tanHalfAngle : nullptr);
    cam.kind = kind;
    cam.center = frame.center;
    cam.horizontal = frame.horizontal;
    cam.up = frame.up;
    cam.direction = frame.direction;
    cam.size = frame.size;
}

// The objects, in camera-relative coordinates.
Sphere readSphere(Cursor& c, Vec3 origin) {
    c.expect("{");
    Vec3 centre;
    double r = 1;
    for (std::string_view k = c.word(); k != "}"; k = c.word()) {
        if (k == "center") centre = c.vec3();
        else if (k == "radius") r = c.number();
        else fail("unknown Sphere key '" + std::string(k) + "'");
    }
    const Vec3 q = centre - origin;
    return {q.x, q.y, q.z, r};
}

CappedCone readCappedCone(Cursor& c, Vec3 origin, bool cylinder) {
    c.expect("{");
    Vec3 base, end;
    double r = 1;
    for (std::string_view k = c.word(); k != "}"; k = c.word()) {
        if (k == "base") base = c.vec3();
        else if (k == (cylinder ? "top" : "apex")) end = c.vec3();
        else if (k == "radius") r = c.number();
        else fail("unknown key '" + std::string(k) + "'");
    }
    const Vec3 axis = end - base;
    const double h = std::sqrt(dot(axis, axis));
    return {base - origin, axis * (1.0 / h), h, r, cylinder ? r : 0.0};
}

// .obj: `v x y z` and `f i j k` lines, read by chunks of whole lines in parallel.
struct ObjChunk {
    std::vector<double> v;
    std::vector<uint32_t> f;
};

void readObjLines(const char* p, const char* end, ObjChunk& out) {
    while (p < end) {
        const char* eol = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
        if (!eol) eol = end;
        Cursor c{p, eol};
        const std::string_view t = c.next();
        if (t == "v") {
            for (int k = 0; k < 3; ++k) out.v.push_back(parseNumber(c.word()));
        } else if (t == "f") {
            for (int k = 0; k < 3; ++k) {
                std::string_view w = c.word();
                const size_t slash = w.find('/');
                if (slash != std::string_view::npos) w = w.substr(0, slash);
                out.f.push_back(static_cast<uint32_t>(parseNumber(w)) - 1);
            }
        }
        p = eol + 1;
    }
}

Mesh readObj(const std::string& scenePath, std::string_view name, Vec3 origin) {
    std::string path(name);
    const size_t slash = scenePath.rfind('/');
    if (slash != std::string::npos) {
        const std::string beside = scenePath.substr(0, slash + 1) + path;
        if (::access(beside.c_str(), R_OK) == 0) path = beside;
    }
    MappedFile file(path);
    const size_t bytes = static_cast<size_t>(file.end() - file.begin());
    const size_t chunk = std::max<size_t>(1 << 20, bytes / 128);
    const size_t n = std::max<size_t>(1, (bytes + chunk - 1) / chunk);
    auto boundary = [&](size_t k) -> const char* {
        if (k == 0) return file.begin();
        if (k >= n) return file.end();
        const char* p = file.begin() + k * chunk;
        while (p < file.end() && p[-1] != '\n') ++p;  // the start of a line
        return p;
    };
    std::vector<ObjChunk> chunks(n);
    tbb::parallel_for(size_t(0), n, [&](size_t k) { readObjLines(boundary(k), boundary(k + 1), chunks[k]); });
    Mesh mesh;
    size_t nv = 0, nf = 0;
    for (const ObjChunk& ch : chunks) nv += ch.v.size(), nf += ch.f.size();
    mesh.vertices.resize(nv);
    mesh.indices.resize(nf);
    std::vector<size_t> vo(n + 1, 0), fo(n + 1, 0);
    for (size_t k = 0; k < n; ++k) vo[k + 1] = vo[k] + chunks[k].v.size(), fo[k + 1] = fo[k] + chunks[k].f.size();
    tbb::parallel_for(size_t(0), n, [&](size_t k) {
        const ObjChunk& ch = chunks[k];
        for (size_t i = 0; i < ch.v.size(); i += 3) {
            mesh.vertices[vo[k] + i] = ch.v[i] - origin.x;
            mesh.vertices[vo[k] + i + 1] = ch.v[i + 1] - origin.y;
            mesh.vertices[vo[k] + i + 2] = ch.v[i + 2] - origin.z;
        }
        std::copy(ch.f.begin(), ch.f.end(), mesh.indices.begin() + static_cast<long>(fo[k]));
    });
    for (uint32_t i : mesh.indices)
        if (size_t(i) * 3 >= nv) fail("'" + path + "': a face names a vertex out of range");
    return mesh;
}

// Flat chunks (no Transform): every object keyword is read where it is met.
constexpr uint32_t kInherited = std::numeric_limits<uint32_t>::max();

struct FlatChunk {
    std::vector<Sphere> spheres;
    std::vector<uint32_t> sphereMaterial;
    std::vector<CappedCone> cones;
    std::vector<uint32_t> coneMaterial;
    std::vector<std::pair<std::string_view, uint32_t>> meshes;  // obj name, material
    uint32_t lastMaterial = kInherited;
};

void readFlatChunk(const char* from, const char* to, const char* end, Vec3 origin, FlatChunk& out) {
    Cursor c{from, end};
    uint32_t material = kInherited;
    for (;;) {
        const std::string_view t = c.next();
        if (t.empty() || t.data() >= to) break;
        if (t == "Sphere") {
            out.spheres.push_back(readSphere(c, origin));
            out.sphereMaterial.push_back(material);
        } else if (t == "Cylinder" || t == "Cone") {
            out.cones.push_back(readCappedCone(c, origin, t == "Cylinder"));
            out.coneMaterial.push_back(material);
        } else if (t == "TriangleMesh") {
            c.expect("{");
            c.expect("obj_file");
            out.meshes.emplace_back(c.word(), material);
            c.expect("}");
        } else if (t == "MaterialIndex") {
            material = static_cast<uint32_t>(c.number());
            out.lastMaterial = material;
        } else if (t == "Triangle" || t == "Plane") {
            fail("the world path reads no '" + std::string(t) + "'");
        }
    }
}

void readFlat(const std::string& path, const char* from, const char* end, WorldScene& scene) {
    const size_t bytes = static_cast<size_t>(end - from);
    const size_t chunk = std::max<size_t>(1 << 20, bytes / 128);
    const size_t n = std::max<size_t>(1, (bytes + chunk - 1) / chunk);
    auto boundary = [&](size_t k) -> const char* {
        if (k == 0) return from;
        if (k >= n) return end;
        return tokenBoundaryFrom(from + k * chunk, end);
    };
    std::vector<FlatChunk> chunks(n);
    const Vec3 origin = scene.camera.center;
    tbb::parallel_for(size_t(0), n, [&](size_t k) { readFlatChunk(boundary(k), boundary(k + 1), end, origin, chunks[k]); });
    uint32_t current = 0;
    for (FlatChunk& ch : chunks) {
        auto resolve = [&](uint32_t m) { return m == kInherited ? current : m; };
        for (size_t i = 0; i < ch.spheres.size(); ++i) {
            scene.spheres.push_back(ch.spheres[i]);
            scene.sphereMaterial.push_back(resolve(ch.sphereMaterial[i]));
        }
        for (size_t i = 0; i < ch.cones.size(); ++i) {
            scene.cones.push_back(ch.cones[i]);
            scene.coneMaterial.push_back(resolve(ch.coneMaterial[i]));
        }
        for (auto& [name, m] : ch.meshes) {
            scene.meshes.push_back(readObj(path, name, origin));
            scene.meshes.back().material = resolve(m);
        }
        if (ch.lastMaterial != kInherited) current = ch.lastMaterial;
        ch = FlatChunk();
    }
}

// Serial recursive descent for scenes with Transforms (spheres only inside them).
using Affine = std::array<double, 12>;  // rows of a 3x4 matrix

Affine multiply(const Affine& a, const Affine& b) {
    Affine r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = j == 3 ? a[i * 4 + 3] : 0.0;
            for (int k = 0; k < 3; ++k) s += a[i * 4 + k] * b[k * 4 + j];
            r[i * 4 + j] = s;
        }
    return r;
}

Affine identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}; }

Affine rotation(Vec3 axis, double degrees) {
    const Vec3 a = normalized(axis);
    const double c = std::cos(degrees * M_PI / 180), s = std::sin(degrees * M_PI / 180), t = 1 - c;
    return {t * a.x * a.x + c,       t * a.x * a.y - s * a.z, t * a.x * a.z + s * a.y, 0,
            t * a.x * a.y + s * a.z, t * a.y * a.y + c,       t * a.y * a.z - s * a.x, 0,
            t * a.x * a.z - s * a.y, t * a.y * a.z + s * a.x, t * a.z * a.z + c,       0};
}

Affine inverse(const Affine& m) {
    const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
    const double A = e * i - f * h, B = f * g - d * i, C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    if (det == 0) fail("a singular transform");
    const double k = 1 / det;
    Affine r = {A * k, (c * h - b * i) * k, (b * f - c * e) * k, 0,
                B * k, (a * i - c * g) * k, (c * d - a * f) * k, 0,
                C * k, (b * g - a * h) * k, (a * e - b * d) * k, 0};
    for (int row = 0; row < 3; ++row)
        r[row * 4 + 3] = -(r[row * 4] * m[3] + r[row * 4 + 1] * m[7] + r[row * 4 + 2] * m[11]);
    return r;
}

class TreeReader {
public:
    TreeReader(Cursor& c, WorldScene& scene, const std::string& path) : m_c(c), m_scene(scene), m_path(path) {}

    // Reads one object (its keyword already read) under `world` (null: no transform).
    void object(std::string_view t, const Affine* world) {
        if (t == "Group") {
            m_c.expect("{");
            m_c.expect("numObjects");
            m_c.number();
            for (std::string_view k = m_c.word(); k != "}"; k = m_c.word()) {
                if (k == "MaterialIndex") m_material = static_cast<uint32_t>(m_c.number());
                else object(k, world);
            }
        } else if (t == "Transform") {
            transform(world);
        } else if (t == "Sphere") {
            if (!world) {
                m_scene.spheres.push_back(readSphere(m_c, m_scene.camera.center));
                m_scene.sphereMaterial.push_back(m_material);
                return;
            }
            // Consecutive spheres under the same composed map form one group.
            if (m_scene.groups.empty() ||
                !std::equal(world->begin(), world->end(), m_scene.groups.back().toWorld))
                beginGroup(*world);
            m_scene.objectSpheres.push_back(readSphere(m_c, Vec3{}));
            m_scene.objectSphereMaterial.push_back(m_material);
            m_scene.groups.back().count++;
        } else if ((t == "Cylinder" || t == "Cone") && !world) {
            m_scene.cones.push_back(readCappedCone(m_c, m_scene.camera.center, t == "Cylinder"));
            m_scene.coneMaterial.push_back(m_material);
        } else if (t == "TriangleMesh" && !world) {
            m_c.expect("{");
            m_c.expect("obj_file");
            m_scene.meshes.push_back(readObj(m_path, m_c.word(), m_scene.camera.center));
            m_scene.meshes.back().material = m_material;
            m_c.expect("}");
        } else {
            fail("the world path reads no '" + std::string(t) + "' here");
        }
    }

private:
    void transform(const Affine* outer) {
        m_c.expect("{");
        Affine m = identity();
        for (;;) {
            const std::string_view t = m_c.word();
            if (t == "Scale") {
                const Vec3 s = m_c.vec3();
                m = multiply(m, {s.x, 0, 0, 0, 0, s.y, 0, 0, 0, 0, s.z, 0});
            } else if (t == "UniformScale") {
                const double s = m_c.number();
                m = multiply(m, {s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0});
            } else if (t == "Translate") {
                const Vec3 v = m_c.vec3();
                m = multiply(m, {1, 0, 0, v.x, 0, 1, 0, v.y, 0, 0, 1, v.z});
            } else if (t == "XRotate") {
                m = multiply(m, rotation({1, 0, 0}, m_c.number()));
            } else if (t == "YRotate") {
                m = multiply(m, rotation({0, 1, 0}, m_c.number()));
            } else if (t == "ZRotate") {
                m = multiply(m, rotation({0, 0, 1}, m_c.number()));
            } else if (t == "Rotate") {
                m_c.expect("{");
                const Vec3 axis = m_c.vec3();
                m = multiply(m, rotation(axis, m_c.number()));
                m_c.expect("}");
            } else if (t == "Matrix") {
                m_c.expect("{");
                Affine given{};
                for (int k = 0; k < 16; ++k) {
                    const double v = m_c.number();
                    if (k < 12) given[k] = v;
                }
                m_c.expect("}");
                m = multiply(given, m);
            } else {
                // The world map relative to the camera centre: translate by -centre last.
                Affine world;
                if (outer) {
                    world = multiply(*outer, m);
                } else {
                    const Vec3 o = m_scene.camera.center;
                    world = multiply({1, 0, 0, -o.x, 0, 1, 0, -o.y, 0, 0, 1, -o.z}, m);
                }
                object(t, &world);
                break;
            }
        }
        m_c.expect("}");
    }

    void beginGroup(const Affine& world) {
        TransformedGroup g;
        const Affine inv = inverse(world);
        std::copy(world.begin(), world.end(), g.toWorld);
        std::copy(inv.begin(), inv.end(), g.toObject);
        g.first = static_cast<uint32_t>(m_scene.objectSpheres.size());
        m_scene.groups.push_back(g);
    }

    Cursor& m_c;
    WorldScene& m_scene;
    const std::string& m_path;
    uint32_t m_material = 0;
};

}  // namespace

bool needsWorldReader(const std::string& path) {
    MappedFile file(path);
    const size_t n = static_cast<size_t>(file.end() - file.begin());
    for (const char* w : {"PerspectiveCamera", "TriangleMesh", "Transform", "Cylinder", "Cone"})
        if (n && memmem(file.begin(), n, w, std::strlen(w))) return true;
    return false;
}

WorldScene readWorldScene(const std::string& path, int /*threads: TBB's pool*/) {
    MappedFile file(path);
    WorldScene scene;
    const size_t n = static_cast<size_t>(file.end() - file.begin());
    const bool nested = n && memmem(file.begin(), n, "Transform", 9);
    // The camera first: every position is stored relative to its centre.
    bool haveCamera = false;
    for (const char* name : {"OrthographicCamera", "PerspectiveCamera"}) {
        const char* at = n ? static_cast<const char*>(memmem(file.begin(), n, name, std::strlen(name))) : nullptr;
        if (!at) continue;
        Cursor c{at + std::strlen(name), file.end()};
        readCamera(c, scene.camera, name[0] == 'O' ? CameraKind::Orthographic : CameraKind::Perspective);
        haveCamera = true;
    }
    if (!haveCamera) fail("the scene has no camera");
    Cursor c{file.begin(), file.end()};
    for (std::string_view t = c.next(); !t.empty(); t = c.next()) {
        if (t == "OrthographicCamera" || t == "PerspectiveCamera") {
            WorldCamera ignored;
            readCamera(c, ignored, scene.camera.kind);
        } else if (t == "Background") {
            embree_baseline::readBackground(c, scene.background);
        } else if (t == "Materials") {
            embree_baseline::readMaterials(c, scene.materials);
        } else if (t == "Lights" || t == "Fog") {
            fail("the Embree baseline renders flat-shaded scenes only (no '" + std::string(t) + "')");
        } else if (t == "Group") {
            if (nested) {
                TreeReader(c, scene, path).object(t, nullptr);
            } else {
                // The group is the scene's last section in the benchmark's files; anything
                // after it would be read as part of it.
                readFlat(path, c.p, file.end(), scene);
                break;
            }
        } else {
            fail("unexpected '" + std::string(t) + "' at the top level of the scene");
        }
    }
    if (scene.materials.empty()) scene.materials.push_back({255, 255, 255});
    auto check = [&](const std::vector<uint32_t>& ms) {
        for (uint32_t m : ms)
            if (m >= scene.materials.size()) fail("material index out of range");
    };
    check(scene.sphereMaterial);
    check(scene.coneMaterial);
    check(scene.objectSphereMaterial);
    for (const Mesh& m : scene.meshes) check({m.material});
    return scene;
}

}  // namespace embree_world
