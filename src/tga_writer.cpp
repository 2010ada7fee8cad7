#include "raytracer/tga_writer.h"

#include <array>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace rt {

namespace {

// src and dst may be the same (TgaRowWriter swaps in place).
void swapRedAndBlueBytewise(const uint8_t* src, uint8_t* dst, size_t n) {
    for (size_t x = 0; x < n; x += 3) {
        const uint8_t r = src[x], g = src[x + 1], b = src[x + 2];
        dst[x] = b;
        dst[x + 1] = g;
        dst[x + 2] = r;
    }
}

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
// Sixteen bytes at a time with one byte shuffle (SSSE3's pshufb): five pixels and one byte of
// the next, which the next step (or the tail) writes again (unchanged, so src may be dst). Byte by byte, the swap was about
// a tenth of a 200x200 render; without SSSE3 the compiler cannot do the shuffle in one
// instruction, so the machine is asked first.
__attribute__((target("ssse3"))) void swapRedAndBlueShuffled(const uint8_t* src, uint8_t* dst, size_t n) {
    typedef uint8_t Bytes16 __attribute__((vector_size(16)));
    size_t x = 0;
    for (; x + 16 <= n; x += 15) {
        Bytes16 v;
        std::memcpy(&v, src + x, sizeof v);
#if defined(__clang__)
        v = __builtin_shufflevector(v, v, 2, 1, 0, 5, 4, 3, 8, 7, 6, 11, 10, 9, 14, 13, 12, 15);
#else
        v = __builtin_shuffle(v, Bytes16{2, 1, 0, 5, 4, 3, 8, 7, 6, 11, 10, 9, 14, 13, 12, 15});
#endif
        std::memcpy(dst + x, &v, sizeof v);
    }
    swapRedAndBlueBytewise(src + x, dst + x, n - x);
}

void swapRedAndBlue(const uint8_t* src, uint8_t* dst, size_t n) {
    static const bool hasShuffle = __builtin_cpu_supports("ssse3");
    if (hasShuffle)
        swapRedAndBlueShuffled(src, dst, n);
    else
        swapRedAndBlueBytewise(src, dst, n);
}
#else
void swapRedAndBlue(const uint8_t* src, uint8_t* dst, size_t n) { swapRedAndBlueBytewise(src, dst, n); }
#endif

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
    swapRedAndBlue(pixels, pixels, bytes);
    if (y0 == 0) {
        fillTgaHeader(m_width, m_height, pixels - kTgaHeaderBytes);
        m_file.writeAt(pixels - kTgaHeaderBytes, kTgaHeaderBytes + bytes, 0);
    } else {
        m_file.writeAt(pixels, bytes, kTgaHeaderBytes + static_cast<uint64_t>(y0) * rowBytes);
    }
    m_rowsTaken.fetch_add(rows);
}

}  // namespace rt
