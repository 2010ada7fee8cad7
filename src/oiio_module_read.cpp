// The OpenImageIO module's part for -diff: reading a reference image of any format it knows.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "oiio_module_errors.h"
#include "raytracer/oiio_module.h"

namespace {

int readRgb(const char* path, int width, int height, unsigned char* rgb, int* actualWidth,
            int* actualHeight, char* error, size_t errorSize) {
    // Colours as stored: OpenImageIO would otherwise multiply them by a PNG's alpha.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        // OpenImageIO's message already names the file; keep only why.
        std::string why = OIIO::geterror();
        rt::oiio::copyMessage(why.empty() ? "not an image OpenImageIO can read" : why, error, errorSize);
        return 1;
    }
    const OIIO::ImageSpec& spec = in->spec();
    *actualWidth = spec.width;
    *actualHeight = spec.height;
    if (spec.width != width || spec.height != height) return 2;
    const int channels = std::min(spec.nchannels, 3);
    if (channels < 1) {
        rt::oiio::copyMessage("the image has no channels", error, errorSize);
        return 1;
    }
    const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
    std::vector<unsigned char> read(pixels * static_cast<size_t>(channels));
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, read.data())) {
        rt::oiio::copyMessage(in->geterror(), error, errorSize);
        return 1;
    }
    // Grey (and grey with alpha) on all three channels.
    for (size_t p = 0; p < pixels; ++p)
        for (int c = 0; c < 3; ++c)
            rgb[3 * p + static_cast<size_t>(c)] = read[p * static_cast<size_t>(channels) + static_cast<size_t>(channels == 3 ? c : 0)];
    return 0;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int rt_oiio_read_rgb(
    const char* path, int width, int height, unsigned char* rgb, int* actualWidth, int* actualHeight,
    char* error, size_t errorSize) noexcept {
    return rt::oiio::statusOf(
        [&] { return readRgb(path, width, height, rgb, actualWidth, actualHeight, error, errorSize); }, error,
        errorSize);
}
