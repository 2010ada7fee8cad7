#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "raytracer/triangle.h"
#include "raytracer/triangle_vertices.h"

namespace rt {

// The triangles of one mesh and the vertices they share, in one block that the scene owns.
// The triangles are made in parallel parts (each decides whether it is degenerate as it is made),
// in one allocation aligned to the cache line: a 64-byte triangle then takes exactly one line,
// which the intersection and the shading of a hit read. Neither moves once made.
class MeshTriangles {
public:
    // Face f is the triangle of vertices faces[f] (counter-clockwise), all of material.
    MeshTriangles(TriangleVertices vertices, const std::vector<std::array<uint32_t, 3>>& faces,
                  const Material* material);
    ~MeshTriangles();
    MeshTriangles(const MeshTriangles&) = delete;
    MeshTriangles& operator=(const MeshTriangles&) = delete;

    size_t size() const { return m_count; }
    Triangle& operator[](size_t i) { return m_triangles[i]; }
    const TriangleVertices& vertices() const { return m_vertices; }

private:
    TriangleVertices m_vertices;
    Triangle* m_triangles = nullptr;
    size_t m_count = 0;
};

}  // namespace rt
