#pragma once

#include <optional>

#include "raytracer/image.h"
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
    int threads = 1;
    bool progress = false;  // report progress on stderr
};

struct RenderedImages {
    Image color;  // empty unless settings.color
    Image depth;  // empty unless settings.depth
};

// The screen sample of pixel (i, j), j counted from the bottom row: the pixel's corner
// ((i + (S - W)/2) / S, (j + (S - H)/2) / S) with S = max(W, H), as exact fractions.
ScreenSample pixelSample(int i, int j, int width, int height);

// The depth byte int(255 (dmax - t) / (dmax - dmin)), clamped to 0..255, decided exactly.
uint8_t depthByte(const Ray& ray, const Hit& hit, const DepthRange& range, float tmin);

// Casts one ray per pixel through the scene's camera. Each pixel depends on nothing but its
// coordinates, so the images are the same whatever the number of threads.
RenderedImages render(Scene& scene, const RenderSettings& settings);

}  // namespace rt
