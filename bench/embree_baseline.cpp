// Embree 3 baseline for the assignment-1 ray caster benchmark: the fastest use of
// Embree we know for these scenes, so that the ratios we publish are honest.
//
// embree_baseline -input scene.txt -size W H [-output out.tga]
//                 [-depth dmin dmax depth.tga] [-threads N] [-stats]
//                 [-geometry user|sphere-point] [-packet 1|16] [-quality low|medium|high]
//                 [-order morton|file] [-cluster K]
//                 [-transforms instance|flatten] [-quadrics user|tessellate] [-segments K]
//
// A scene with a perspective camera, a mesh, a transform, a cylinder or a cone goes to the
// world path (embree_world.h), with the same command line; what follows describes the
// specialised path for orthographic sphere scenes.
//
// Follows the conventions of shared/conformance/assignment1/README.md: pixel-centre
// sampling x = (i + 0.5 + (S - W)/2) / S with S = max(W, H), an orthographic camera
// with tMin = -infinity, colour byte int(255 c), depth byte
// int(255 (dmax - t) / (dmax - dmin)) (0 for the background), both clamped, 24-bit
// TGA (type 2, descriptor 0x20) with rows from the top.
//
// What makes it fast (the defaults):
//   - The scene is moved into the camera's frame while it is read (in double, then
//     rounded to float once): x along `horizontal`, y along `up`, z along the view.
//     Every ray is then (px, py, -shift) + t (0, 0, 1).
//   - `-geometry user`: the spheres are one Embree user geometry whose intersector
//     takes one sphere and a whole packet (16 rays), in the camera frame a handful of
//     vector instructions. `-geometry sphere-point` uses Embree's own
//     RTC_GEOMETRY_TYPE_SPHERE_POINT on the same float4 records, for comparison.
//   - Build quality low, unless `-quality` says otherwise.
//   - `-order morton`: the spheres are put in Morton order of their centres before
//     the build (embree_sphere_order.h), so the intersector's loads of the sphere
//     records hit the cache; `-order file` keeps the file's order.
//   - `-packet 16`: rtcIntersect16 on 4x4 tiles (coherent); `-packet 1`: rtcIntersect1.
//   - The scene file is memory-mapped and read by parallel chunks (embree_scene.cpp);
//     the parallel loops are TBB's, the same pool that Embree builds with.
//   - The images are never held whole: each task renders a band of rows and writes
//     it to both files at its offset (so the `write` phase is only the closing).
//
// tMin = -infinity: Embree ignores hits at t < tnear >= 0, so every ray origin is
// moved back along the view by `shift`, far enough to be behind every sphere
// (all origins lie in the camera plane z = 0, so the smallest sufficient shift is
// max(0, max_i(r_i - z_i)), plus a margin), and the hit distance is measured from
// the camera plane. The depth of the sphere that Embree found is recomputed in double
// from its float record, so the shift costs no precision; which sphere is hit, and
// whether a ray at a silhouette hits at all, is Embree's single-precision decision,
// so a few pixels may differ from an exact renderer.

#include <embree3/rtcore.h>
#include <fcntl.h>
#include <pmmintrin.h>
#include <unistd.h>
#include <xmmintrin.h>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "embree_scene.h"
#include "embree_sphere_order.h"
#include "embree_tga_stream.h"
#include "embree_world.h"
#include "embree_world_scene.h"
#include <sys/resource.h>

namespace {

using embree_baseline::BgrBytes;
using embree_baseline::CameraSphere;
using embree_baseline::SceneDescription;
using embree_baseline::TgaStream;

[[noreturn]] void fail(const std::string& msg) {
    std::fprintf(stderr, "embree_baseline: error: %s\n", msg.c_str());
    std::exit(1);
}

// Command Line

enum class GeometryKind { User, SpherePoint };

struct Options {
    std::string input, output, depthOutput;
    int width = 0, height = 0;
    double dmin = 0, dmax = 1;
    int threads = 0;
    int packet = 16;
    GeometryKind geometry = GeometryKind::User;
    RTCBuildQuality quality = RTC_BUILD_QUALITY_LOW;
    bool stats = false;
    bool sortSpheres = true;
    int spheresPerPrimitive = 1;
    // The world path (embree_world.h): perspective, meshes, transforms, cylinders, cones.
    embree_world::TransformMode transforms = embree_world::TransformMode::Flatten;
    embree_world::QuadricMode quadrics = embree_world::QuadricMode::User;
    int segments = 16;
};

[[noreturn]] void usage(const std::string& msg) {
    std::fprintf(stderr,
                 "embree_baseline: %s\nusage: embree_baseline -input scene.txt -size W H "
                 "[-output out.tga] [-depth dmin dmax depth.tga] [-threads N] [-stats] "
                 "[-geometry user|sphere-point] [-packet 1|16] [-quality low|medium|high] [-order morton|file] [-cluster K] [-transforms instance|flatten] "
                 "[-quadrics user|tessellate] [-segments K]\n",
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

std::string_view argString(int argc, char** argv, int i) {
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
        } else if (a == "-geometry") {
            std::string_view g = argString(argc, argv, ++i);
            if (g == "user") o.geometry = GeometryKind::User;
            else if (g == "sphere-point") o.geometry = GeometryKind::SpherePoint;
            else usage("-geometry must be user or sphere-point");
        } else if (a == "-quality") {
            std::string_view q = argString(argc, argv, ++i);
            if (q == "low") o.quality = RTC_BUILD_QUALITY_LOW;
            else if (q == "medium") o.quality = RTC_BUILD_QUALITY_MEDIUM;
            else if (q == "high") o.quality = RTC_BUILD_QUALITY_HIGH;
            else usage("-quality must be low, medium or high");
        } else if (a == "-cluster") {
            o.spheresPerPrimitive = static_cast<int>(argNumber(argc, argv, ++i));
            if (o.spheresPerPrimitive < 1 || o.spheresPerPrimitive > 64)
                usage("-cluster must be 1 to 64");
        } else if (a == "-order") {
            std::string_view g = argString(argc, argv, ++i);
            if (g == "morton") o.sortSpheres = true;
            else if (g == "file") o.sortSpheres = false;
            else usage("-order must be morton or file");
        } else if (a == "-transforms") {
            std::string_view g = argString(argc, argv, ++i);
            if (g == "instance") o.transforms = embree_world::TransformMode::Instance;
            else if (g == "flatten") o.transforms = embree_world::TransformMode::Flatten;
            else usage("-transforms must be instance or flatten");
        } else if (a == "-quadrics") {
            std::string_view g = argString(argc, argv, ++i);
            if (g == "user") o.quadrics = embree_world::QuadricMode::User;
            else if (g == "tessellate") o.quadrics = embree_world::QuadricMode::Tessellate;
            else usage("-quadrics must be user or tessellate");
        } else if (a == "-segments") {
            o.segments = static_cast<int>(argNumber(argc, argv, ++i));
            if (o.segments < 3 || o.segments > 4096) usage("-segments must be 3 to 4096");
        } else if (a == "-stats") {
            o.stats = true;
        } else {
            usage("unknown option '" + std::string(a) + "'");
        }
    }
    if (o.input.empty()) usage("-input is required");
    if (o.width <= 0 || o.height <= 0 || o.width > 65535 || o.height > 65535)
        usage("-size W H is required (1..65535)");
    if (o.packet != 1 && o.packet != 16) usage("-packet must be 1 or 16");
    // Without -threads: one per core, but at most one per 65536 pixels, the rule our
    // renderer follows; a small image is done before a second thread would have started.
    if (o.threads <= 0) {
        const long long perPixels = std::max(1LL, (long long)o.width * o.height / 65536);
        o.threads = static_cast<int>(std::min<long long>(
            std::max(1u, std::thread::hardware_concurrency()), perPixels));
    }
    return o;
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
        .count();
}

double cpuMs() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 +
           (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

void embreeError(void*, RTCError code, const char* str) {
    std::fprintf(stderr, "embree_baseline: embree error %d: %s\n", static_cast<int>(code),
                 str ? str : "");
    std::exit(1);
}

// User-Geometry Spheres

// What the user geometry's callbacks see: primitive p is the `perPrimitive`
// consecutive spheres from p * perPrimitive on (in Morton order, so they are close).
// More than one sphere per primitive gives Embree fewer primitives to bound and sort
// and fewer callbacks; the leaves' boxes grow a little.
struct SphereClusters {
    const CameraSphere* spheres = nullptr;
    unsigned count = 0;
    unsigned perPrimitive = 1;

    unsigned primitives() const { return (count + perPrimitive - 1) / perPrimitive; }
    unsigned first(unsigned prim) const { return prim * perPrimitive; }
    unsigned last(unsigned prim) const { return std::min(count, first(prim) + perPrimitive); }
};

void sphereBounds(const RTCBoundsFunctionArguments* args) {
    const SphereClusters& c = *static_cast<const SphereClusters*>(args->geometryUserPtr);
    RTCBounds* b = args->bounds_o;
    b->lower_x = b->lower_y = b->lower_z = std::numeric_limits<float>::infinity();
    b->upper_x = b->upper_y = b->upper_z = -std::numeric_limits<float>::infinity();
    for (unsigned i = c.first(args->primID); i < c.last(args->primID); ++i) {
        const CameraSphere& s = c.spheres[i];
        b->lower_x = std::min(b->lower_x, s.x - s.r);
        b->lower_y = std::min(b->lower_y, s.y - s.r);
        b->lower_z = std::min(b->lower_z, s.z - s.r);
        b->upper_x = std::max(b->upper_x, s.x + s.r);
        b->upper_y = std::max(b->upper_y, s.y + s.r);
        b->upper_z = std::max(b->upper_z, s.z + s.r);
    }
}

// A primitive's spheres against K rays stored as Embree's SOA packet (RTCRayHit16 and
// friends share this layout). Every ray points along +z in the camera frame, so the
// distance to the near side is (z - oz) - sqrt(r^2 - dx^2 - dy^2): no quadratic, no
// cancellation. Written without branches so the compiler vectorises the K lanes.
// The hit's primID is the sphere's index, not the primitive's.
template <typename RayHitK, int K>
void intersectPacket(const RTCIntersectFunctionNArguments* args) {
    const SphereClusters& c = *static_cast<const SphereClusters*>(args->geometryUserPtr);
    RayHitK* rh = reinterpret_cast<RayHitK*>(args->rayhit);
    const int* valid = args->valid;
    const unsigned geom = args->geomID;
    const unsigned inst = args->context->instID[0];
    for (unsigned i = c.first(args->primID); i < c.last(args->primID); ++i) {
        const CameraSphere s = c.spheres[i];
        const float r2 = s.r * s.r;
        for (int k = 0; k < K; ++k) {
            const float dx = s.x - rh->ray.org_x[k], dy = s.y - rh->ray.org_y[k];
            const float disc = r2 - dx * dx - dy * dy;
            const float t = (s.z - rh->ray.org_z[k]) - std::sqrt(std::max(disc, 0.0f));
            const bool hit = valid[k] != 0 && disc >= 0.0f && t >= rh->ray.tnear[k] &&
                             t < rh->ray.tfar[k];
            rh->ray.tfar[k] = hit ? t : rh->ray.tfar[k];
            rh->hit.primID[k] = hit ? i : rh->hit.primID[k];
            rh->hit.geomID[k] = hit ? geom : rh->hit.geomID[k];
            rh->hit.instID[0][k] = hit ? inst : rh->hit.instID[0][k];
        }
    }
}

// Any other width (a single ray from rtcIntersect1, or a width Embree chooses itself),
// through the generic accessors.
void intersectAny(const RTCIntersectFunctionNArguments* args) {
    const SphereClusters& c = *static_cast<const SphereClusters*>(args->geometryUserPtr);
    RTCRayHitN* rh = args->rayhit;
    const unsigned N = args->N;
    RTCRayN* ray = RTCRayHitN_RayN(rh, N);
    RTCHitN* hit = RTCRayHitN_HitN(rh, N);
    for (unsigned i = c.first(args->primID); i < c.last(args->primID); ++i) {
        const CameraSphere s = c.spheres[i];
        for (unsigned k = 0; k < N; ++k) {
            if (!args->valid[k]) continue;
            const float dx = s.x - RTCRayN_org_x(ray, N, k), dy = s.y - RTCRayN_org_y(ray, N, k);
            const float disc = s.r * s.r - dx * dx - dy * dy;
            if (!(disc >= 0.0f)) continue;
            const float t = (s.z - RTCRayN_org_z(ray, N, k)) - std::sqrt(disc);
            if (t >= RTCRayN_tnear(ray, N, k) && t < RTCRayN_tfar(ray, N, k)) {
                RTCRayN_tfar(ray, N, k) = t;
                RTCHitN_primID(hit, N, k) = i;
                RTCHitN_geomID(hit, N, k) = args->geomID;
                RTCHitN_instID(hit, N, k, 0) = args->context->instID[0];
            }
        }
    }
}

void intersectSpheres(const RTCIntersectFunctionNArguments* args) {
    switch (args->N) {
        case 16: intersectPacket<RTCRayHit16, 16>(args); break;
        case 8: intersectPacket<RTCRayHit8, 8>(args); break;
        case 4: intersectPacket<RTCRayHit4, 4>(args); break;
        default: intersectAny(args); break;
    }
}

// Embree asks for an occlusion function too; nothing here casts shadow rays.
void occludedSpheres(const RTCOccludedFunctionNArguments*) {}

// `clusters` must outlive the scene.
RTCScene buildScene(RTCDevice device, const SceneDescription& scene, const Options& opt,
                    SphereClusters& clusters) {
    RTCScene rtc = rtcNewScene(device);
    rtcSetSceneBuildQuality(rtc, opt.quality);
    if (!scene.spheres.empty()) {
        RTCGeometry geom;
        const size_t n = scene.spheres.size();
        if (opt.geometry == GeometryKind::User) {
            geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
            clusters = {scene.spheres.data(), static_cast<unsigned>(n),
                        static_cast<unsigned>(opt.spheresPerPrimitive)};
            rtcSetGeometryUserPrimitiveCount(geom, clusters.primitives());
            rtcSetGeometryUserData(geom, &clusters);
            rtcSetGeometryBoundsFunction(geom, sphereBounds, nullptr);
            rtcSetGeometryIntersectFunction(geom, intersectSpheres);
            rtcSetGeometryOccludedFunction(geom, occludedSpheres);
        } else {
            // The float4 records are Embree's vertex format: shared, not copied.
            geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
            rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                       scene.spheres.data(), 0, sizeof(CameraSphere), n);
        }
        rtcSetGeometryBuildQuality(geom, opt.quality);
        rtcCommitGeometry(geom);
        rtcAttachGeometry(rtc, geom);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(rtc);
    return rtc;
}

// Renderer

class Renderer {
public:
    static constexpr int kBandRows = 16;  // rows rendered, then written, by one task

    Renderer(const SceneDescription& scene, const Options& opt, RTCScene rtc, double shift)
        : m_scene(scene), m_opt(opt), m_rtc(rtc), m_shift(shift) {
        const int w = opt.width, h = opt.height, s = std::max(w, h);
        // Camera-plane coordinates of the pixel centres: column i, row `row` from the top.
        m_px.resize(w);
        m_py.resize(h);
        for (int i = 0; i < w; ++i)
            m_px[i] = ((i + 0.5 + (s - w) / 2.0) / s - 0.5) * scene.camera.size;
        for (int row = 0; row < h; ++row) {
            const int j = h - 1 - row;  // j counts from the bottom
            m_py[row] = ((j + 0.5 + (s - h) / 2.0) / s - 0.5) * scene.camera.size;
        }
        m_depthScale = 255.0 / (opt.dmax - opt.dmin);
        if (!opt.output.empty()) m_color = std::make_unique<TgaStream>(opt.output, w, h);
        if (!opt.depthOutput.empty())
            m_depth = std::make_unique<TgaStream>(opt.depthOutput, w, h);
    }

    void run() {
        const int bands = (m_opt.height + kBandRows - 1) / kBandRows;
        tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1),
                          [&](const tbb::blocked_range<int>& r) {
                              // Embree asks for flush-to-zero and denormals-are-zero.
                              _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
                              _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
                              Band band(m_opt.width, kBandRows);
                              for (int k = r.begin(); k != r.end(); ++k) renderBand(band, k * kBandRows);
                          });
    }

    void close() {
        if (m_color) m_color->close();
        if (m_depth) m_depth->close();
    }

private:
    // One task's pixels: kBandRows rows of both images.
    struct Band {
        Band(int w, int rows) : color(size_t(w) * rows * 3), depth(size_t(w) * rows * 3) {}
        std::vector<uint8_t> color, depth;
    };

    void renderBand(Band& band, int row0) {
        const int rows = std::min(kBandRows, m_opt.height - row0);
        for (int r = 0; r < rows; r += 4) {
            if (m_opt.packet == 16) renderStrip16(band, row0, r, std::min(4, rows - r));
            else renderStrip1(band, row0, r, std::min(4, rows - r));
        }
        const size_t pixels = size_t(rows) * size_t(m_opt.width);
        const size_t first = size_t(row0) * size_t(m_opt.width);
        if (m_color) m_color->writePixels(band.color.data(), pixels, first);
        if (m_depth) m_depth->writePixels(band.depth.data(), pixels, first);
    }

    // Store one pixel of the band: row `r` of the band, column i. The depth is
    // recomputed in double from the sphere's float record.
    void shade(Band& band, int row0, int r, int i, unsigned geomID, unsigned primID) const {
        const size_t k = (size_t(r) * size_t(m_opt.width) + size_t(i)) * 3;
        uint8_t* c = band.color.data() + k;
        uint8_t* d = band.depth.data() + k;
        if (geomID == RTC_INVALID_GEOMETRY_ID) {
            c[0] = m_scene.background.b;
            c[1] = m_scene.background.g;
            c[2] = m_scene.background.r;
            d[0] = d[1] = d[2] = 0;
            return;
        }
        const BgrBytes& m = m_scene.materials[m_scene.sphereMaterial[primID]];
        c[0] = m.b;
        c[1] = m.g;
        c[2] = m.r;
        if (m_depth) {
            const CameraSphere& s = m_scene.spheres[primID];
            const double dx = s.x - m_px[i], dy = s.y - m_py[row0 + r];
            const double disc = double(s.r) * s.r - dx * dx - dy * dy;
            const double t = s.z - std::sqrt(std::max(disc, 0.0));
            const double v = (m_opt.dmax - t) * m_depthScale;
            d[0] = d[1] = d[2] = !(v > 0) ? 0 : v >= 255 ? 255 : static_cast<uint8_t>(v);
        }
    }

    // Packets of 16 rays over 4x4 pixels: band rows r .. r + rows - 1.
    void renderStrip16(Band& band, int row0, int r, int rows) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        const int w = m_opt.width;
        alignas(64) int valid[16];
        alignas(64) RTCRayHit16 rh;
        const float oz = static_cast<float>(-m_shift);
        for (int i0 = 0; i0 < w; i0 += 4) {
            for (int k = 0; k < 16; ++k) {
                const int i = i0 + (k & 3), dr = k >> 2;
                valid[k] = (i < w && dr < rows) ? -1 : 0;
                rh.ray.org_x[k] = static_cast<float>(m_px[std::min(i, w - 1)]);
                rh.ray.org_y[k] = static_cast<float>(m_py[row0 + r + std::min(dr, rows - 1)]);
                rh.ray.org_z[k] = oz;
                rh.ray.dir_x[k] = 0.0f;
                rh.ray.dir_y[k] = 0.0f;
                rh.ray.dir_z[k] = 1.0f;
                rh.ray.tnear[k] = 0.0f;
                rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
                rh.ray.time[k] = 0.0f;
                rh.ray.mask[k] = 0xffffffffu;
                rh.ray.id[k] = static_cast<unsigned>(k);
                rh.ray.flags[k] = 0;
                rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect16(valid, m_rtc, &context, &rh);
            for (int k = 0; k < 16; ++k)
                if (valid[k])
                    shade(band, row0, r + (k >> 2), i0 + (k & 3), rh.hit.geomID[k],
                          rh.hit.primID[k]);
        }
    }

    void renderStrip1(Band& band, int row0, int r, int rows) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        const int w = m_opt.width;
        for (int dr = 0; dr < rows; ++dr) {
            for (int i = 0; i < w; ++i) {
                RTCRayHit rh;
                rh.ray.org_x = static_cast<float>(m_px[i]);
                rh.ray.org_y = static_cast<float>(m_py[row0 + r + dr]);
                rh.ray.org_z = static_cast<float>(-m_shift);
                rh.ray.dir_x = 0.0f;
                rh.ray.dir_y = 0.0f;
                rh.ray.dir_z = 1.0f;
                rh.ray.tnear = 0.0f;
                rh.ray.tfar = std::numeric_limits<float>::infinity();
                rh.ray.time = 0.0f;
                rh.ray.mask = 0xffffffffu;
                rh.ray.id = 0;
                rh.ray.flags = 0;
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(m_rtc, &context, &rh);
                shade(band, row0, r + dr, i, rh.hit.geomID, rh.hit.primID);
            }
        }
    }

    const SceneDescription& m_scene;
    const Options& m_opt;
    RTCScene m_rtc;
    double m_shift;
    double m_depthScale = 1;
    std::vector<double> m_px, m_py;
    std::unique_ptr<TgaStream> m_color, m_depth;  // null when not asked for
};

}  // namespace

int main(int argc, char** argv) {
    const Options opt = parseOptions(argc, argv);
    // One pool for everything: our parallel loops and Embree's builder.
    tbb::global_control pool(tbb::global_control::max_allowed_parallelism,
                             static_cast<size_t>(opt.threads));

    // A scene beyond assignment 1 (a perspective camera, a mesh, a transform, a cylinder
    // or cone) goes to the world path, which is general where this file is specialised.
    if (embree_world::needsWorldReader(opt.input)) {
        embree_world::WorldOptions w;
        w.input = opt.input;
        w.output = opt.output;
        w.depthOutput = opt.depthOutput;
        w.width = opt.width;
        w.height = opt.height;
        w.dmin = opt.dmin;
        w.dmax = opt.dmax;
        w.threads = opt.threads;
        w.stats = opt.stats;
        w.sort = opt.sortSpheres;
        w.quality = opt.quality;
        w.spheres = opt.geometry == GeometryKind::User ? embree_world::SphereGeometry::User
                                                       : embree_world::SphereGeometry::SpherePoint;
        w.transforms = opt.transforms;
        w.quadrics = opt.quadrics;
        w.segments = opt.segments;
        embree_world::renderWorld(w);
        return 0;
    }

    auto t0 = std::chrono::steady_clock::now();
    SceneDescription scene = embree_baseline::readScene(opt.input, opt.threads);
    const double parseMs = msSince(t0);
    const double parseCpu = cpuMs();

    // Smallest shift that puts every sphere in front of every ray origin, plus a
    // margin so that no origin touches a sphere.
    const double behind = scene.farthestBehind, maxRadius = scene.largestRadius;
    const double shift = behind > -1e-3 * maxRadius
                             ? behind + 1e-3 * (maxRadius + std::fabs(behind))
                             : 0.0;

    t0 = std::chrono::steady_clock::now();
    if (opt.sortSpheres) embree_baseline::sortSpheresByMortonCode(scene);
    std::string config = "threads=" + std::to_string(opt.threads);
    if (const char* extra = std::getenv("EMBREE_BASELINE_CONFIG")) config += std::string(",") + extra;
    RTCDevice device = rtcNewDevice(config.c_str());
    if (!device) fail("rtcNewDevice failed");
    rtcSetDeviceErrorFunction(device, embreeError, nullptr);
    SphereClusters clusters;
    RTCScene rtc = buildScene(device, scene, opt, clusters);
    const double buildMs = msSince(t0);
    const double buildCpu = cpuMs();

    t0 = std::chrono::steady_clock::now();
    Renderer renderer(scene, opt, rtc, shift);
    renderer.run();
    const double renderMs = msSince(t0);
    const double renderCpu = cpuMs();

    t0 = std::chrono::steady_clock::now();
    renderer.close();
    const double writeMs = msSince(t0);
    const double writeCpu = cpuMs();

    if (opt.stats)
        std::fprintf(stderr,
                     "stats: parse_ms=%.1f build_ms=%.1f render_ms=%.1f write_ms=%.1f "
                     "rays=%lld spheres=%zu shift=%g\n",
                     parseMs, buildMs, renderMs, writeMs,
                     static_cast<long long>(opt.width) * opt.height, scene.spheres.size(),
                     shift);
    // Processor time (user + system, all threads) by phase: on a shared machine it
    // moves less than the wall time does.
    if (opt.stats)
        std::fprintf(stderr, "cpu: parse_ms=%.1f build_ms=%.1f render_ms=%.1f write_ms=%.1f\n",
                     parseCpu, buildCpu - parseCpu, renderCpu - buildCpu, writeCpu - renderCpu);
    // The process ends here: the operating system takes the memory back faster than
    // freeing the BVH and the images one by one would.
    std::fflush(nullptr);
    std::_Exit(0);
}
