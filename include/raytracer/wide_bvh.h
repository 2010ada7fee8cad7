#pragma once

#include <cstdint>
#include <vector>

#include "raytracer/bounding_box.h"
#include "raytracer/flat_primitive.h"

namespace rt {

class NearestHit;
class Ray;
struct FloatSphere;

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
    // child (inner) or its first primitive (leaf, count > 0). Its box is in float, rounded
    // outward from its primitives' double boxes (lo > hi: empty).
    struct BinaryNode {
        float lo[3];
        float hi[3];
        uint32_t first = 0;
        uint32_t count = 0;
        double surfaceArea() const {
            if (lo[0] > hi[0]) return 0.0;
            const double x = double(hi[0]) - lo[0], y = double(hi[1]) - lo[1], z = double(hi[2]) - lo[2];
            return 2.0 * (x * y + y * z + z * x);
        }
    };

    // A binary child of count kSubtree stands for a subtree collapsed on its own (a part of a
    // parallel build), first naming it: collapseInto leaves it to the caller, in links.
    static constexpr uint32_t kSubtree = ~uint32_t{0};
    struct SubtreeLink {
        uint32_t slot;     // node * 4 + child, in out
        uint32_t subtree;  // the binary child's first
    };
    // Appends the wide nodes of binary (its root an inner node) to out, the root first, with
    // child indices counted from out's start; every kSubtree child is added to links.
    static void collapseInto(const std::vector<BinaryNode>& binary, std::vector<Node>& out,
                             std::vector<SubtreeLink>& links);
    // The tree of these nodes (the root first), or of a single leaf.
    explicit WideBvh(std::vector<Node> nodes) : m_nodes(std::move(nodes)) {}
    static Node singleLeafRoot(const BinaryNode& leaf);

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
    // spheres[i] is leaves[i] in float (sphere_miss_filter.h), or a ball around it (a sphere
    // below a Transform: filtered for exact rays only), read instead of the object to pass the
    // rays that certainly miss it.
    void walkPacket(const Ray* const* rays, int n, const double* pads, const FlatPrimitive* leaves,
                    const FloatSphere* spheres, NearestHit* const* nearest) const;

private:
    // The same in double, for a ray that float cannot take (a zero or tiny direction
    // component, a far origin): as conservative, only slower.
    void walkInDouble(const Ray& r, double pad, const FlatPrimitive* leaves, NearestHit& nearest) const;

    static uint32_t collapse(const std::vector<BinaryNode>& binary, uint32_t index, std::vector<Node>& out,
                             std::vector<SubtreeLink>& links);

    std::vector<Node> m_nodes;  // the root first
};

}  // namespace rt
