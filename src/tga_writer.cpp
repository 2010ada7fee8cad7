#include "raytracer/tga_writer.h"

#include <array>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace rt {

namespace {

// Byte by byte: only a whole image is swapped (writeTga); the renderer writes the rows a
// TgaRowWriter takes in B, G, R order already. (A 16-byte SSSE3 shuffle is faster, but asking
// the processor whether it has one, __builtin_cpu_supports, costs every run several cpuid
// instructions at start-up, each a trap to the hypervisor on a virtual machine.)
void swapRedAndBlue(const uint8_t* src, uint8_t* dst, size_t n) {
    for (size_t x = 0; x < n; x += 3) {
        dst[x] = src[x + 2];
        dst[x + 1] = src[x + 1];
        dst[x + 2] = src[x];
    }
}

void checkTgaSize(int w, int h) {
    if (w < 1 || h < 1 || w > kMaxTgaDimension || h > kMaxTgaDimension)
        throw std::invalid_argument("a TGA image is 1 to 65535 pixels wide and high");
}

void fillTgaHeader(int w, int h, uint8_t* header) {
    std::memset(header, 0, kTgaHeaderBytes);
    header[2] = 2;  // uncompressed true-colour
    header[12] = static_cast<uint8_t>(w & 0xff);
    header[13] = static_cast<uint8_t>(w >> 8);
    header[14] = static_cast<uint8_t>(h & 0xff);
    header[15] = static_cast<uint8_t>(h >> 8);
    header[16] = 24;
    header[17] = 0x20;  // top-left origin
}

}  // namespace

void writeTga(const Image& image, OutputFile& file) {
    const int w = image.width();
    const int h = image.height();
    checkTgaSize(w, h);
    std::array<uint8_t, kTgaHeaderBytes> header;
    fillTgaHeader(w, h, header.data());
    file.write(header.data(), header.size());

    // Swizzle to BGR through a buffer of at most 32 KiB, sized to the image: few system calls,
    // and few fresh pages to fault in (a write costs about what faulting in two pages does).
    const size_t rowBytes = static_cast<size_t>(w) * 3;
    const int rowsPerChunk = std::min(h, static_cast<int>(std::max<size_t>(1, (32u << 10) / rowBytes)));
    std::vector<uint8_t> chunk(rowBytes * static_cast<size_t>(rowsPerChunk));
    for (int y0 = 0; y0 < h; y0 += rowsPerChunk) {
        const int rows = std::min(rowsPerChunk, h - y0);
        for (int y = 0; y < rows; ++y) {
            const uint8_t* src = image.row(y0 + y);
            uint8_t* dst = chunk.data() + static_cast<size_t>(y) * rowBytes;
            swapRedAndBlue(src, dst, rowBytes);
        }
        file.write(chunk.data(), rowBytes * static_cast<size_t>(rows));
    }
}

TgaRowWriter::TgaRowWriter(OutputFile& file, int width, int height)
    : m_file(file), m_width(width), m_height(height) {
    checkTgaSize(width, height);
}

void TgaRowWriter::takeRows(int y0, int rows, uint8_t* pixels) {
    const size_t rowBytes = static_cast<size_t>(m_width) * 3;
    const size_t bytes = rowBytes * static_cast<size_t>(rows);
    if (y0 == 0) {
        fillTgaHeader(m_width, m_height, pixels - kTgaHeaderBytes);
        m_file.writeAt(pixels - kTgaHeaderBytes, kTgaHeaderBytes + bytes, 0);
    } else {
        m_file.writeAt(pixels, bytes, kTgaHeaderBytes + static_cast<uint64_t>(y0) * rowBytes);
    }
    m_rowsTaken.fetch_add(rows);
}

}  // namespace rt
