#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "raytracer/image.h"
#include "raytracer/image_bands.h"
#include "raytracer/output_file.h"

namespace rt {

// Largest width or height a TGA header can state.
inline constexpr int kMaxTgaDimension = 65535;

inline constexpr size_t kTgaHeaderBytes = 18;

// Uncompressed 24-bit TGA: an 18-byte header (image type 2, descriptor 0x20: top-left
// origin), then rows from the top, each pixel as B, G, R.
void writeTga(const Image& image, OutputFile& file);

// The same file, written as the renderer finishes its rows (ImageBands), so that the image
// is never held whole: each piece of rows, already B, G, R, at its place in the file
// (OutputFile::writeAt), the header with the first rows. The file is complete once every row
// has been taken.
class TgaRowWriter : public RowSink {
public:
    // Throws std::invalid_argument for a size a TGA header cannot state.
    TgaRowWriter(OutputFile& file, int width, int height);
    size_t headerRoom() const override { return kTgaHeaderBytes; }
    bool takesBgr() const override { return true; }
    void takeRows(int y0, int rows, uint8_t* pixels) override;
    bool complete() const { return m_rowsTaken.load() == m_height; }

private:
    OutputFile& m_file;
    int m_width;
    int m_height;
    std::atomic<int> m_rowsTaken{0};
};

}  // namespace rt
