#pragma once

#include <algorithm>
#include <limits>
#include <glm/vec3.hpp>

namespace rt {

// An axis-aligned box; empty when min > max.
struct BoundingBox {
    glm::dvec3 min{std::numeric_limits<double>::infinity()};
    glm::dvec3 max{-std::numeric_limits<double>::infinity()};

    void extend(const BoundingBox& b) {
        for (int i = 0; i < 3; ++i) {
            min[i] = std::min(min[i], b.min[i]);
            max[i] = std::max(max[i], b.max[i]);
        }
    }
    bool empty() const { return min.x > max.x; }
    glm::dvec3 center() const { return (min + max) * 0.5; }
    double surfaceArea() const {
        if (empty()) return 0.0;
        const glm::dvec3 e = max - min;
        return 2.0 * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
};

}  // namespace rt
