#pragma once

#include <optional>

#include "raytracer/exact.h"
#include "raytracer/float_image.h"
#include "raytracer/hit.h"
#include "raytracer/image.h"
#include "raytracer/image_bands.h"
#include "raytracer/ray.h"
#include "raytracer/robust.h"
#include "raytracer/scene.h"
#include "raytracer/scene_number.h"

namespace rt {

struct DepthRange {
    SceneNumber dmin;  // shown white
    SceneNumber dmax;  // shown black
};

struct RenderSettings {
    int width = 0;
    int height = 0;
    bool color = true;
    std::optional<DepthRange> depth;  // no depth image (nor its work) without it
    bool rayParameter = false;        // the hit's t as floats (rayParameterOf), +inf on a miss
    bool normals = false;             // the normals image
    bool shadeBack = false;           // shade back faces (flipped) instead of painting them black
    bool specularFix = false;         // the specular term times max(N.L, 0) (shading.h)
    int threads = 1;
    bool progress = false;  // report progress on stderr
};

struct RenderedImages {
    Image color;  // empty unless settings.color
    Image depth;  // empty unless settings.depth
    FloatImage rayParameter;  // empty unless settings.rayParameter
    Image normals;  // empty unless settings.normals
};

// The screen sample of pixel (i, j), j counted from the bottom row: the pixel's centre
// ((i + 1/2 + (S - W)/2) / S, (j + 1/2 + (S - H)/2) / S) with S = max(W, H), as exact
// fractions (the course's official images sample centres; COURSE.md section 1).
ScreenSample pixelSample(int i, int j, int width, int height);

// The depth byte int(255 (dmax - t) / (dmax - dmin)), clamped to 0..255, decided exactly.
uint8_t depthByte(const Ray& ray, const Hit& hit, const DepthRange& range, float tmin);

// depthByte for many pixels: what it needs of the range is worked out once.
class DepthMapping {
public:
    // origin: the depth origin of the hits that will be asked about, if any (the scene's plane
    // grid's: Group::depthOrigin); their bytes are then worked out from offsets to it.
    explicit DepthMapping(const DepthRange& range, const DepthOrigin* origin = nullptr);
    // Inline for the common case of the exact method, where the bounds decide the byte.
    uint8_t byteOf(const Ray& ray, const Hit& hit, float tmin) const {
        const RayContext& ctx = ray.context();
        if (!ctx.arithmetic.exact || !ctx.exactSource)
            return roundedByte(ctx.arithmetic.singlePrecision, hit);
        // The byte lies in [floor(q - e), floor(q + e)] clamped; the bounds usually agree.
        const Bounded q = scaled(hit);
        const uint8_t lo = clampByte(q.value - q.error);
        if (lo == clampByte(q.value + q.error)) return lo;
        return exactByte(ray, hit, tmin, q);
    }

private:
    // floor(v) clamped to 0..255 (truncation is floor for v >= 0; NaN gives 0).
    static uint8_t clampByte(double v) {
        if (!(v >= 0)) return 0;
        if (v >= 255) return 255;
        return static_cast<uint8_t>(v);
    }
    // q = 255 (dmax - t) / (dmax - dmin) as q = (D - x) scale, with D - x = dmax - t or, for a
    // hit measured from the depth origin, (dmax - origin) - (t - origin); and a bound e on its
    // error large enough that floor(q - e) and floor(q + e), each rounded, bracket the exact
    // byte. e = (K1 + K2 x.error) + K3 |D - x|, three constants (the constructor derives them):
    // a third of the operations of carrying the bound through the subtraction and the product.
    Bounded scaled(const Hit& hit) const {
        const bool fromOrigin = m_origin && hit.getDepthOrigin() == m_origin;
        // An offset only from the origin the constants were derived for; from any other (or none) t.
        const Bounded x = fromOrigin ? hit.getDepthOffset() : Bounded{hit.getT(), hit.getTError()};
        const double s = (fromOrigin ? m_dmaxFromOrigin.value : m_dmax.value) - x.value;
        const double error = ((fromOrigin ? m_k1FromOrigin : m_k1) + m_k2 * x.error) + m_k3 * std::fabs(s);
        return Bounded{s * m_scale.value, error};
    }
    // The byte as arithmetic that is not exact rounds it.
    uint8_t roundedByte(bool singlePrecision, const Hit& hit) const;
    // The byte in floor(q - e)..floor(q + e) that exact arithmetic picks, q = scaled(hit).
    uint8_t exactByte(const Ray& ray, const Hit& hit, float tmin, Bounded q) const;

    Bounded m_dmax, m_dmin;
    float m_singleDmax, m_singleDmin;  // for the single-precision methods
    exact::Rational m_exactDmax, m_exactDmin;
    Bounded m_scale;          // 255 / (dmax - dmin) of the exact decimals, rounded
    double m_roundedScale;    // 255 / (dmax - dmin) of their doubles, for the rounded methods
    const DepthOrigin* m_origin = nullptr;
    Bounded m_dmaxFromOrigin;  // dmax - origin
    double m_k1 = 0.0, m_k1FromOrigin = 0.0, m_k2 = 0.0, m_k3 = 0.0;  // scaled()'s error bound
};

// Where render() puts each 8-bit image: by default whole in RenderedImages; an image given a
// sink here goes to it instead, band by band as its rows are done (ImageBands), in the
// sink's channel order, and is left empty in RenderedImages. The sinks outlive the call.
struct ImageSinks {
    RowSink* color = nullptr;
    RowSink* depth = nullptr;
    RowSink* normals = nullptr;
};

// Casts one ray per pixel through the scene's camera. Each pixel depends on nothing but its
// coordinates, so the images are the same whatever the number of threads. Throws what a
// worker threw (std::bad_alloc, a sink's InputError) once every band is accounted for.
RenderedImages render(Scene& scene, const RenderSettings& settings, const ImageSinks& sinks = {});

}  // namespace rt
