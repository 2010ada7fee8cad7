#include "raytracer/image_diff.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace rt {

std::array<uint8_t, 3> differenceColour(int d) {
    // Stops at 0, 1/3, 2/3 and 1 of log(d) / log(255).
    static constexpr std::array<std::array<double, 3>, 4> kStops{{
        {0, 80, 255},    // blue
        {0, 255, 255},   // cyan
        {255, 255, 0},   // yellow
        {255, 0, 0},     // red
    }};
    const double s = std::log(std::clamp(d, 1, 255)) / std::log(255.0) * 3;
    const int k = std::min(2, static_cast<int>(s));
    const double f = s - k;
    std::array<uint8_t, 3> colour{};
    for (int c = 0; c < 3; ++c)
        colour[c] = static_cast<uint8_t>(std::lround(kStops[k][c] + f * (kStops[k + 1][c] - kStops[k][c])));
    return colour;
}

ImageDiff diffImages(const Image& rendered, const Image& reference) {
    if (rendered.width() != reference.width() || rendered.height() != reference.height())
        throw std::logic_error("diffImages: images of different sizes");
    ImageDiff diff;
    diff.pixels = static_cast<long long>(rendered.width()) * rendered.height();
    diff.picture = Image(rendered.width(), rendered.height());
    std::array<std::array<uint8_t, 3>, 256> colours{};
    for (int d = 1; d < 256; ++d) colours[d] = differenceColour(d);
    for (int y = 0; y < rendered.height(); ++y) {
        const uint8_t* a = rendered.row(y);
        const uint8_t* b = reference.row(y);
        uint8_t* out = diff.picture.row(y);
        for (int x = 0; x < rendered.width(); ++x, a += 3, b += 3, out += 3) {
            const int d = std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
            if (d == 0) {
                // A quarter of the brightness, lifted off black so dark areas keep their shape.
                const auto grey = static_cast<uint8_t>(24 + (a[0] + a[1] + a[2]) / 12);
                out[0] = out[1] = out[2] = grey;
            } else {
                ++diff.differingPixels;
                diff.largestDifference = std::max(diff.largestDifference, d);
                out[0] = colours[d][0];
                out[1] = colours[d][1];
                out[2] = colours[d][2];
            }
        }
    }
    return diff;
}

std::string describeDiff(const ImageDiff& diff) {
    return "diff: " + std::to_string(diff.differingPixels) + " of " + std::to_string(diff.pixels) +
           " pixels differ, largest difference " + std::to_string(diff.largestDifference) + " (of 255)\n";
}

}  // namespace rt
