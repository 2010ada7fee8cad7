#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>

namespace rt {

// 8-bit RGB pixels, rows from the top of the picture, all black to begin with.
class Image {
public:
    Image() = default;
    // calloc, not a zeroed vector: fresh memory from the system is zero already, so a large
    // image costs no pass over its bytes before the renderer writes them.
    Image(int width, int height)
        : m_width(width), m_height(height),
          m_pixels(static_cast<uint8_t*>(std::calloc(static_cast<size_t>(width) * static_cast<size_t>(height) * 3 + 1, 1))) {
        if (!m_pixels) throw std::bad_alloc();
    }

    int width() const { return m_width; }
    int height() const { return m_height; }
    uint8_t* row(int y) { return m_pixels.get() + static_cast<size_t>(y) * m_width * 3; }
    const uint8_t* row(int y) const { return m_pixels.get() + static_cast<size_t>(y) * m_width * 3; }
    const uint8_t* data() const { return m_pixels.get(); }

private:
    struct Free {
        void operator()(uint8_t* p) const { std::free(p); }
    };
    int m_width = 0;
    int m_height = 0;
    std::unique_ptr<uint8_t[], Free> m_pixels;
};

}  // namespace rt
