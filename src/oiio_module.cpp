// The only code that touches OpenImageIO at run time: a module the renderer opens on demand.
#include <OpenImageIO/imageio.h>

#include <cstring>
#include <memory>
#include <string>

#include "raytracer/oiio_module.h"

namespace {

void copyMessage(const std::string& message, char* error, size_t errorSize) {
    if (errorSize == 0) return;
    std::strncpy(error, message.c_str(), errorSize - 1);
    error[errorSize - 1] = '\0';
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int rt_oiio_supports(const char* extension) {
    // OpenImageIO knows a format by the extensions its plug-ins list.
    const std::string ext = extension[0] == '.' ? extension + 1 : extension;
    auto out = OIIO::ImageOutput::create("x." + ext);
    return out != nullptr ? 1 : 0;
}

extern "C" __attribute__((visibility("default"))) int rt_oiio_write(
    const char* path, const char* formatExtension, int width, int height,
    const unsigned char* rgb, char* error, size_t errorSize) {
    auto out = OIIO::ImageOutput::create(std::string("x") + formatExtension);
    if (!out) {
        copyMessage("no image format for '" + std::string(formatExtension) + "'", error, errorSize);
        return 1;
    }
    const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb) || !out->close()) {
        copyMessage(out->geterror(), error, errorSize);
        return 1;
    }
    return 0;
}
