#include "raytracer/image_output.h"

#include <algorithm>
#include <cctype>
#include <dlfcn.h>
#include <stdexcept>
#include <unistd.h>
#include <vector>

#include "raytracer/diagnostics.h"
#include "raytracer/executable_folder.h"
#include "raytracer/image_format_limits.h"
#include "raytracer/oiio_module.h"
#include "raytracer/tga_writer.h"

namespace rt {

std::string lowerExtensionOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

namespace {

// Where the module may be, in order: where RAYTRACER_OIIO_MODULE says; beside the executable
// (the build tree); or, for an installed copy, in <prefix>/lib/raytracer/ with the executable
// in <prefix>/bin/ (RAYTRACER_OIIO_MODULE_INSTALL_DIR, relative to the executable's folder).
// The first that exists is loaded, so that installed copies need nothing on any search path.
std::vector<std::string> moduleCandidates() {
    if (const char* env = std::getenv("RAYTRACER_OIIO_MODULE")) return {env};
    const std::string folder = executableFolder();
    return {folder + RAYTRACER_OIIO_MODULE_NAME,
            folder + RAYTRACER_OIIO_MODULE_INSTALL_DIR "/" RAYTRACER_OIIO_MODULE_NAME};
}

std::string modulePath() {
    const std::vector<std::string> candidates = moduleCandidates();
    for (const std::string& path : candidates)
        if (::access(path.c_str(), F_OK) == 0) return path;
    return candidates.front();  // dlopen says what is wrong with it
}

struct Module {
    RtOiioSupportsFn supports = nullptr;
    RtOiioEncodeFn encode = nullptr;
    RtOiioFreeFn release = nullptr;
    void* handle = nullptr;  // for oiioFunction
    std::string error;
};

// The dynamic section of a dynamically linked executable; absent (null) from a static one,
// which cannot load the module (main.cpp hands such runs to the dynamic build first).
extern "C" [[gnu::weak]] const char _DYNAMIC[];

const Module& oiioModule() {
    static const Module module = [] {
        Module m;
        if (_DYNAMIC == nullptr) {
            m.error = "formats other than TGA need the OpenImageIO module, which a statically linked renderer cannot load";
            return m;
        }
        const std::string path = modulePath();
        void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            m.error = "formats other than TGA need the OpenImageIO module, which failed to load: " +
                      std::string(::dlerror());
            return m;
        }
        m.handle = handle;
        m.supports = reinterpret_cast<RtOiioSupportsFn>(::dlsym(handle, "rt_oiio_supports"));
        m.encode = reinterpret_cast<RtOiioEncodeFn>(::dlsym(handle, "rt_oiio_encode"));
        m.release = reinterpret_cast<RtOiioFreeFn>(::dlsym(handle, "rt_oiio_free"));
        if (!m.supports || !m.encode || !m.release) m.error = "the OpenImageIO module '" + path + "' is incomplete";
        return m;
    }();
    return module;
}

}  // namespace

void* oiioFunction(const char* name, std::string& error) {
    const Module& module = oiioModule();
    if (!module.error.empty()) {
        error = module.error;
        return nullptr;
    }
    void* function = ::dlsym(module.handle, name);
    if (!function) error = "the OpenImageIO module has no " + std::string(name);
    return function;
}

RtOiioFreeFn oiioFree() {
    std::string error;
    return reinterpret_cast<RtOiioFreeFn>(oiioFunction("rt_oiio_free", error));
}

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

RowSink* ImageDestination::rowSink(int width, int height) {
    if (!m_isTga) return nullptr;
    m_rows = std::make_unique<TgaRowWriter>(*m_file, width, height);
    return m_rows.get();
}

void ImageDestination::write(const Image& image) {
    if (m_rows) {
        if (!m_rows->complete()) throw std::logic_error("'" + m_file->path() + "': not every row was rendered");
    } else if (m_isTga) {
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
