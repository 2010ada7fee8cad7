#pragma once

#include <cstdint>
#include <vector>

#include "raytracer/accelerator.h"
#include "raytracer/flat_primitive.h"

namespace rt {

class NearestHit;

// A bounding volume hierarchy over the bounded primitives of a flat list, built with the
// binned surface area heuristic (Wald, "On fast Construction of SAH-based Bounding Volume
// Hierarchies", 2007), for rays of any direction. Leaves keep the primitives' depth-first
// indices: ties go to the lowest.
class Bvh final : public Accelerator {
public:
    struct Node {
        BoundingBox box;
        uint32_t first = 0;  // leaf: first primitive; inner: right child (left is next)
        uint32_t count = 0;  // 0 for an inner node
        int axis = 0;
    };

    // primitives must outlive it (the group's).
    explicit Bvh(const FlatPrimitives& primitives);

    bool accepts(const Ray&, float) const override { return true; }
    const DepthOrigin* depthOrigin() const override { return nullptr; }
    bool intersect(const Ray& ray, Hit& h, float tmin) const override;

private:
    // Offers nearest every bounded primitive whose box the ray may cross, nearer boxes first.
    void walk(const Ray& ray, float tmin, NearestHit& nearest) const;

    const FlatPrimitives& m_primitives;
    std::vector<Node> m_nodes;
    std::vector<uint32_t> m_leafPrimitives;  // primitive indices in leaf order
};

}  // namespace rt
