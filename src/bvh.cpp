#include "raytracer/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "raytracer/nearest_hit.h"
#include "raytracer/robust.h"

namespace rt {

namespace {

constexpr uint32_t kMaxLeafSize = 2;
constexpr int kBins = 16;

struct BuildItem {
    BoundingBox box;
    glm::dvec3 centroid;
    uint32_t index;  // into the depth-first primitive list
};

// Builds the subtree over items[begin, end) and returns its node index.
uint32_t buildNode(std::vector<Bvh::Node>& nodes, std::vector<BuildItem>& items,
                   uint32_t begin, uint32_t end, int depth);

// The binary tree over the bounded primitives, their entries copied in leaf order into leaves.
std::vector<Bvh::Node> buildBinaryTree(const FlatPrimitives& flat, std::vector<FlatPrimitive>& leaves) {
    const std::vector<FlatPrimitive>& primitives = flat.list;
    std::vector<BuildItem> items;
    items.reserve(primitives.size());
    for (size_t i = 0; i < primitives.size(); ++i) {
        BuildItem item;
        item.box = primitives[i].object->boundingBox();
        if (item.box.unbounded()) continue;  // in the group's own list
        item.centroid = item.box.center();
        item.index = static_cast<uint32_t>(i);
        items.push_back(item);
    }
    std::vector<Bvh::Node> nodes;
    if (!items.empty()) {
        nodes.reserve(2 * items.size() / kMaxLeafSize + 1);
        buildNode(nodes, items, 0, static_cast<uint32_t>(items.size()), 0);
    }
    leaves.resize(items.size());
    for (size_t i = 0; i < items.size(); ++i) leaves[i] = primitives[items[i].index];
    return nodes;
}

uint32_t makeLeaf(std::vector<Bvh::Node>& nodes, const std::vector<BuildItem>& items,
                  uint32_t begin, uint32_t end) {
    Bvh::Node node;
    for (uint32_t i = begin; i < end; ++i) node.box.extend(items[i].box);
    node.first = begin;
    node.count = end - begin;
    nodes.push_back(node);
    return static_cast<uint32_t>(nodes.size() - 1);
}

// An inner node over [begin, mid) and [mid, end); the left child follows it directly.
uint32_t makeInner(std::vector<Bvh::Node>& nodes, std::vector<BuildItem>& items,
                   uint32_t begin, uint32_t mid, uint32_t end, int depth) {
    const uint32_t self = static_cast<uint32_t>(nodes.size());
    nodes.emplace_back();
    buildNode(nodes, items, begin, mid, depth + 1);
    const uint32_t right = buildNode(nodes, items, mid, end, depth + 1);
    nodes[self].box = nodes[self + 1].box;
    nodes[self].box.extend(nodes[right].box);
    nodes[self].first = right;
    return self;
}

uint32_t buildNode(std::vector<Bvh::Node>& nodes, std::vector<BuildItem>& items,
                   uint32_t begin, uint32_t end, int depth) {
    const uint32_t n = end - begin;
    if (n <= kMaxLeafSize || depth > 60) return makeLeaf(nodes, items, begin, end);

    BoundingBox centroids;
    for (uint32_t i = begin; i < end; ++i) centroids.extend({items[i].centroid, items[i].centroid});
    const glm::dvec3 extent = centroids.max - centroids.min;
    int axis = 0;
    if (extent.y > extent[axis]) axis = 1;
    if (extent.z > extent[axis]) axis = 2;
    if (!(extent[axis] > 0)) {
        // Every centroid coincides: split in the middle to keep the tree shallow.
        return makeInner(nodes, items, begin, begin + n / 2, end, depth);
    }

    // Bin the centroids along the widest axis and sweep for the cheapest split.
    struct Bin {
        BoundingBox box;
        uint32_t count = 0;
    };
    std::array<Bin, kBins> bins{};
    const double scale = kBins / extent[axis];
    auto binOf = [&](const BuildItem& item) {
        const int b = static_cast<int>((item.centroid[axis] - centroids.min[axis]) * scale);
        return std::clamp(b, 0, kBins - 1);
    };
    for (uint32_t i = begin; i < end; ++i) {
        Bin& bin = bins[static_cast<size_t>(binOf(items[i]))];
        bin.box.extend(items[i].box);
        ++bin.count;
    }
    std::array<double, kBins> leftCost{};
    BoundingBox acc;
    uint32_t accCount = 0;
    for (int b = 0; b < kBins - 1; ++b) {
        acc.extend(bins[static_cast<size_t>(b)].box);
        accCount += bins[static_cast<size_t>(b)].count;
        leftCost[static_cast<size_t>(b)] = acc.surfaceArea() * accCount;
    }
    acc = BoundingBox{};
    accCount = 0;
    double bestCost = std::numeric_limits<double>::infinity();
    int bestSplit = kBins / 2;
    for (int b = kBins - 1; b > 0; --b) {
        acc.extend(bins[static_cast<size_t>(b)].box);
        accCount += bins[static_cast<size_t>(b)].count;
        const double cost = leftCost[static_cast<size_t>(b - 1)] + acc.surfaceArea() * accCount;
        if (cost < bestCost) {
            bestCost = cost;
            bestSplit = b;
        }
    }
    auto middle = std::partition(items.begin() + begin, items.begin() + end,
                                 [&](const BuildItem& item) { return binOf(item) < bestSplit; });
    uint32_t mid = static_cast<uint32_t>(middle - items.begin());
    if (mid == begin || mid == end) mid = begin + n / 2;  // degenerate binning: halve instead

    return makeInner(nodes, items, begin, mid, end, depth);
}

}  // namespace

double Bvh::padFor(const Ray& r) const {
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    // The exact ray may lie up to originError + directionError * |t| away from this one; t is
    // at most the L1 distance from the origin to the far side of the bounds.
    double reach = 0.0;
    for (int i = 0; i < 3; ++i)
        reach += std::max(std::fabs(o[i] - m_primitives.bounds.min[i]), std::fabs(o[i] - m_primitives.bounds.max[i]));
    return roundBoundUp(ctx.originError + (ctx.directionError + 4 * kUnitRoundoff) * reach * 2);
}

Bvh::Bvh(const FlatPrimitives& flat)
    : m_primitives(flat), m_tree(buildBinaryTree(flat, m_leaves)) {}

// Every primitive whose box the ray may cross, nearer boxes first.
bool Bvh::intersect(const Ray& r, Hit& h, float tmin) const {
    NearestHit nearest(m_primitives.list, r, h, tmin);
    if (!m_leaves.empty()) {
        const double pad = padFor(r);
        m_tree.walk(r, pad, m_leaves.data(), nearest);
    }
    for (const uint32_t i : m_primitives.unbounded) nearest.consider(i);
    return nearest.changed();
}

void Bvh::intersectPacket(const Ray* const* rays, Hit* hits, bool* changed, int n, float tmin) const {
    if (n > WideBvh::kMaxPacket) {
        for (int k = 0; k < n; ++k) changed[k] = intersect(*rays[k], hits[k], tmin);
        return;
    }
    std::optional<NearestHit> nearest[WideBvh::kMaxPacket];
    NearestHit* each[WideBvh::kMaxPacket];
    double pads[WideBvh::kMaxPacket];
    for (int k = 0; k < n; ++k) {
        each[k] = &nearest[k].emplace(m_primitives.list, *rays[k], hits[k], tmin);
        pads[k] = padFor(*rays[k]);
    }
    if (!m_leaves.empty()) m_tree.walkPacket(rays, n, pads, m_leaves.data(), each);
    for (int k = 0; k < n; ++k) {
        for (const uint32_t i : m_primitives.unbounded) each[k]->consider(i);
        changed[k] = each[k]->changed();
    }
}

}  // namespace rt
