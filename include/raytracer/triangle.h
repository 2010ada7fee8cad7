#pragma once

#include <atomic>
#include <cstdint>

#include "raytracer/exact.h"
#include "raytracer/exact_normal.h"
#include "raytracer/object3d.h"
#include "raytracer/robust.h"
#include "raytracer/scene_number.h"
#include "raytracer/triangle_vertices.h"

namespace rt {

// The triangle (a, b, c), closed: a ray through an edge or a vertex hits it (COURSE.md
// section 9, rule 2). A ray parallel to its plane misses, and so does every ray if its area is
// zero (rule 3). Its normal is (b - a) x (c - a), normalised: counter-clockwise vertices face
// the viewer.
//
// Hit or miss is decided by the signs of the three edge functions e_k = d . ((p_k - o) x
// (q_k - o)) for the edges (p_k, q_k) = (b, c), (c, a), (a, b): they sum to d . N, and the
// ray meets the closed triangle iff d . N != 0 and no e_k has the opposite sign (Plücker
// coordinates; the same predicate for every triangle sharing an edge, so a mesh is
// watertight). Each sign comes from doubles with an error bound, or exactly when that bound
// cannot settle it.
//
// Its corners are indices into shared vertices (triangle_vertices.h): a mesh's triangles share
// one array, which outlives them (mesh_triangles.h). Nothing GMP is kept: the exact normal and
// vertices are rebuilt from the vertices' exact decimals when a decision needs them, and the
// unit normal, truncated, is worked out once, without GMP when the vertices are plain decimals
// (decimal_normal.h), when first asked for (a hit's shading, or a ray that passes the edge
// tests): most of a mesh's triangles are never hit by a ray an orthographic grid leaves to
// them, and half are never shaded, so a mesh's construction decides only which are
// degenerate. 64 bytes, so that a mesh's, aligned, take one cache line each: the intersection
// and the shading of a hit read one line.
class Triangle final : public Object3D {
public:
    // A triangle of its own, its three vertices owned by it.
    Triangle(const SceneVec3& a, const SceneVec3& b, const SceneVec3& c, const Material* material);
    // The triangle of vertices i, j, k (counter-clockwise) of a shared array, which must
    // outlive it.
    Triangle(const TriangleVertices& vertices, uint32_t i, uint32_t j, uint32_t k, const Material* material);
    ~Triangle() override;
    Triangle(const Triangle&) = delete;
    Triangle& operator=(const Triangle&) = delete;

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    BoundingBox boundingBox() const override;
    glm::dvec3 normalAt(const Ray&, const Hit&, float) const override { return unitNormal(); }
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray, float tmin) const override;
    std::optional<exact::NormalVector> exactNormal(const exact::ExactRay& ray, const exact::ExactHit& hit,
                                                   float tmin) const override;
    double normalError(const Ray& ray, const Hit& hit, float tmin) const override;
    bool hasConstantNormal() const override { return true; }

    bool degenerate() const { return m_degenerate; }
    // The shared array its corners are in, and their indices there (counter-clockwise).
    const TriangleVertices& vertices() const { return *m_vertices; }
    uint32_t vertexIndex(int k) const { return m_index[k]; }

private:
    std::optional<Bounded> parameter(const Ray& r, float tmin) const;
    const glm::dvec3& vertex(int k) const { return m_vertices->positions[m_index[k]]; }
    // (b - a) x (c - a), exactly, and the corners' exact coordinates.
    void exactNormal(exact::Rational out[3]) const;
    exact::Rational exactCoordinate(int k, int i) const;

    // Whether the triangle is degenerate, and for the corners that are not plain decimals its
    // unit normal at once (GMP either way).
    void classify();
    // The unit normal, each component truncated (zero for a degenerate triangle): within
    // kUnitNormalError of the exact one per component (triangle.cpp). Worked out on the first
    // call, from any thread; later calls read it.
    glm::dvec3 unitNormal() const {
        if (m_normalState.load(std::memory_order_acquire) == kNormalReady) return m_unitNormal;
        return firstUnitNormal();
    }
    glm::dvec3 firstUnitNormal() const;
    glm::dvec3 exactUnitNormal() const;

    const TriangleVertices* m_vertices;
    uint32_t m_index[3];
    bool m_degenerate = false;
    bool m_ownsVertices = false;  // a triangle of its own: its three vertices are deleted with it
    // m_unitNormal is written by the one thread that moves the state from kNormalUnknown to
    // kNormalStoring, and read only once the state is kNormalReady (release, acquire): another
    // thread that finds it not ready works the same normal out for itself.
    static constexpr uint8_t kNormalUnknown = 0, kNormalStoring = 1, kNormalReady = 2;
    mutable std::atomic<uint8_t> m_normalState{kNormalUnknown};
    mutable glm::dvec3 m_unitNormal{0.0};
};

}  // namespace rt
