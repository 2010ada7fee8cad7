#include "raytracer/float_image_output.h"

#include <sys/stat.h>

#include "raytracer/diagnostics.h"
#include "raytracer/image_output.h"
#include "raytracer/oiio_module.h"

namespace rt {

FloatImageDestination::FloatImageDestination(const std::string& path) : m_extension(lowerExtensionOf(path)) {
    if (m_extension.empty())
        throw cannotWrite(path, "no file extension to choose an image format by (use .exr)");
    // The 8-bit formats everyone knows are refused without loading OpenImageIO (~200 ms); the
    // rest are asked of it.
    static constexpr const char* kEightBitOnly[] = {".png", ".jpg", ".jpeg", ".jpe", ".jfif", ".jif", ".gif",
                                                    ".bmp", ".webp", ".ico", ".ppm", ".pgm", ".pbm", ".pnm"};
    for (const char* eightBit : kEightBitOnly)
        if (m_extension == eightBit)
            throw cannotWrite(path, "'" + m_extension + "' is not a format OpenImageIO writes 32-bit floats in (use .exr)");
    std::string error;
    const auto supportsFloat = reinterpret_cast<RtOiioSupportsFloatFn>(oiioFunction("rt_oiio_supports_float", error));
    if (!supportsFloat) throw cannotWrite(path, error);
    if (!supportsFloat(m_extension.c_str()))
        throw cannotWrite(path, "'" + m_extension + "' is not a format OpenImageIO writes 32-bit floats in (use .exr)");
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw cannotWrite(path, "Is a directory");
    m_file = std::make_unique<OutputFile>(path, m_extension);
}

FloatImageDestination::~FloatImageDestination() = default;

void FloatImageDestination::write(const FloatImage& image, const char* channelName) {
    std::string error;
    const auto encode = reinterpret_cast<RtOiioEncodeFloatFn>(oiioFunction("rt_oiio_encode_float", error));
    if (!encode) throw cannotWrite(m_file->path(), error);
    char message[512] = "";
    unsigned char* encoded = nullptr;
    size_t size = 0;
    if (encode(m_extension.c_str(), image.width(), image.height(), channelName, image.data(), &encoded, &size,
               message, sizeof message) != 0)
        throw cannotWrite(m_file->path(), message);
    std::unique_ptr<unsigned char, RtOiioFreeFn> owned(encoded, oiioFree());
    m_file->write(owned.get(), size);
}

}  // namespace rt
