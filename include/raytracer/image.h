#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rt {

// 8-bit RGB pixels, rows from the top of the picture.
class Image {
public:
    Image() = default;
    Image(int width, int height)
        : m_width(width), m_height(height),
          m_pixels(static_cast<size_t>(width) * static_cast<size_t>(height) * 3, 0) {}

    int width() const { return m_width; }
    int height() const { return m_height; }
    uint8_t* row(int y) { return m_pixels.data() + static_cast<size_t>(y) * m_width * 3; }
    const uint8_t* row(int y) const { return m_pixels.data() + static_cast<size_t>(y) * m_width * 3; }
    const uint8_t* data() const { return m_pixels.data(); }

private:
    int m_width = 0;
    int m_height = 0;
    std::vector<uint8_t> m_pixels;
};

}  // namespace rt
