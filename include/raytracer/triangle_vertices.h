#pragma once

#include <array>
#include <cstddef>
#include <vector>
#include <glm/vec3.hpp>

#include "raytracer/scene_number.h"

namespace rt {

// The vertices triangles are made of, shared: a mesh's triangles index one array rather than
// each copying its corners. Each vertex is kept twice, as the fast paths and the exact ones
// read it: its coordinates' nearest doubles, packed for the intersection loop, and their exact
// values as written (16 bytes each, no GMP), turned into rationals only when a decision needs
// them.
struct TriangleVertices {
    std::vector<glm::dvec3> positions;
    std::vector<std::array<ExactValue, 3>> exact;

    size_t size() const { return positions.size(); }
    void add(const SceneVec3& v) {
        positions.emplace_back(v.x.value, v.y.value, v.z.value);
        exact.push_back({v.x.exact, v.y.exact, v.z.exact});
    }
    void reserve(size_t n) {
        positions.reserve(n);
        exact.reserve(n);
    }
};

}  // namespace rt
