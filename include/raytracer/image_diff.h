#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "raytracer/image.h"

namespace rt {

// How a rendered image differs from a reference of the same size (-diff).
struct ImageDiff {
    long long pixels = 0;
    long long differingPixels = 0;  // pixels where any channel differs
    int largestDifference = 0;      // the largest difference of one channel, 0 to 255
    // Where they differ: a pixel that agrees is a dim grey of the render (the picture stays
    // recognisable), one that differs is differenceColour of its largest channel difference.
    Image picture;
};

// Compares the two, pixel by pixel. Both must have the same size.
ImageDiff diffImages(const Image& rendered, const Image& reference);

// The colour that marks a channel difference of d (1 to 255): blue for 1 through cyan and
// yellow to red for 255, on a logarithmic scale so that an off-by-one stands out as well as a
// wrong colour does.
std::array<uint8_t, 3> differenceColour(int d);

// The line -diff prints: "diff: N of P pixels differ, largest difference M (of 255)\n".
std::string describeDiff(const ImageDiff& diff);

}  // namespace rt
