// The OpenImageIO module's part for -t: images of 32-bit floats, one named channel.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "oiio_module_errors.h"
#include "raytracer/oiio_module.h"

namespace {

OIIO::ImageSpec floatSpec(int width, int height, const char* channelName) {
    OIIO::ImageSpec spec(width, height, 1, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {channelName};
    spec.z_channel = 0;  // what depth-aware tools (OpenEXR's Z) look for
    return spec;
}

// Opens out on an in-memory proxy; false if the format cannot be written so.
bool openInMemory(OIIO::ImageOutput& out, OIIO::Filesystem::IOVecOutput& proxy, const OIIO::ImageSpec& spec) {
    return out.supports("ioproxy") && out.set_ioproxy(&proxy) && out.open("memory", spec);
}

// Whether the opened out keeps 32-bit floats (PNG, say, would quietly make them 8 or 16-bit
// integers).
bool keepsFloats(const OIIO::ImageOutput& out) { return out.spec().format == OIIO::TypeDesc::FLOAT; }

}  // namespace

extern "C" __attribute__((visibility("default"))) int rt_oiio_supports_float(const char* extension) noexcept {
    try {
        const std::string ext = extension[0] == '.' ? extension + 1 : extension;
        auto out = OIIO::ImageOutput::create("x." + ext);
        if (!out) return 0;
        std::vector<unsigned char> bytes;
        OIIO::Filesystem::IOVecOutput proxy(bytes);
        if (!openInMemory(*out, proxy, floatSpec(1, 1, "Z"))) return 0;
        const bool keeps = keepsFloats(*out);
        // A pixel before closing, or some writers (libpng) complain on stderr of an empty image.
        const float pixel = 0;
        out->write_image(OIIO::TypeDesc::FLOAT, &pixel);
        out->close();
        return keeps ? 1 : 0;
    } catch (...) {
        return 0;
    }
}

extern "C" __attribute__((visibility("default"))) int rt_oiio_encode_float(
    const char* formatExtension, int width, int height, const char* channelName, const float* values,
    unsigned char** encoded, size_t* encodedSize, char* error, size_t errorSize) noexcept {
    *encoded = nullptr;
    *encodedSize = 0;
    const int status = rt::oiio::statusOf(
        [&] {
            auto out = OIIO::ImageOutput::create(std::string("x") + formatExtension);
            std::vector<unsigned char> bytes;
            OIIO::Filesystem::IOVecOutput proxy(bytes);
            if (!out || !openInMemory(*out, proxy, floatSpec(width, height, channelName)) || !keepsFloats(*out)) {
                rt::oiio::copyMessage("'" + std::string(formatExtension) + "' cannot hold 32-bit floats (use .exr)", error, errorSize);
                return 1;
            }
            if (!out->write_image(OIIO::TypeDesc::FLOAT, values) || !out->close()) {
                rt::oiio::copyMessage(out->geterror(), error, errorSize);
                return 1;
            }
            *encoded = static_cast<unsigned char*>(std::malloc(bytes.size() ? bytes.size() : 1));
            if (!*encoded) {
                rt::oiio::copyMessage("out of memory", error, errorSize);
                return 1;
            }
            std::memcpy(*encoded, bytes.data(), bytes.size());
            *encodedSize = bytes.size();
            return 0;
        },
        error, errorSize);
    if (status != 0) {
        std::free(*encoded);
        *encoded = nullptr;
        *encodedSize = 0;
    }
    return status;
}
