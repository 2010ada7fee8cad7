#include "raytracer/bvh.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <typeinfo>

#include "raytracer/directed_float.h"
#include "raytracer/morton_order.h"
#include "raytracer/nearest_hit.h"
#include "raytracer/parallel_parts.h"
#include "raytracer/release_memory.h"
#include "raytracer/robust.h"
#include "raytracer/sphere.h"
#include "raytracer/transformed_primitive.h"

namespace rt {

namespace {

// A leaf holds at most two primitives, or one sphere (or ball: FloatSphere). The packet walk
// tests a leaf's box for each ray and then, for a sphere, the sphere itself in float
// (sphere_miss_filter.h): with one sphere to a leaf, each box is that sphere's own and culls
// for it alone, which measured faster than the shallower tree of pairs (persp_random_1e5
// whole process 0.89x cpu, 1e6 0.97x; paired alternating runs, medians). Other primitives
// have no float filter behind the box: they keep their pairs, and their tree as it was.
constexpr uint32_t kMaxLeafSize = 2;

bool makesLeaf(const FloatSphere* spheres, uint32_t begin, uint32_t end) {
    if (end - begin <= 1) return true;
    if (end - begin > kMaxLeafSize) return false;
    for (uint32_t i = begin; i < end; ++i)
        if (spheres[i].radius > 0) return false;  // one the float filter takes
    return true;
}

Bvh::Node emptyNode() {
    Bvh::Node node;
    for (int a = 0; a < 3; ++a) {
        node.lo[a] = std::numeric_limits<float>::infinity();
        node.hi[a] = -std::numeric_limits<float>::infinity();
    }
    return node;
}

// A primitive's double box rounded outward to float: what the tree's boxes are made of.
struct FloatBox {
    float lo[3];
    float hi[3];
};

void extend(Bvh::Node& node, const FloatBox& box) {
    for (int a = 0; a < 3; ++a) {
        node.lo[a] = std::min(node.lo[a], box.lo[a]);
        node.hi[a] = std::max(node.hi[a], box.hi[a]);
    }
}

void setToUnion(Bvh::Node& node, const Bvh::Node& l, const Bvh::Node& r) {
    for (int a = 0; a < 3; ++a) {
        node.lo[a] = std::min(l.lo[a], r.lo[a]);
        node.hi[a] = std::max(l.hi[a], r.hi[a]);
    }
}

// Where [begin, end) of the sorted keys splits: at the first key with the highest bit in
// which the range's keys differ (they share every bit above it, so that is a binary search);
// keys all equal, in the middle.
uint32_t splitOf(const uint64_t* keys, uint32_t begin, uint32_t end) {
    const uint64_t differ = keys[begin] ^ keys[end - 1];
    if (differ == 0) return begin + (end - begin) / 2;
    const uint64_t bit = uint64_t{1} << (63 - std::countl_zero(differ));
    return static_cast<uint32_t>(
        std::partition_point(keys + begin, keys + end, [bit](uint64_t k) { return (k & bit) == 0; }) - keys);
}

// The binary subtree over the primitives [begin, end) of leaf order (sorted by key, boxes[i] the i-th's), depth first (a node's left
// child follows it), appended to nodes; returns its root's index.
uint32_t buildSubtree(std::vector<Bvh::Node>& nodes, const uint64_t* keys, const FloatBox* boxes,
                      const FloatSphere* spheres, uint32_t begin, uint32_t end) {
    const uint32_t self = static_cast<uint32_t>(nodes.size());
    nodes.push_back(emptyNode());
    if (makesLeaf(spheres, begin, end)) {
        for (uint32_t i = begin; i < end; ++i) extend(nodes[self], boxes[i]);
        nodes[self].first = begin;
        nodes[self].count = end - begin;
        return self;
    }
    const uint32_t mid = splitOf(keys, begin, end);
    buildSubtree(nodes, keys, boxes, spheres, begin, mid);
    const uint32_t right = buildSubtree(nodes, keys, boxes, spheres, mid, end);
    setToUnion(nodes[self], nodes[self + 1], nodes[right]);
    nodes[self].first = right;
    return self;
}

// The four-wide tree over the bounded primitives, their entries copied in leaf order into
// leaves: a linear bounding volume hierarchy (Lauterbach et al., "Fast BVH Construction on
// GPUs", 2009): the primitives sorted by the Morton key of their box's centre
// (morton_order.h), each binary node split where its keys' shared leading bits end, then
// collapsed to four children a node (wide_bvh.h). Every step is linear in the primitives and
// runs in parts, one to a thread: keys, the radix sort, and below the first few splits whole
// subtrees, each built and collapsed on its own.
std::vector<WideBvh::Node> buildTree(const FlatPrimitives& flat, std::vector<FlatPrimitive>& leaves,
                                     std::vector<FloatSphere>& spheres) {
    const std::vector<FlatPrimitive>& primitives = flat.list;
    const size_t n = primitives.size();
    if (n == 0) return {};
    const int parts = preparationParts(n, 16384);

    // Keys; an unbounded primitive gets one above every Morton key: it sorts last, and is left out.
    std::vector<uint64_t> keys(n);
    const glm::dvec3 lo = flat.bounds.min;
    glm::dvec3 scale;
    for (int a = 0; a < 3; ++a) {
        const double extent = flat.bounds.max[a] - flat.bounds.min[a];
        scale[a] = extent > 0 && std::isfinite(extent) ? double(1 << MortonKeys::kBitsPerAxis) / extent : 0.0;
    }
    runParts(parts, [&](int part) {
        const size_t end = partBegin(n, parts, part + 1);
        for (size_t i = partBegin(n, parts, part); i < end; ++i) {
            const BoundingBox box = primitives[i].object->boundingBox();
            keys[i] = box.unbounded() ? MortonKeys::kAfterAll : MortonKeys::keyOf(box.center(), lo, scale);
        }
    });
    const std::vector<uint32_t> order = mortonOrder(keys, parts);
    const size_t bounded =
        static_cast<size_t>(std::lower_bound(keys.begin(), keys.end(), MortonKeys::kAfterAll) - keys.begin());
    if (bounded == 0) return {};
    // The entries and boxes in leaf order, in one pass of independent loads (the objects are
    // wherever the scene put them: the build's other steps then read memory in order).
    leaves.resize(bounded);
    spheres.resize(bounded);
    std::vector<FloatBox> boxes(bounded);
    runParts(parts, [&](int part) {
        const size_t end = partBegin(bounded, parts, part + 1);
        for (size_t i = partBegin(bounded, parts, part); i < end; ++i) {
            // Each load misses the cache (the order is random in the list): the entries are
            // fetched 32 ahead, the objects they name 16 ahead, so that many misses overlap.
            if (i + 32 < end) __builtin_prefetch(&primitives[order[i + 32]]);
            if (i + 16 < end) {
                const FlatPrimitive& ahead = primitives[order[i + 16]];
                __builtin_prefetch(ahead.object);
                if (ahead.sphere()) __builtin_prefetch(reinterpret_cast<const char*>(ahead.sphere()) + 40);
            }
            leaves[i] = primitives[order[i]];
            spheres[i] = FloatSphere{{0, 0, 0}, -1};
            if (const Sphere* sphere = leaves[i].sphere()) {
                for (int a = 0; a < 3; ++a) spheres[i].center[a] = static_cast<float>(sphere->getCenter()[a]);
                spheres[i].radius = roundUpToFloat(sphere->getRadius());
            } else if (typeid(*leaves[i].object) == typeid(TransformedPrimitive)) {
                // A sphere below a Transform: the ball around its ellipsoid (a type test on
                // the object being read anyway, not a dynamic_cast at every triangle of a mesh).
                const auto& transformed = static_cast<const TransformedPrimitive&>(*leaves[i].object);
                glm::dvec3 center;
                double radius = 0;
                if (const Sphere* sphere = transformed.sphere();
                    sphere && transformed.frame().enclosingBallOfSphere(sphere->getCenter(), sphere->getRadius(),
                                                                        center, radius)) {
                    for (int a = 0; a < 3; ++a) spheres[i].center[a] = static_cast<float>(center[a]);
                    spheres[i].radius = roundUpToFloat(radius);
                }
            }
            const BoundingBox box = leaves[i].object->boundingBox();
            for (int a = 0; a < 3; ++a) {
                boxes[i].lo[a] = roundDownToFloat(box.min[a]);
                boxes[i].hi[a] = roundUpToFloat(box.max[a]);
            }
        }
    });

    // The first splits, until each range is a small share of the whole: the ranges (tasks)
    // are built by the parts in turn, the tree above them here.
    struct TopNode {
        uint32_t begin, end;
        int left = -1, right = -1;  // top nodes; none for a task
        int task = -1;
    };
    std::vector<TopNode> top{{0, static_cast<uint32_t>(bounded)}};
    std::vector<int> tasks;
    const size_t taskSize = std::max<size_t>(bounded / (8 * static_cast<size_t>(parts)), 4096);
    for (size_t t = 0; t < top.size(); ++t) {
        const uint32_t begin = top[t].begin, end = top[t].end;
        if (end - begin <= taskSize) {
            top[t].task = static_cast<int>(tasks.size());
            tasks.push_back(static_cast<int>(t));
            continue;
        }
        const uint32_t mid = splitOf(keys.data(), begin, end);
        top[t].left = static_cast<int>(top.size());
        top.push_back({begin, mid});
        top[t].right = static_cast<int>(top.size());
        top.push_back({mid, end});
    }
    struct Task {
        Bvh::Node root;                    // the subtree's binary root
        std::vector<WideBvh::Node> nodes;  // collapsed, if its root is inner
    };
    std::vector<Task> built(tasks.size());
    std::atomic<size_t> nextTask{0};
    runParts(parts, [&](int) {
        std::vector<Bvh::Node> binary;  // reused: its pages are touched once per thread
        std::vector<WideBvh::SubtreeLink> none;
        for (size_t t; (t = nextTask.fetch_add(1)) < tasks.size();) {
            const TopNode& range = top[static_cast<size_t>(tasks[t])];
            binary.clear();
            buildSubtree(binary, keys.data(), boxes.data(), spheres.data(), range.begin, range.end);
            built[t].root = binary[0];
            if (binary[0].count == 0) {
                built[t].nodes.reserve(binary.size() / 2 + 1);
                WideBvh::collapseInto(binary, built[t].nodes, none);
            }
        }
    });

    // The tree above the tasks, depth first; a task is its root's leaf, or a link to its
    // collapsed nodes.
    std::vector<Bvh::Node> upper;
    auto emit = [&](auto& self, const TopNode& t) -> uint32_t {
        const uint32_t at = static_cast<uint32_t>(upper.size());
        if (t.task >= 0) {
            upper.push_back(built[static_cast<size_t>(t.task)].root);
            if (upper.back().count == 0) {
                upper.back().count = WideBvh::kSubtree;
                upper.back().first = static_cast<uint32_t>(t.task);
            }
            return at;
        }
        upper.push_back(emptyNode());
        self(self, top[static_cast<size_t>(t.left)]);
        const uint32_t right = self(self, top[static_cast<size_t>(t.right)]);
        setToUnion(upper[at], upper[at + 1], upper[right]);
        upper[at].first = right;
        return at;
    };
    emit(emit, top[0]);
    if (upper[0].count > 0 && upper[0].count != WideBvh::kSubtree) return {WideBvh::singleLeafRoot(upper[0])};
    if (upper[0].count == WideBvh::kSubtree) return std::move(built[0].nodes);
    std::vector<WideBvh::Node> nodes;
    std::vector<WideBvh::SubtreeLink> links;
    WideBvh::collapseInto(upper, nodes, links);

    // Each task's nodes after the upper ones, their inner children moved by where they start.
    std::vector<size_t> start(built.size() + 1, nodes.size());
    for (size_t t = 0; t < built.size(); ++t) start[t + 1] = start[t] + built[t].nodes.size();
    for (const WideBvh::SubtreeLink& link : links)
        nodes[link.slot / 4].child[link.slot % 4] = static_cast<uint32_t>(start[link.subtree]);
    nodes.resize(start.back());
    std::atomic<size_t> nextCopy{0};
    runParts(parts, [&](int) {
        for (size_t t; (t = nextCopy.fetch_add(1)) < built.size();) {
            const uint32_t offset = static_cast<uint32_t>(start[t]);
            WideBvh::Node* to = nodes.data() + start[t];
            for (WideBvh::Node& node : built[t].nodes) {
                for (int k = 0; k < 4; ++k)
                    if (node.count[k] == 0) node.child[k] += offset;
                *to++ = node;
            }
            releaseMemory(built[t].nodes);
        }
    });
    return nodes;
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
    : m_primitives(flat), m_tree(buildTree(flat, m_leaves, m_leafSpheres)) {}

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
        // The pad depends on the origin and the context alone: a tile's rays share both.
        const bool asBefore = k > 0 && rays[k]->getOrigin() == rays[k - 1]->getOrigin() &&
                              &rays[k]->context() == &rays[k - 1]->context();
        pads[k] = asBefore ? pads[k - 1] : padFor(*rays[k]);
    }
    if (!m_leaves.empty()) m_tree.walkPacket(rays, n, pads, m_leaves.data(), m_leafSpheres.data(), each);
    for (int k = 0; k < n; ++k) {
        for (const uint32_t i : m_primitives.unbounded) each[k]->consider(i);
        changed[k] = each[k]->changed();
    }
}

}  // namespace rt
