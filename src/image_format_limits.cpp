#include "raytracer/image_format_limits.h"

#include <array>
#include <string_view>

namespace rt {

namespace {

struct FormatLimit {
    std::string_view extensions;  // space-separated, each with its dot
    std::string_view format;      // as the message names it
    int maxDimension;             // 0: refused whatever the size
    std::string_view why;         // for a refused format
};

// Measured with OpenImageIO 2.4.7 (Debian bookworm): the largest width and height each
// writer accepts (and its reader reads back).
constexpr std::array<FormatLimit, 9> kLimits{{
    {".jpg .jpe .jpeg .jif .jfif .jfi", "JPEG", 65500, ""},  // libjpeg's JPEG_MAX_DIMENSION
    {".webp", "WebP", 16383, ""},                            // the WebP bitstream's 14 bits
    {".avif", "AVIF", 32768, ""},                            // libheif's reading limit
    {".iff .z", "IFF", 8192, ""},
    {".rla", "RLA", 32768, ""},
    {".sgi .rgb .rgba .bw .int .inta", "SGI", 65534, ""},
    {".ico", "ICO", 0,
     "OpenImageIO's ICO writer corrupts memory at most image widths (and ICO holds at most 256x256)"},
    {".term", "term", 0, "'.term' draws the image on the terminal: it is not an image file format"},
    {".null .nul .zfile", "", 0, "OpenImageIO cannot write an RGB image file in this format"},
}};

bool listed(std::string_view list, std::string_view extension) {
    for (size_t start = 0; start < list.size();) {
        size_t end = list.find(' ', start);
        if (end == std::string_view::npos) end = list.size();
        if (list.substr(start, end - start) == extension) return true;
        start = end + 1;
    }
    return false;
}

}  // namespace

std::string formatRefusal(const std::string& extension, int width, int height) {
    for (const FormatLimit& limit : kLimits) {
        if (!listed(limit.extensions, extension)) continue;
        if (limit.maxDimension == 0) return std::string(limit.why);
        if (width > limit.maxDimension || height > limit.maxDimension)
            return "a " + std::string(limit.format) + " image is at most " + std::to_string(limit.maxDimension) +
                   " pixels wide and high, not " + std::to_string(width) + "x" + std::to_string(height);
        return "";
    }
    return "";
}

}  // namespace rt
