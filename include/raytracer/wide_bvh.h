#pragma once

#include <cstdint>
#include <vector>

#include "raytracer/bounding_box.h"
#include "raytracer/flat_primitive.h"

namespace rt {

class NearestHit;
class Ray;

// The BVH's layout for walking: four children per node, their boxes in float, rounded
// outward from the double boxes (so each contains its double box), laid out so that one SSE
// slab test covers all four (Wald, Benthin and Boulos, "Getting Rid of Packets", 2008;
// Embree's BVH4). A child is an inner node or a leaf, a range of the leaf primitive list.
class WideBvh {
public:
    struct alignas(64) Node {
        float bounds[3][2][4];  // [axis][min, max][child]; an empty slot has min > max
        uint32_t child[4];      // inner: node index; leaf: first leaf primitive
        uint32_t count[4];      // 0 for an inner child (and an empty slot)
    };

    // A binary tree as Bvh builds it: a node's left child follows it, first is its right
    // child (inner) or its first primitive (leaf, count > 0).
    struct BinaryNode {
        BoundingBox box;
        uint32_t first = 0;
        uint32_t count = 0;
    };
    explicit WideBvh(const std::vector<BinaryNode>& binary);

    // Offers nearest leaves[i] for every leaf whose box the ray may cross (with the
    // exact ray up to pad away from r, per component), nearer boxes first.
    void walk(const Ray& r, double pad, const FlatPrimitive* leaves, NearestHit& nearest) const;

    // The largest packet walkPacket takes.
    static constexpr int kMaxPacket = 64;

    // The same for n <= kMaxPacket rays at once (a camera tile): where they share one origin
    // and each direction component keeps one sign across them, the tree is walked once for
    // all, a node culled only if no ray of the packet can cross it (interval arithmetic over
    // the directions' inverses), each ray testing a leaf's box on its own before its
    // primitives; otherwise each ray walks alone. nearest[k] and pads[k] belong to rays[k].
    void walkPacket(const Ray* const* rays, int n, const double* pads, const FlatPrimitive* leaves,
                    NearestHit* const* nearest) const;

private:
    // The same in double, for a ray that float cannot take (a zero or tiny direction
    // component, a far origin): as conservative, only slower.
    void walkInDouble(const Ray& r, double pad, const FlatPrimitive* leaves, NearestHit& nearest) const;

    uint32_t collapse(const std::vector<BinaryNode>& binary, uint32_t index);

    std::vector<Node> m_nodes;  // the root first
};

}  // namespace rt
