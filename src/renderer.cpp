#include "raytracer/renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "raytracer/back_faces.h"
#include "raytracer/depth_origin.h"
#include "raytracer/exact.h"
#include "raytracer/image_bands.h"
#include "raytracer/ray_parameter.h"
#include "raytracer/robust.h"
#include "raytracer/shading.h"

namespace rt {

ScreenSample pixelSample(int i, int j, int width, int height) {
    const int64_t s = std::max(width, height);
    // The pixel's centre: x = (i + 1/2 + (S - W)/2) / S = (2i + 1 + S - W) / (2S).
    return ScreenSample{2 * int64_t{i} + 1 + s - width, 2 * int64_t{j} + 1 + s - height, 2 * s};
}

// q = 255 (dmax - t) / (dmax - dmin), as (dmax - t) * (255 / (dmax - dmin)) in Bounded
// arithmetic. The scale is computed from the exact decimals, not from their doubles: for a
// window narrower than the doubles' spacing (dmin 1, dmax 1.00000000000000001, or 10^15 and
// 10^15 + 0.5) the difference of the doubles is far off or even zero. mpq's get_d truncates,
// so the scale errs by less than 2u of itself.
DepthMapping::DepthMapping(const DepthRange& range, const DepthOrigin* origin)
    : m_dmax{range.dmax.value, kUnitRoundoff * std::fabs(range.dmax.value)},
      m_dmin{range.dmin.value, kUnitRoundoff * std::fabs(range.dmin.value)},
      m_singleDmax(static_cast<float>(range.dmax.value)),
      m_singleDmin(static_cast<float>(range.dmin.value)),
      m_exactDmax(exact::toRational(range.dmax)),
      m_exactDmin(exact::toRational(range.dmin)) {
    const exact::Rational exactScale = exact::Rational(255) / (m_exactDmax - m_exactDmin);
    const double scaleValue = exactScale.get_d();
    m_scale = Bounded{scaleValue, roundBoundUp(std::fabs(scaleValue) * 2 * kUnitRoundoff)};
    // The rounded methods keep rounding the way a renderer in doubles would.
    m_roundedScale = 255.0 / (range.dmax.value - range.dmin.value);
    if (origin) {
        m_origin = origin;
        m_dmaxFromOrigin = origin->offsetOf(m_exactDmax);
    }
    // scaled()'s bound. With S = m_scale, D = dmax's Bounded (or its offset from the origin)
    // and x the hit's, s = fl(D - x) is within u|s| + D.e + x.e of the exact D - x, and
    // q = fl(s S.v) within u|q| <= u (1 + u) |S.v| |s| of s S.v, so
    //   |q - exact| <= u|q| + |s| S.e + (|S.v| + S.e)(u|s| + D.e + x.e)
    //             <= (u(1 + u)|S.v| + S.e + u(|S.v| + S.e)) |s| + (|S.v| + S.e)(D.e + x.e)  =: E.
    // floor(fl(q - e)) <= floor(q - E) and floor(fl(q + e)) >= floor(q + E) hold once
    // e (1 - u) >= E + u|q|, that is for e >= (E + u(1 + u)|S.v||s|) / (1 - u); and the bound as
    // computed per pixel, (K1 + K2 x.e) + K3 |s|, has three roundings of non-negative terms on
    // any path, so it is at least (1 - u)^3 of its exact value. Hence each K is the exact
    // coefficient times (1 + 4u) / (1 - u)^4: with 3u >= 2u(1 + u) in K3, and two roundBoundUp
    // (each (1 + 8u), then 2^-1000 for underflow: the per-pixel products' included) over the few
    // roundings made here. Then lo == hi decides the byte; otherwise exactByte searches
    // [floor(q - e), floor(q + e)].
    const double sv = std::fabs(m_scale.value), se = m_scale.error;
    m_k2 = roundBoundUp(roundBoundUp(sv + se));
    m_k3 = roundBoundUp(roundBoundUp((3 * kUnitRoundoff * sv + se) + kUnitRoundoff * (sv + se)));
    m_k1 = roundBoundUp(roundBoundUp(m_k2 * m_dmax.error));
    m_k1FromOrigin = roundBoundUp(roundBoundUp(m_k2 * m_dmaxFromOrigin.error));
}

uint8_t DepthMapping::roundedByte(bool singlePrecision, const Hit& hit) const {
    // Single precision converts depth in single precision too, as such a renderer would.
    if (singlePrecision)
        return clampByte(255.0f * (m_singleDmax - static_cast<float>(hit.getT())) / (m_singleDmax - m_singleDmin));
    return clampByte((m_dmax.value - hit.getT()) * m_roundedScale);
}

uint8_t DepthMapping::exactByte(const Ray& ray, const Hit& hit, float tmin, Bounded q) const {
    int lo = clampByte(q.value - q.error);
    int hi = clampByte(q.value + q.error);
    // byte >= k  <=>  255 (dmax - t) / (dmax - dmin) >= k  <=>  t <= T_k (dmax > dmin) or
    // t >= T_k (dmax < dmin), with T_k = dmax - k (dmax - dmin) / 255. The byte is the
    // largest k in lo..hi for which that holds (it holds for lo): a binary search, since a
    // narrow window can leave all 256 bytes open.
    const exact::ExactRay exactRay = ray.context().exactSource->exactRay(ray.sample());
    const auto depth = hit.getObject()->exactDepth(exactRay, tmin);
    if (!depth) return clampByte(q.value);
    const int direction = m_exactDmax > m_exactDmin ? 1 : -1;
    while (lo < hi) {
        const int k = lo + (hi - lo + 1) / 2;
        const exact::Rational threshold = m_exactDmax - exact::Rational(k) * (m_exactDmax - m_exactDmin) / 255;
        if (exact::compare(exactRay, *depth, threshold) * direction <= 0)
            lo = k;
        else
            hi = k - 1;
    }
    return static_cast<uint8_t>(lo);
}

uint8_t depthByte(const Ray& ray, const Hit& hit, const DepthRange& range, float tmin) {
    return DepthMapping(range).byteOf(ray, hit, tmin);
}

namespace {

// Rows are handed out in bands of kBand; a camera whose rays are not parallel has its tiles of
// kTile x kBand pixels walk the BVH together (Group::intersectPacket): the same hits, a
// fraction of the walk.
constexpr int kBand = 8;
constexpr int kTile = 8;

struct Shared {
    alignas(64) std::atomic<int> nextBand{0};
    alignas(64) std::atomic<int> rowsDone{0};  // rendered, or abandoned after a failure
    // A worker that throws (out of memory in an exact fallback, a full disk) stops the others;
    // render rethrows its exception once every band is accounted for.
    std::mutex failureMutex;
    std::exception_ptr failure;
};

// What every worker reads, copied into its own frame.
struct Job {
    int w, h;
    float tmin;
    std::array<uint8_t, 3> background;
    Camera* camera;
    const RayContext* parallel;  // the camera's, if its rays are parallel: no virtual call
    Group* root;
    ImageBands* color;
    ImageBands* depth;
    ImageBands* normals;
    int colorRed, normalsRed;  // the byte of a pixel red goes to, 0 or 2 (ImageBands::redByte)
    const DepthMapping* depthMapping;
    FloatImage* rayParameter;
    const Shader* shader;
    bool needNormal;
    const Fog* fog;
    glm::dvec3 viewDirection;
    Shared* shared;
};

// Where one row's pixels go in each image (null: not rendered).
struct RowTargets {
    uint8_t* color;
    uint8_t* depth;
    uint8_t* normals;
    float* rayParameter;
};

// The same for the rows of one band: row y0's, the others each rowBytes (floats: w) further.
struct BandTargets {
    uint8_t* color;
    uint8_t* depth;
    uint8_t* normals;
    float* rayParameter;
    size_t rowBytes;
    int w;
    int y0;

    RowTargets row(int y) const {
        const size_t k = static_cast<size_t>(y - y0);
        return RowTargets{color ? color + k * rowBytes : nullptr, depth ? depth + k * rowBytes : nullptr,
                          normals ? normals + k * rowBytes : nullptr,
                          rayParameter ? rayParameter + k * static_cast<size_t>(w) : nullptr};
    }
};

// A flat pixel's colour and depth bytes (writePixel<true>), with what they need of the job
// copied out of it: a loop that makes one of these per band keeps the copies in registers,
// where fields read through the job would be loaded again after every byte store (a store
// through uint8_t* may alias anything).
struct FlatPixelWriter {
    explicit FlatPixelWriter(const Job& job)
        : background(job.background), red(job.colorRed), depthMapping(job.depthMapping), tmin(job.tmin) {}

    __attribute__((always_inline)) void write(const RowTargets& rows, int i, const Ray& ray, const Hit& hit,
                                              bool any) const {
        if (rows.color) {
            const std::array<uint8_t, 3>& c = any ? Shader::flatBytes(*hit.getMaterial()) : background;
            uint8_t* const p = rows.color + 3 * i;
            p[red] = c[0];
            p[1] = c[1];
            p[2 - red] = c[2];
        }
        if (rows.depth) {
            const uint8_t d = any ? depthMapping->byteOf(ray, hit, tmin) : 0;
            uint8_t* const p = rows.depth + 3 * i;
            p[0] = p[1] = p[2] = d;
        }
    }

    std::array<uint8_t, 3> background;
    int red;
    const DepthMapping* depthMapping;
    float tmin;
};

// Everything a pixel gets from its ray and nearest hit: colour, normal, depth, t. kFlat: the
// colour is the material's own (no lights, no back faces, no fog) and there is neither a
// normals image nor -t, so no normal and no exact hit is ever asked for; that is the flat
// orthographic course scenes at every pixel, and it is kept apart so that their loop carries
// nothing else. Inlined into both loops: as a call it cost about 4% of a flat orthographic
// render at 4096x4096 (scene1_05, measured side by side).
template <bool kFlat>
__attribute__((always_inline)) inline void writePixel(const Job& job, const RowTargets& rows, int i, const Ray& ray,
                                                      const Hit& hit, bool any) {
    if constexpr (kFlat) {
        FlatPixelWriter(job).write(rows, i, ray, hit, any);
    } else {
        glm::dvec3 normal(0.0);
        if (any && job.needNormal) normal = hit.getObject()->normalAt(ray, hit, job.tmin);
        LazyExactHit exactHit(ray, hit, job.tmin);  // worked out only if a byte needs it
        if (rows.color) {
            const std::array<uint8_t, 3> c =
                !any      ? job.background
                : job.fog ? job.fog->bytes(*job.shader, job.needNormal, ray, hit, normal, exactHit, job.viewDirection)
                : job.needNormal ? job.shader->colorBytes(ray, hit, normal, exactHit)
                                 : Shader::flatBytes(*hit.getMaterial());
            uint8_t* p = rows.color + 3 * i;
            p[job.colorRed] = c[0];
            p[1] = c[1];
            p[2 - job.colorRed] = c[2];
        }
        if (rows.normals) {
            const std::array<uint8_t, 3> n =
                any ? job.shader->normalBytes(ray, hit, normal, exactHit) : std::array<uint8_t, 3>{0, 0, 0};
            uint8_t* p = rows.normals + 3 * i;
            p[job.normalsRed] = n[0];
            p[1] = n[1];
            p[2 - job.normalsRed] = n[2];
        }
        if (rows.rayParameter)
            rows.rayParameter[i] = any ? rayParameterOf(ray, hit, job.tmin) : std::numeric_limits<float>::infinity();
        if (rows.depth) {
            const uint8_t d = any ? job.depthMapping->byteOf(ray, hit, job.tmin) : 0;
            rows.depth[3 * i] = rows.depth[3 * i + 1] = rows.depth[3 * i + 2] = d;
        }
    }
}

// One band of rays of a camera whose rays are parallel (or of a scene without objects), a
// pixel at a time.
template <bool kFlat>
void renderRows(const Job& job, const BandTargets& band, int y1) {
    for (int y = band.y0; y < y1; ++y) {
        const RowTargets rows = band.row(y);
        const int j = job.h - 1 - y;  // rows from the top; j counts from the bottom
        for (int i = 0; i < job.w; ++i) {
            const ScreenSample sample = pixelSample(i, j, job.w, job.h);
            const Ray ray = job.parallel ? parallelRay(*job.parallel, sample) : job.camera->generateRay(sample);
            Hit hit;
            const bool any = job.root && job.root->intersect(ray, hit, job.tmin);
            writePixel<kFlat>(job, rows, i, ray, hit, any);
        }
    }
}

// One band of a camera whose rays are not parallel, in tiles of kTile x kBand rays.
template <bool kFlat>
void renderTiles(const Job& job, const BandTargets& band, int y1, std::vector<Ray>& tileRays) {
    for (int x0 = 0; x0 < job.w; x0 += kTile) {
        const int x1 = std::min(job.w, x0 + kTile);
        tileRays.clear();
        ScreenSample samples[kTile * kBand];
        int count = 0;
        for (int y = band.y0; y < y1; ++y)
            for (int i = x0; i < x1; ++i) samples[count++] = pixelSample(i, job.h - 1 - y, job.w, job.h);
        job.camera->generateRays(samples, count, tileRays);  // the camera makes a tile's rays together
        const int n = static_cast<int>(tileRays.size());
        const Ray* rays[kTile * kBand];
        Hit hits[kTile * kBand];
        bool any[kTile * kBand];
        for (int k = 0; k < n; ++k) rays[k] = &tileRays[static_cast<size_t>(k)];
        job.root->intersectPacket(rays, hits, any, n, job.tmin);
        int k = 0;
        for (int y = band.y0; y < y1; ++y) {
            const RowTargets rows = band.row(y);
            for (int i = x0; i < x1; ++i, ++k) writePixel<kFlat>(job, rows, i, tileRays[static_cast<size_t>(k)], hits[k], any[k]);
        }
    }
}

// renderRows<true> for parallel rays and a scene with objects: the flat orthographic course
// scenes, where a 200x200 render is a few hundred thousand rays' worth of this loop and the
// process around it. The same rays, hits and bytes; what does not change along a row (the
// screen scale, v, the context's fields, the byte order) is worked out once, in locals the
// byte stores cannot alias, instead of at every pixel (measured: about a quarter of the
// loop's instructions, a division among them).
void renderParallelFlatRows(const Job& job, const BandTargets& band, int y1) {
    const RayContext& context = *job.parallel;
    const glm::dvec3 direction = context.parallel->direction;
    Group& root = *job.root;
    const FlatPixelWriter writer(job);
    const int w = job.w, h = job.h;
    const double scale = parallelRayScale(*context.parallel, pixelSample(0, 0, w, h).denominator);
    for (int y = band.y0; y < y1; ++y) {
        const RowTargets rows = band.row(y);
        const int j = h - 1 - y;  // rows from the top; j counts from the bottom
        const ScreenSample first = pixelSample(0, j, w, h);
        const double v = parallelRayCoordinate(first.yNumerator, first.denominator, scale);
        for (int i = 0; i < w; ++i) {
            const ScreenSample sample = pixelSample(i, j, w, h);
            const double u = parallelRayCoordinate(sample.xNumerator, sample.denominator, scale);
            const Ray ray(direction, context, sample, u, v);  // parallelRay's, term by term
            Hit hit;
            const bool any = root.intersect(ray, hit, writer.tmin);
            writer.write(rows, i, ray, hit, any);
        }
    }
}

template <bool kFlat>
void renderBand(const Job& job, const BandTargets& band, int y1, std::vector<Ray>& tileRays) {
    if (!job.parallel && job.root)
        renderTiles<kFlat>(job, band, y1, tileRays);
    else if (kFlat && job.parallel && job.root)
        renderParallelFlatRows(job, band, y1);
    else
        renderRows<kFlat>(job, band, y1);
}

// Each worker copies what it reads per pixel into its own frame: a worker's hot stack
// variables must not share a cache line with what the others read (measured: such false
// sharing, when the workers read the caller's job, made two threads slower than one in runs
// where the stack happened to align).
void work(const Job sharedJob, bool reportProgress) noexcept {
    const Job job = sharedJob;  // a copy in this thread's own frame
    Shared& counters = *job.shared;
    const bool flat = !job.needNormal && !job.fog && !job.normals && !job.rayParameter;
    int lastReported = -1;
    int y0 = 0, y1 = 0;  // the band held
    std::vector<Ray> tileRays;
    try {
        tileRays.reserve(kTile * kBand);
        for (;;) {
            y0 = counters.nextBand.fetch_add(kBand);
            if (y0 >= job.h) break;
            y1 = std::min(job.h, y0 + kBand);
            const BandTargets band{job.color ? job.color->band(y0, y1) : nullptr,
                                   job.depth ? job.depth->band(y0, y1) : nullptr,
                                   job.normals ? job.normals->band(y0, y1) : nullptr,
                                   job.rayParameter ? job.rayParameter->row(y0) : nullptr,
                                   3 * static_cast<size_t>(job.w), job.w, y0};
            if (flat)
                renderBand<true>(job, band, y1, tileRays);
            else
                renderBand<false>(job, band, y1, tileRays);
            // A chunk of rows this band completes goes to its file now, from this thread.
            if (job.color) job.color->bandDone(y0, y1);
            if (job.depth) job.depth->bandDone(y0, y1);
            if (job.normals) job.normals->bandDone(y0, y1);
            const int done = counters.rowsDone.fetch_add(y1 - y0) + (y1 - y0);
            y0 = y1 = 0;
            if (done == job.h) counters.rowsDone.notify_all();
            if (reportProgress) {
                const int percent = static_cast<int>(100LL * done / job.h);
                if (percent != lastReported) {
                    std::fprintf(stderr, "\rrendering: %3d%%", percent);
                    lastReported = percent;
                }
            }
        }
    } catch (...) {
        {
            const std::lock_guard lock(counters.failureMutex);
            if (!counters.failure) counters.failure = std::current_exception();
        }
        // No band is handed out from here on. What was not yet handed out, and this
        // worker's own band, count as done; the others finish the bands they hold.
        const int untaken = std::max(0, job.h - counters.nextBand.exchange(job.h));
        const int done = counters.rowsDone.fetch_add(untaken + (y1 - y0)) + untaken + (y1 - y0);
        if (done == job.h) counters.rowsDone.notify_all();
    }
}

}  // namespace

RenderedImages render(Scene& scene, const RenderSettings& settings, const ImageSinks& sinks) {
    const int w = settings.width;
    const int h = settings.height;
    RenderedImages images;
    // Each 8-bit image whole in images, or streamed to its sink as its rows are done.
    std::optional<ImageBands> color, depth, normals;
    auto bandsOf = [&](bool wanted, RowSink* sink, Image& whole, std::optional<ImageBands>& bands) {
        if (!wanted) return;
        if (sink) {
            bands.emplace(w, h, kBand, *sink);
        } else {
            whole = Image(w, h);
            bands.emplace(whole);
        }
    };
    bandsOf(settings.color, sinks.color, images.color, color);
    bandsOf(settings.depth.has_value(), sinks.depth, images.depth, depth);
    bandsOf(settings.normals, sinks.normals, images.normals, normals);
    if (settings.rayParameter) images.rayParameter = FloatImage(w, h);
    // Built once, before the threads share the group.
    if (scene.root) scene.root->prepare(scene.camera->generateRay(pixelSample(0, 0, w, h)).context());

    Camera& camera = *scene.camera;
    const float tmin = camera.getTMin();
    const std::array<uint8_t, 3> background = scene.background.bytes;

    // Rows are handed out in bands from a shared counter: the load balances itself and every
    // pixel is still a pure function of (i, j). The calling thread is one of the workers, and
    // it waits for the rows, not for the threads: on a virtual machine an idle CPU may take 0.3
    // to 4 ms to start a new thread, longer than a course scene takes to render. A helper that
    // starts after all bands are taken finds none and leaves; it touches nothing but the shared
    // counters, which it keeps alive itself.
    const auto shared = std::make_shared<Shared>();
    std::optional<DepthMapping> depthMapping;
    if (settings.depth)
        depthMapping.emplace(*settings.depth, scene.root ? scene.root->depthOrigin(camera.generateRay(pixelSample(0, 0, w, h)).context()) : nullptr);
    const Shader shader(scene.lights, scene.ambientLight, settings.shadeBack, settings.specularFix);
    const bool needNormal = settings.normals || (settings.color && shader.needsNormal(backFacesPossible(scene)));
    const Job job{w, h, tmin, background, &camera, camera.parallelRayContext(),
                  scene.root, color ? &*color : nullptr, depth ? &*depth : nullptr, normals ? &*normals : nullptr,
                  color ? color->redByte() : 0, normals ? normals->redByte() : 0,
                  depthMapping ? &*depthMapping : nullptr, settings.rayParameter ? &images.rayParameter : nullptr,
                  &shader, needNormal, scene.fog ? &*scene.fog : nullptr, camera.viewDirection(), shared.get()};
    const int threads = std::max(1, std::min(settings.threads, h));
    std::vector<std::thread> pool;
    try {
        pool.reserve(static_cast<size_t>(threads - 1));
        for (int t = 1; t < threads; ++t) {
            // Each helper holds the counters until it is done with them.
            pool.emplace_back([job, shared] { work(job, false); });
        }
    } catch (const std::exception&) {
        // No more threads to be had: the ones running (and this one) finish the image.
    }
    for (auto& t : pool) t.detach();
    work(job, settings.progress);
    for (int done = shared->rowsDone.load(); done < h; done = shared->rowsDone.load())
        shared->rowsDone.wait(done);
    if (shared->failure) std::rethrow_exception(shared->failure);
    if (settings.progress) std::fprintf(stderr, "\rrendering: 100%%\n");
    return images;
}

}  // namespace rt
