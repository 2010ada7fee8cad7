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
    // Reaches to infinity (a plane's): no accelerator can place it, every ray tests it.
    bool unbounded() const {
        if (empty()) return false;
        for (int i = 0; i < 3; ++i)
            if (!(min[i] > -std::numeric_limits<double>::infinity()) ||
                !(max[i] < std::numeric_limits<double>::infinity()))
                return true;
        return false;
    }
    static BoundingBox everything() {
        BoundingBox b;
        b.min = glm::dvec3(-std::numeric_limits<double>::infinity());
        b.max = glm::dvec3(std::numeric_limits<double>::infinity());
        return b;
    }
    glm::dvec3 center() const { return (min + max) * 0.5; }
    double surfaceArea() const {
        if (empty()) return 0.0;
        const glm::dvec3 e = max - min;
        return 2.0 * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
};

}  // namespace rt
