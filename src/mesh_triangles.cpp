#include "raytracer/mesh_triangles.h"

#include <new>

#include "raytracer/parallel_parts.h"

namespace rt {

namespace {

constexpr std::align_val_t kCacheLine{64};

}  // namespace

MeshTriangles::MeshTriangles(TriangleVertices vertices, const std::vector<std::array<uint32_t, 3>>& faces,
                             const Material* material)
    : m_vertices(std::move(vertices)), m_count(faces.size()) {
    if (m_count == 0) return;
    m_triangles = static_cast<Triangle*>(::operator new(m_count * sizeof(Triangle), kCacheLine));
    // Independent of one another: the construction, the normals and the first touch of the
    // block's pages all in parallel parts.
    const int parts = preparationParts(m_count, 16384);
    runParts(parts, [&](int part) {
        const size_t end = partBegin(m_count, parts, part + 1);
        for (size_t i = partBegin(m_count, parts, part); i < end; ++i) {
            const std::array<uint32_t, 3>& f = faces[i];
            new (&m_triangles[i]) Triangle(m_vertices, f[0], f[1], f[2], material);
        }
    });
}

// A mesh's triangles own nothing (their corners are this block's vertices, the rest plain
// values): their destructors would do nothing but read each one's cache line once more, a
// million at the exit of a large scene. The block is released without running them, which the
// language allows when nothing depends on a destructor's effects.
MeshTriangles::~MeshTriangles() {
    if (m_triangles) ::operator delete(m_triangles, kCacheLine);
}

}  // namespace rt
