#include "raytracer/tga_writer.h"

#include <array>
#include <stdexcept>
#include <vector>

namespace rt {

void writeTga(const Image& image, OutputFile& file) {
    const int w = image.width();
    const int h = image.height();
    if (w < 1 || h < 1 || w > kMaxTgaDimension || h > kMaxTgaDimension)
        throw std::invalid_argument("a TGA image is 1 to 65535 pixels wide and high");
    std::array<uint8_t, 18> header{};
    header[2] = 2;  // uncompressed true-colour
    header[12] = static_cast<uint8_t>(w & 0xff);
    header[13] = static_cast<uint8_t>(w >> 8);
    header[14] = static_cast<uint8_t>(h & 0xff);
    header[15] = static_cast<uint8_t>(h >> 8);
    header[16] = 24;
    header[17] = 0x20;  // top-left origin
    file.write(header.data(), header.size());

    // Swizzle to BGR through a buffer of at most 256 KiB, sized to the image: few system
    // calls, and no more fresh pages to fault in than the image needs.
    const size_t rowBytes = static_cast<size_t>(w) * 3;
    const int rowsPerChunk = std::min(h, static_cast<int>(std::max<size_t>(1, (256u << 10) / rowBytes)));
    std::vector<uint8_t> chunk(rowBytes * static_cast<size_t>(rowsPerChunk));
    for (int y0 = 0; y0 < h; y0 += rowsPerChunk) {
        const int rows = std::min(rowsPerChunk, h - y0);
        for (int y = 0; y < rows; ++y) {
            const uint8_t* src = image.row(y0 + y);
            uint8_t* dst = chunk.data() + static_cast<size_t>(y) * rowBytes;
            for (size_t x = 0; x < rowBytes; x += 3) {
                dst[x] = src[x + 2];
                dst[x + 1] = src[x + 1];
                dst[x + 2] = src[x];
            }
        }
        file.write(chunk.data(), rowBytes * static_cast<size_t>(rows));
    }
}

}  // namespace rt
