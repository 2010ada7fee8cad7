// Embree 3 baseline for the assignment-1 ray caster benchmark.
//
// embree_baseline -input scene.txt -size W H [-output out.tga]
//                 [-depth dmin dmax depth.tga] [-threads N] [-packet 1|8] [-stats]
//
// Follows the conventions of shared/conformance/assignment1/README.md: pixel-centre
// sampling with S = max(W, H), an orthographic camera with tMin = -infinity,
// colour byte int(255 c), depth byte int(255 (dmax - t) / (dmax - dmin)), 24-bit
// top-left-origin TGA. All spheres go into one RTC_GEOMETRY_TYPE_SPHERE_POINT
// geometry (groups flattened in file order); the primitive id indexes a per-sphere
// material table. Embree works in single precision and ignores hits with
// t < tnear >= 0, so two things are done to stay faithful:
//   - Coordinates are made relative to the camera centre (in double) before they
//     are rounded to float.
//   - tMin = -infinity is emulated by moving every ray origin back along -d by
//     `shift`, far enough to be behind every sphere, and subtracting `shift` from
//     the hit distance. Every ray origin lies in the plane through the camera
//     centre perpendicular to d, so (c - o).d is the same for all of them and the
//     smallest sufficient shift is max(0, max_i(r_i - (c_i - centre).d)).
// Ties between spheres at the same t and float rounding at silhouettes are
// decided by Embree, so a few pixels may differ from an exact renderer.

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace {

// Minimal Definitions

struct Vec3 {
    double x = 0, y = 0, z = 0;
};

Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3 normalize(const Vec3& a) { return (1.0 / std::sqrt(dot(a, a))) * a; }

struct SphereRecord {
    Vec3 center;
    double radius = 1;
    int material = 0;
};

struct SceneDescription {
    Vec3 center, direction, up;
    double size = 1;
    Vec3 background;
    std::vector<Vec3> diffuse;          // one colour per material
    std::vector<SphereRecord> spheres;  // all groups flattened in file order
};

[[noreturn]] void fail(const std::string& msg) {
    std::fprintf(stderr, "embree_baseline: error: %s\n", msg.c_str());
    std::exit(1);
}

// Scene Parser (valid scenes only; the renderer under test does the validation)

class Tokenizer {
public:
    explicit Tokenizer(std::string text) : m_text(std::move(text)) {}

    std::string_view next() {
        const char* s = m_text.data();
        size_t n = m_text.size();
        while (m_pos < n && static_cast<unsigned char>(s[m_pos]) <= ' ') ++m_pos;
        if (m_pos >= n) fail("unexpected end of scene file");
        size_t start = m_pos;
        while (m_pos < n && static_cast<unsigned char>(s[m_pos]) > ' ') ++m_pos;
        return {s + start, m_pos - start};
    }

    void expect(std::string_view word) {
        std::string_view t = next();
        if (t != word) fail("expected '" + std::string(word) + "', got '" + std::string(t) + "'");
    }

    double number() {
        std::string_view t = next();
        double v = 0;
        auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || end != t.data() + t.size())
            fail("expected a number, got '" + std::string(t) + "'");
        return v;
    }

    Vec3 vec3() {
        Vec3 v;
        v.x = number();
        v.y = number();
        v.z = number();
        return v;
    }

private:
    std::string m_text;
    size_t m_pos = 0;
};

std::string readFile(const char* path) {
    FILE* f = std::fopen(path, "rb");
    if (!f) fail(std::string("cannot open '") + path + "'");
    std::string text;
    char buf[1 << 16];
    size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, got);
    std::fclose(f);
    return text;
}

// The current material persists across nested groups, as in the course's parser.
void parseGroup(Tokenizer& tok, SceneDescription& scene, int& material) {
    tok.expect("{");
    tok.expect("numObjects");
    long count = std::lround(tok.number());
    long seen = 0;
    for (;;) {
        std::string_view t = tok.next();
        if (t == "}") break;
        if (t == "MaterialIndex") {
            material = static_cast<int>(std::lround(tok.number()));
        } else if (t == "Sphere") {
            SphereRecord s;
            tok.expect("{");
            tok.expect("center");
            s.center = tok.vec3();
            tok.expect("radius");
            s.radius = tok.number();
            tok.expect("}");
            s.material = material;
            scene.spheres.push_back(s);
            ++seen;
        } else if (t == "Group") {
            parseGroup(tok, scene, material);
            ++seen;
        } else {
            fail("unknown object '" + std::string(t) + "'");
        }
    }
    if (seen != count) fail("numObjects does not match the group's contents");
}

SceneDescription parseScene(const char* path) {
    Tokenizer tok(readFile(path));
    SceneDescription scene;
    tok.expect("OrthographicCamera");
    tok.expect("{");
    tok.expect("center");
    scene.center = tok.vec3();
    tok.expect("direction");
    scene.direction = tok.vec3();
    tok.expect("up");
    scene.up = tok.vec3();
    tok.expect("size");
    scene.size = tok.number();
    tok.expect("}");
    tok.expect("Background");
    tok.expect("{");
    tok.expect("color");
    scene.background = tok.vec3();
    tok.expect("}");
    tok.expect("Materials");
    tok.expect("{");
    tok.expect("numMaterials");
    long n = std::lround(tok.number());
    for (long i = 0; i < n; ++i) {
        tok.expect("PhongMaterial");
        tok.expect("{");
        tok.expect("diffuseColor");
        scene.diffuse.push_back(tok.vec3());
        tok.expect("}");
    }
    tok.expect("}");
    tok.expect("Group");
    int material = 0;
    parseGroup(tok, scene, material);
    for (const SphereRecord& s : scene.spheres)
        if (s.material < 0 || s.material >= static_cast<int>(scene.diffuse.size()))
            fail("material index out of range");
    return scene;
}

// Image Output

uint8_t colorByte(double c) {
    double v = 255.0 * c;
    if (!(v > 0)) return 0;  // also maps NaN to 0
    if (v >= 255) return 255;
    return static_cast<uint8_t>(v);
}

void writeTga(const std::string& path, int w, int h, const std::vector<uint8_t>& bgr) {
    uint8_t header[18] = {};
    header[2] = 2;  // uncompressed true-colour
    header[12] = static_cast<uint8_t>(w & 0xff);
    header[13] = static_cast<uint8_t>(w >> 8);
    header[14] = static_cast<uint8_t>(h & 0xff);
    header[15] = static_cast<uint8_t>(h >> 8);
    header[16] = 24;
    header[17] = 32;  // top-left origin
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) fail("cannot write '" + path + "'");
    bool ok = std::fwrite(header, 1, sizeof header, f) == sizeof header &&
              std::fwrite(bgr.data(), 1, bgr.size(), f) == bgr.size();
    if (std::fclose(f) != 0 || !ok) fail("cannot write '" + path + "'");
}

// Command Line

struct Options {
    std::string input, output, depthOutput;
    int width = 0, height = 0;
    double dmin = 0, dmax = 1;
    int threads = 0;
    int packet = 8;
    bool stats = false;
};

[[noreturn]] void usage(const std::string& msg) {
    std::fprintf(stderr,
                 "embree_baseline: %s\nusage: embree_baseline -input scene.txt -size W H "
                 "[-output out.tga] [-depth dmin dmax depth.tga] [-threads N] "
                 "[-packet 1|8] [-stats]\n",
                 msg.c_str());
    std::exit(2);
}

double argNumber(int argc, char** argv, int i) {
    if (i >= argc) usage(std::string("missing value after '") + argv[i - 1] + "'");
    double v = 0;
    const char* s = argv[i];
    auto [end, ec] = std::from_chars(s, s + std::strlen(s), v);
    if (ec != std::errc() || *end != '\0' || !std::isfinite(v))
        usage(std::string("bad number '") + s + "'");
    return v;
}

const char* argString(int argc, char** argv, int i) {
    if (i >= argc) usage(std::string("missing value after '") + argv[i - 1] + "'");
    return argv[i];
}

Options parseOptions(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string_view a = argv[i];
        if (a == "-input") {
            o.input = argString(argc, argv, ++i);
        } else if (a == "-size") {
            o.width = static_cast<int>(argNumber(argc, argv, ++i));
            o.height = static_cast<int>(argNumber(argc, argv, ++i));
        } else if (a == "-output") {
            o.output = argString(argc, argv, ++i);
        } else if (a == "-depth") {
            o.dmin = argNumber(argc, argv, ++i);
            o.dmax = argNumber(argc, argv, ++i);
            o.depthOutput = argString(argc, argv, ++i);
        } else if (a == "-threads") {
            o.threads = static_cast<int>(argNumber(argc, argv, ++i));
        } else if (a == "-packet") {
            o.packet = static_cast<int>(argNumber(argc, argv, ++i));
        } else if (a == "-stats") {
            o.stats = true;
        } else {
            usage("unknown option '" + std::string(a) + "'");
        }
    }
    if (o.input.empty()) usage("-input is required");
    if (o.width <= 0 || o.height <= 0 || o.width > 65535 || o.height > 65535)
        usage("-size W H is required (1..65535)");
    if (o.packet != 1 && o.packet != 8) usage("-packet must be 1 or 8");
    if (o.threads <= 0) o.threads = std::max(1u, std::thread::hardware_concurrency());
    return o;
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
        .count();
}

void embreeError(void*, RTCError code, const char* str) {
    std::fprintf(stderr, "embree_baseline: embree error %d: %s\n", static_cast<int>(code),
                 str ? str : "");
    std::exit(1);
}

// Renderer

struct Frame {
    Vec3 d, horizontal, upOrtho;  // camera basis
    double size = 1, shift = 0;   // shift: how far origins move back along -d
    int width = 0, height = 0;
    double xOffset = 0, yOffset = 0, invS = 1;  // pixel-centre mapping
};

class Renderer {
public:
    Renderer(const SceneDescription& scene, const Options& opt, RTCScene rtc, Frame frame)
        : m_opt(opt), m_rtc(rtc), m_frame(frame) {
        size_t n = static_cast<size_t>(frame.width) * frame.height * 3;
        if (!opt.output.empty()) m_color.assign(n, 0);
        if (!opt.depthOutput.empty()) m_depth.assign(n, 0);
        // BGR background bytes
        m_bg[0] = colorByte(scene.background.z);
        m_bg[1] = colorByte(scene.background.y);
        m_bg[2] = colorByte(scene.background.x);
        for (const Vec3& c : scene.diffuse)
            m_materialBgr.push_back({colorByte(c.z), colorByte(c.y), colorByte(c.x)});
        m_sphereMaterial.reserve(scene.spheres.size());
        for (const SphereRecord& s : scene.spheres) m_sphereMaterial.push_back(s.material);
    }

    void run(int threads) {
        std::atomic<int> nextRow{0};
        auto worker = [&] {
            // Embree asks for flush-to-zero and denormals-are-zero in every thread.
            _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
            _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
            // Rows are handed out in pairs: an 8-ray packet covers 4x2 pixels.
            for (;;) {
                int row = 2 * nextRow.fetch_add(1, std::memory_order_relaxed);
                if (row >= m_frame.height) break;
                if (m_opt.packet == 8) {
                    renderRows8(row);
                } else {
                    renderRow1(row);
                    if (row + 1 < m_frame.height) renderRow1(row + 1);
                }
            }
        };
        std::vector<std::thread> pool;
        for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
        worker();
        for (std::thread& t : pool) t.join();
    }

    const std::vector<uint8_t>& color() const { return m_color; }
    const std::vector<uint8_t>& depth() const { return m_depth; }

private:
    // Ray origin relative to the camera centre, already moved back by `shift`.
    Vec3 origin(int i, int j) const {
        const Frame& f = m_frame;
        double x = (i + f.xOffset) * f.invS, y = (j + f.yOffset) * f.invS;
        return ((x - 0.5) * f.size) * f.horizontal + ((y - 0.5) * f.size) * f.upOrtho +
               (-f.shift) * f.d;
    }

    // Store one pixel: `row` counts from the top, `t` is the Embree distance.
    void shade(int row, int i, unsigned primId, float tfar) {
        size_t k = (static_cast<size_t>(row) * m_frame.width + i) * 3;
        if (primId == RTC_INVALID_GEOMETRY_ID) {
            if (!m_color.empty()) std::memcpy(&m_color[k], m_bg, 3);
            return;  // depth stays 0 for background
        }
        if (!m_color.empty()) std::memcpy(&m_color[k], m_materialBgr[m_sphereMaterial[primId]].b, 3);
        if (!m_depth.empty()) {
            double t = static_cast<double>(tfar) - m_frame.shift;
            uint8_t v = colorByte((m_opt.dmax - t) / (m_opt.dmax - m_opt.dmin));
            m_depth[k] = m_depth[k + 1] = m_depth[k + 2] = v;
        }
    }

    void renderRow1(int row) {
        int j = m_frame.height - 1 - row;  // j counts from the bottom
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (int i = 0; i < m_frame.width; ++i) {
            Vec3 o = origin(i, j);
            RTCRayHit rh;
            rh.ray.org_x = static_cast<float>(o.x);
            rh.ray.org_y = static_cast<float>(o.y);
            rh.ray.org_z = static_cast<float>(o.z);
            rh.ray.dir_x = static_cast<float>(m_frame.d.x);
            rh.ray.dir_y = static_cast<float>(m_frame.d.y);
            rh.ray.dir_z = static_cast<float>(m_frame.d.z);
            rh.ray.tnear = 0.0f;
            rh.ray.tfar = std::numeric_limits<float>::infinity();
            rh.ray.time = 0.0f;
            rh.ray.mask = 0xffffffffu;
            rh.ray.id = 0;
            rh.ray.flags = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(m_rtc, &context, &rh);
            shade(row, i, rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? RTC_INVALID_GEOMETRY_ID
                                                                   : rh.hit.primID,
                  rh.ray.tfar);
        }
    }

    // Packets of 8 rays covering 4x2 pixels (rows `row` and `row + 1` from the top);
    // the rays are parallel, so the packet is coherent.
    void renderRows8(int row) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        alignas(32) int valid[8];
        alignas(32) RTCRayHit8 rh;
        for (int i0 = 0; i0 < m_frame.width; i0 += 4) {
            for (int k = 0; k < 8; ++k) {
                int i = i0 + (k & 3), r = row + (k >> 2);
                valid[k] = (i < m_frame.width && r < m_frame.height) ? -1 : 0;
                Vec3 o = origin(std::min(i, m_frame.width - 1),
                                m_frame.height - 1 - std::min(r, m_frame.height - 1));
                rh.ray.org_x[k] = static_cast<float>(o.x);
                rh.ray.org_y[k] = static_cast<float>(o.y);
                rh.ray.org_z[k] = static_cast<float>(o.z);
                rh.ray.dir_x[k] = static_cast<float>(m_frame.d.x);
                rh.ray.dir_y[k] = static_cast<float>(m_frame.d.y);
                rh.ray.dir_z[k] = static_cast<float>(m_frame.d.z);
                rh.ray.tnear[k] = 0.0f;
                rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
                rh.ray.time[k] = 0.0f;
                rh.ray.mask[k] = 0xffffffffu;
                rh.ray.id[k] = static_cast<unsigned>(k);
                rh.ray.flags[k] = 0;
                rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
                rh.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect8(valid, m_rtc, &context, &rh);
            for (int k = 0; k < 8; ++k) {
                if (!valid[k]) continue;
                shade(row + (k >> 2), i0 + (k & 3),
                      rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? RTC_INVALID_GEOMETRY_ID
                                                                  : rh.hit.primID[k],
                      rh.ray.tfar[k]);
            }
        }
    }

    struct Bgr {
        uint8_t b[3];
    };
    const Options& m_opt;
    RTCScene m_rtc;
    Frame m_frame;
    uint8_t m_bg[3];
    std::vector<Bgr> m_materialBgr;
    std::vector<int> m_sphereMaterial;
    std::vector<uint8_t> m_color, m_depth;
};

}  // namespace

int main(int argc, char** argv) {
    Options opt = parseOptions(argc, argv);

    // Parse the scene
    auto t0 = std::chrono::steady_clock::now();
    SceneDescription scene = parseScene(opt.input.c_str());
    double parseMs = msSince(t0);

    // Camera basis, as in the conformance README
    Frame frame;
    frame.d = normalize(scene.direction);
    frame.upOrtho = normalize(scene.up - dot(scene.up, frame.d) * frame.d);
    frame.horizontal = cross(frame.d, frame.upOrtho);
    frame.size = scene.size;
    frame.width = opt.width;
    frame.height = opt.height;
    int s = std::max(opt.width, opt.height);
    frame.xOffset = 0.5 + (s - opt.width) / 2.0;
    frame.yOffset = 0.5 + (s - opt.height) / 2.0;
    frame.invS = 1.0 / s;

    // Smallest shift that puts every sphere in front of every ray origin, plus a
    // margin so no origin touches a sphere.
    double behind = -std::numeric_limits<double>::infinity(), maxRadius = 0;
    for (const SphereRecord& sp : scene.spheres) {
        behind = std::max(behind, sp.radius - dot(sp.center - scene.center, frame.d));
        maxRadius = std::max(maxRadius, sp.radius);
    }
    frame.shift = behind > -1e-3 * maxRadius ? behind + 1e-3 * (maxRadius + std::fabs(behind))
                                              : 0.0;

    // Build the Embree scene: one point-sphere geometry, camera-relative floats
    t0 = std::chrono::steady_clock::now();
    std::string config = "threads=" + std::to_string(opt.threads);
    if (const char* extra = std::getenv("EMBREE_BASELINE_CONFIG")) config += std::string(",") + extra;
    RTCDevice device = rtcNewDevice(config.c_str());
    if (!device) fail("rtcNewDevice failed");
    rtcSetDeviceErrorFunction(device, embreeError, nullptr);
    RTCScene rtc = rtcNewScene(device);
    if (std::getenv("EMBREE_BASELINE_HIGH")) rtcSetSceneBuildQuality(rtc, RTC_BUILD_QUALITY_HIGH);
    if (!scene.spheres.empty()) {
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float),
            scene.spheres.size()));
        for (size_t k = 0; k < scene.spheres.size(); ++k) {
            Vec3 c = scene.spheres[k].center - scene.center;
            v[4 * k + 0] = static_cast<float>(c.x);
            v[4 * k + 1] = static_cast<float>(c.y);
            v[4 * k + 2] = static_cast<float>(c.z);
            v[4 * k + 3] = static_cast<float>(scene.spheres[k].radius);
        }
        rtcCommitGeometry(geom);
        rtcAttachGeometry(rtc, geom);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(rtc);
    double buildMs = msSince(t0);

    // Render
    t0 = std::chrono::steady_clock::now();
    Renderer renderer(scene, opt, rtc, frame);
    renderer.run(opt.threads);
    double renderMs = msSince(t0);

    // Write
    t0 = std::chrono::steady_clock::now();
    if (!opt.output.empty()) writeTga(opt.output, opt.width, opt.height, renderer.color());
    if (!opt.depthOutput.empty())
        writeTga(opt.depthOutput, opt.width, opt.height, renderer.depth());
    double writeMs = msSince(t0);

    if (opt.stats)
        std::fprintf(stderr,
                     "stats: parse_ms=%.1f build_ms=%.1f render_ms=%.1f write_ms=%.1f "
                     "rays=%lld spheres=%zu shift=%g\n",
                     parseMs, buildMs, renderMs, writeMs,
                     static_cast<long long>(opt.width) * opt.height, scene.spheres.size(),
                     frame.shift);

    rtcReleaseScene(rtc);
    rtcReleaseDevice(device);
    return 0;
}
