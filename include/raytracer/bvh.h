#pragma once

#include <cstdint>
#include <vector>

#include "raytracer/accelerator.h"
#include "raytracer/flat_primitive.h"
#include "raytracer/sphere_miss_filter.h"
#include "raytracer/wide_bvh.h"

namespace rt {

class NearestHit;

// A bounding volume hierarchy over the bounded primitives of a flat list, for rays of any
// direction: a linear BVH (the primitives in the Morton order of their boxes' centres,
// morton_order.h, each node split where its keys' shared leading bits end), built in linear
// time and in parallel, collapsed to the four-wide float tree that rays walk (wide_bvh.h).
// Leaves keep copies of the primitives' entries, with their depth-first order: ties go to the
// lowest, whatever order the walk meets them in.
class Bvh final : public Accelerator {
public:
    using Node = WideBvh::BinaryNode;

    // primitives must outlive it (the group's).
    explicit Bvh(const FlatPrimitives& primitives);

    bool accepts(const Ray&, float) const override { return true; }
    const DepthOrigin* depthOrigin() const override { return nullptr; }
    bool intersect(const Ray& ray, Hit& h, float tmin) const override;
    // intersect for n rays at once (a camera tile: WideBvh::walkPacket), changed[k] whether
    // hits[k] changed; the same hits as n calls of intersect.
    void intersectPacket(const Ray* const* rays, Hit* hits, bool* changed, int n, float tmin) const;

private:
    // The pad of walk for r: how far the exact ray may be from it within the bounds.
    double padFor(const Ray& r) const;

    const FlatPrimitives& m_primitives;
    // Copies of the bounded primitives' entries, in leaf order (before m_tree: its build fills
    // them): a leaf's primitives are read from one place, not from across the whole list.
    std::vector<FlatPrimitive> m_leaves;
    std::vector<FloatSphere> m_leafSpheres;  // m_leaves[i] in float, for the packet walk's filter
    WideBvh m_tree;
};

}  // namespace rt
