#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rt {

// x rounded to a float toward -infinity and +infinity: a float box that contains a double
// one. Hot (per ray, per primitive of a build): the rare steps past zero or infinity go to
// nextafter.
inline float roundDownToFloat(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) > x) {
        if (f > 0 && f <= std::numeric_limits<float>::max())
            f = std::bit_cast<float>(std::bit_cast<uint32_t>(f) - 1);
        else if (f < 0)
            f = std::bit_cast<float>(std::bit_cast<uint32_t>(f) + 1);
        else
            f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    }
    return f;
}

inline float roundUpToFloat(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) < x) {
        if (f > 0)
            f = std::bit_cast<float>(std::bit_cast<uint32_t>(f) + 1);
        else if (f < 0 && f >= -std::numeric_limits<float>::max())
            f = std::bit_cast<float>(std::bit_cast<uint32_t>(f) - 1);
        else
            f = std::nextafter(f, std::numeric_limits<float>::infinity());
    }
    return f;
}

}  // namespace rt
