// The only code that touches OpenImageIO at run time: a module the renderer opens on demand.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <cstring>
#include <vector>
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

extern "C" __attribute__((visibility("default"))) int rt_oiio_supports(const char* extension) noexcept {
    try {
        // OpenImageIO knows a format by the extensions its plug-ins list.
        const std::string ext = extension[0] == '.' ? extension + 1 : extension;
        auto out = OIIO::ImageOutput::create("x." + ext);
        return out != nullptr ? 1 : 0;
    } catch (...) {
        return 0;
    }
}

namespace {

// Encodes into memory where the format allows it: then the caller writes the bytes itself and
// sees every failed write (some of OpenImageIO's writers ignore a full disk, and libjpeg's
// calls exit()). Other formats are written to path by OpenImageIO and read back to check.
int encode(const char* path, const char* formatExtension, int width, int height,
           const unsigned char* rgb, unsigned char** encoded, size_t* encodedSize, char* error,
           size_t errorSize) {
    *encoded = nullptr;
    *encodedSize = 0;
    auto out = OIIO::ImageOutput::create(std::string("x") + formatExtension);
    if (!out) {
        copyMessage("no image format for '" + std::string(formatExtension) + "'", error, errorSize);
        return 1;
    }
    const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    if (out->supports("ioproxy")) {
        std::vector<unsigned char> bytes;
        OIIO::Filesystem::IOVecOutput proxy(bytes);
        if (!out->set_ioproxy(&proxy) || !out->open(path, spec) ||
            !out->write_image(OIIO::TypeDesc::UINT8, rgb) || !out->close()) {
            copyMessage(out->geterror(), error, errorSize);
            return 1;
        }
        *encoded = static_cast<unsigned char*>(std::malloc(bytes.size() ? bytes.size() : 1));
        if (!*encoded) {
            copyMessage("out of memory", error, errorSize);
            return 1;
        }
        std::memcpy(*encoded, bytes.data(), bytes.size());
        *encodedSize = bytes.size();
        return 0;
    }
    if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb) || !out->close()) {
        copyMessage(out->geterror(), error, errorSize);
        return 1;
    }
    // Read it back: a writer that lost bytes to a full disk leaves a file that does not read.
    auto in = OIIO::ImageInput::open(path);
    std::vector<unsigned char> check(static_cast<size_t>(width) * height * 3);
    if (!in || in->spec().width != width || in->spec().height != height ||
        !in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, check.data())) {
        copyMessage("the written file does not read back" +
                        (in ? ": " + in->geterror() : ": " + OIIO::geterror()),
                    error, errorSize);
        return 1;
    }
    return 0;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int rt_oiio_encode(
    const char* path, const char* formatExtension, int width, int height,
    const unsigned char* rgb, unsigned char** encoded, size_t* encodedSize, char* error,
    size_t errorSize) noexcept {
    try {
        return encode(path, formatExtension, width, height, rgb, encoded, encodedSize, error, errorSize);
    } catch (const std::bad_alloc&) {
        copyMessage("out of memory", error, errorSize);
    } catch (const std::exception& e) {
        copyMessage(e.what(), error, errorSize);
    } catch (...) {
        copyMessage("OpenImageIO failed", error, errorSize);
    }
    if (*encoded) std::free(*encoded);
    *encoded = nullptr;
    *encodedSize = 0;
    return 1;
}

extern "C" __attribute__((visibility("default"))) void rt_oiio_free(unsigned char* encoded) {
    std::free(encoded);
}
