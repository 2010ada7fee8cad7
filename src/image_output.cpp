#include "raytracer/image_output.h"

#include <algorithm>
#include <cctype>
#include <dlfcn.h>
#include <limits.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"
#include "raytracer/image_format_limits.h"
#include "raytracer/oiio_module.h"
#include "raytracer/tga_writer.h"

namespace rt {

namespace {

std::string lowerExtensionOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

// The module lives beside the executable (or where RAYTRACER_OIIO_MODULE says).
struct Module {
    RtOiioSupportsFn supports = nullptr;
    RtOiioEncodeFn encode = nullptr;
    RtOiioFreeFn release = nullptr;
    std::string error;
};

const Module& oiioModule() {
    static const Module module = [] {
        Module m;
        std::string path;
        if (const char* env = std::getenv("RAYTRACER_OIIO_MODULE")) {
            path = env;
        } else {
            char exe[PATH_MAX];
            const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
            if (n > 0) {
                exe[n] = '\0';
                path = exe;
                path = path.substr(0, path.rfind('/') + 1);
            }
            path += RAYTRACER_OIIO_MODULE_NAME;
        }
        void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            m.error = "formats other than TGA need the OpenImageIO module, which failed to load: " +
                      std::string(::dlerror());
            return m;
        }
        m.supports = reinterpret_cast<RtOiioSupportsFn>(::dlsym(handle, "rt_oiio_supports"));
        m.encode = reinterpret_cast<RtOiioEncodeFn>(::dlsym(handle, "rt_oiio_encode"));
        m.release = reinterpret_cast<RtOiioFreeFn>(::dlsym(handle, "rt_oiio_free"));
        if (!m.supports || !m.encode || !m.release) m.error = "the OpenImageIO module '" + path + "' is incomplete";
        return m;
    }();
    return module;
}

}  // namespace

void checkImageFitsFormat(const std::string& path, int width, int height) {
    const std::string why = formatRefusal(lowerExtensionOf(path), width, height);
    if (!why.empty()) throw cannotWrite(path, why);
}

ImageDestination::ImageDestination(const std::string& path) {
    const std::string ext = lowerExtensionOf(path);
    m_isTga = ext == ".tga";
    if (!m_isTga) {
        if (ext.empty())
            throw cannotWrite(path, "no file extension to choose an image format by (use .tga)");
        const Module& module = oiioModule();
        if (!module.error.empty()) throw cannotWrite(path, module.error);
        if (!module.supports(ext.c_str()))
            throw cannotWrite(path, "unknown image format '" + ext + "'");
    }
    m_file = std::make_unique<OutputFile>(path, m_isTga ? "" : ext);
}

ImageDestination::~ImageDestination() = default;

void ImageDestination::write(const Image& image) {
    if (m_isTga) {
        writeTga(image, *m_file);
    } else {
        const Module& module = oiioModule();
        char error[512] = "";
        const std::string ext = lowerExtensionOf(m_file->path());
        unsigned char* encoded = nullptr;
        size_t size = 0;
        if (module.encode(m_file->temporaryPath().c_str(), ext.c_str(), image.width(),
                          image.height(), image.data(), &encoded, &size, error, sizeof error) != 0)
            throw cannotWrite(m_file->path(), error);
        if (encoded) {
            // Our own writes, so a full disk is seen (OutputFile::write throws).
            std::unique_ptr<unsigned char, RtOiioFreeFn> owned(encoded, module.release);
            m_file->write(owned.get(), size);
        } else {
            m_file->closeForExternalWriter();
        }
    }
}

}  // namespace rt
