#pragma once

#include <cstddef>
#include <vector>

namespace rt {

// One 32-bit float per pixel, rows from the top of the picture, all zero to begin with.
class FloatImage {
public:
    FloatImage() = default;
    FloatImage(int width, int height)
        : m_width(width), m_height(height), m_values(static_cast<size_t>(width) * static_cast<size_t>(height)) {}

    int width() const { return m_width; }
    int height() const { return m_height; }
    float* row(int y) { return m_values.data() + static_cast<size_t>(y) * m_width; }
    const float* row(int y) const { return m_values.data() + static_cast<size_t>(y) * m_width; }
    const float* data() const { return m_values.data(); }

private:
    int m_width = 0;
    int m_height = 0;
    std::vector<float> m_values;
};

}  // namespace rt
