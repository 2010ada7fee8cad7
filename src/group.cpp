#include "raytracer/group.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <numeric>

#include <glm/geometric.hpp>

#include "raytracer/depth_order.h"
#include "raytracer/depth_origin.h"
#include "raytracer/plane_grid.h"
#include "raytracer/sphere.h"

namespace rt {

// A bounding volume hierarchy over every primitive below the group, built with the binned
// surface area heuristic (Wald, "On fast Construction of SAH-based Bounding Volume
// Hierarchies", 2007). Leaves keep their depth-first index: ties go to the lowest.
struct Group::Accel {
    struct Node {
        BoundingBox box;
        uint32_t first = 0;  // leaf: first primitive; inner: right child (left is next)
        uint32_t count = 0;  // 0 for an inner node
        int axis = 0;
    };
    using Primitive = FlatPrimitive;
    std::vector<Primitive> primitives;  // depth-first
    // Primitives that reach to infinity (planes): neither structure can place them, so every
    // ray tests them, after the structure's walk (ties still go to the earlier one).
    std::vector<uint32_t> unbounded;
    BoundingBox bounds;  // of the bounded primitives
    // Each structure is built when first needed: an orthographic render never needs the BVH.
    std::atomic<bool> bvhBuilt{false};
    std::vector<Node> nodes;
    std::vector<uint32_t> leafPrimitives;  // primitive indices in leaf order
    // For the first parallel context seen; rays find it through Group::m_planeReady.
    std::unique_ptr<PlaneGrid> grid;
    std::mutex buildMutex;
};

namespace {

constexpr uint32_t kMaxLeafSize = 4;
constexpr int kBins = 16;

struct BuildItem {
    BoundingBox box;
    glm::dvec3 centroid;
    uint32_t index;  // into the depth-first primitive list
};

// Builds the subtree over items[begin, end) and returns its node index.
uint32_t buildNode(std::vector<Group::Accel::Node>& nodes, std::vector<BuildItem>& items,
                   uint32_t begin, uint32_t end, int depth);

}  // namespace

Group::Group(int numObjects) : m_numObjects(numObjects) {
    if (numObjects < 0) throw std::invalid_argument("a group cannot have a negative size");
}

Object3D* Group::getObject(int index) const {
    if (index < 0 || static_cast<size_t>(index) >= m_objects.size()) return nullptr;
    return m_objects[static_cast<size_t>(index)];
}

Group::~Group() = default;

void Group::addObject(int index, Object3D* object) {
    if (m_accel || m_frozen.load())
        throw std::logic_error("cannot add objects to a group after it was intersected");
    if (index < 0 || index >= getNumObjects())
        throw std::out_of_range("group index " + std::to_string(index) + " out of range");
    if (!object) throw std::invalid_argument("cannot add a null object to a group");
    if (static_cast<size_t>(index) >= m_objects.size())
        m_objects.resize(std::min(std::max(static_cast<size_t>(index) + 1, m_objects.size() * 2), static_cast<size_t>(m_numObjects)), nullptr);
    if (!m_objects[static_cast<size_t>(index)]) ++m_filled;
    m_objects[static_cast<size_t>(index)] = object;
}

void Group::addObject(int index, std::unique_ptr<Object3D> object) {
    addObject(index, object.get());
    m_owned.push_back(std::move(object));
}

void Group::build() {
    if (m_built.load(std::memory_order_acquire)) return;
    std::lock_guard lock(m_buildMutex);
    if (!m_accel) buildOnce();
    m_built.store(true, std::memory_order_release);
}

void Group::buildOnce() {
    auto accel = std::make_unique<Accel>();
    // Depth-first flattening, with an explicit stack: nesting depth must not cost stack.
    std::vector<std::pair<const Group*, size_t>> stack{{this, 0}};
    while (!stack.empty()) {
        auto& [group, next] = stack.back();
        if (next == group->m_objects.size()) {
            stack.pop_back();
            continue;
        }
        Object3D* child = group->m_objects[next++];
        if (!child) continue;
        if (const auto* sub = dynamic_cast<const Group*>(child)) {
            sub->m_frozen.store(true);  // its objects are now part of ours
            stack.emplace_back(sub, 0);
        } else {
            accel->primitives.push_back({child, dynamic_cast<const Sphere*>(child),
                                         static_cast<uint32_t>(accel->primitives.size())});
        }
    }
    for (uint32_t i = 0; i < accel->primitives.size(); ++i) {
        const BoundingBox box = accel->primitives[i].object->boundingBox();
        if (box.unbounded())
            accel->unbounded.push_back(i);
        else
            accel->bounds.extend(box);
    }
    m_accel = std::move(accel);
}

namespace {

void buildBvh(Group::Accel& accel) {
    std::vector<BuildItem> items;
    items.reserve(accel.primitives.size());
    for (size_t i = 0; i < accel.primitives.size(); ++i) {
        BuildItem item;
        item.box = accel.primitives[i].object->boundingBox();
        if (item.box.unbounded()) continue;  // in accel.unbounded
        item.centroid = item.box.center();
        item.index = static_cast<uint32_t>(i);
        items.push_back(item);
    }    if (!items.empty()) {
        accel.nodes.reserve(2 * items.size() / kMaxLeafSize + 1);
        buildNode(accel.nodes, items, 0, static_cast<uint32_t>(items.size()), 0);
    }
    accel.leafPrimitives.resize(items.size());
    for (size_t i = 0; i < items.size(); ++i) accel.leafPrimitives[i] = items[i].index;
}

}  // namespace

namespace {

uint32_t makeLeaf(std::vector<Group::Accel::Node>& nodes, const std::vector<BuildItem>& items,
                  uint32_t begin, uint32_t end) {
    Group::Accel::Node node;
    for (uint32_t i = begin; i < end; ++i) node.box.extend(items[i].box);
    node.first = begin;
    node.count = end - begin;
    nodes.push_back(node);
    return static_cast<uint32_t>(nodes.size() - 1);
}

// An inner node over [begin, mid) and [mid, end); the left child follows it directly.
uint32_t makeInner(std::vector<Group::Accel::Node>& nodes, std::vector<BuildItem>& items,
                   uint32_t begin, uint32_t mid, uint32_t end, int axis, int depth) {
    const uint32_t self = static_cast<uint32_t>(nodes.size());
    nodes.emplace_back();
    buildNode(nodes, items, begin, mid, depth + 1);
    const uint32_t right = buildNode(nodes, items, mid, end, depth + 1);
    nodes[self].box = nodes[self + 1].box;
    nodes[self].box.extend(nodes[right].box);
    nodes[self].first = right;
    nodes[self].axis = axis;
    return self;
}

uint32_t buildNode(std::vector<Group::Accel::Node>& nodes, std::vector<BuildItem>& items,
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
        return makeInner(nodes, items, begin, begin + n / 2, end, axis, depth);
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

    return makeInner(nodes, items, begin, mid, end, axis, depth);
}

// The interval of t over which the ray is inside the box widened by pad, with each end
// rounded outward past the three roundings of (bound - o) * invDir (pbrt-v4 uses the same
// 1 + 2 gamma(3) factor). Conservative: it may report a box that the ray misses, never the
// other way round.
bool rayOverlapsBox(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& invD,
                    const BoundingBox& box, double pad, double tMin, double tMax, double& tNear) {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        const double bMin = box.min[i] - pad;
        const double bMax = box.max[i] + pad;
        if (d[i] == 0) {
            if (o[i] < bMin || o[i] > bMax) return false;
            continue;
        }
        double t1 = (bMin - o[i]) * invD[i];
        double t2 = (bMax - o[i]) * invD[i];
        if (t1 > t2) std::swap(t1, t2);
        t1 -= 2 * gamma(3) * std::fabs(t1);
        t2 += 2 * gamma(3) * std::fabs(t2);
        if (t1 > lo) lo = t1;
        if (t2 < hi) hi = t2;
    }
    tNear = lo;
    return lo <= hi && hi >= tMin && lo <= tMax;
}

}  // namespace


void Group::prepare(const RayContext& context) {
    build();
    Accel& accel = *m_accel;
    std::lock_guard lock(accel.buildMutex);
    if (context.parallel && !accel.grid) {
        accel.grid = buildPlaneGrid(accel.primitives, context);
        m_planeReady.store(&accel, std::memory_order_release);
    } else if (!context.parallel && !accel.bvhBuilt.load(std::memory_order_relaxed)) {
        buildBvh(accel);
        accel.bvhBuilt.store(true, std::memory_order_release);
    }
}

namespace {

// The nearest hit along one ray among a group's primitives. The hit it starts from counts as
// earlier than all of them, so it is only ever replaced by a strictly nearer one: it can be
// updated in place. With a depth origin (depth_origin.h), the depths it is given and keeps
// are offsets from it.
class NearestHit {
public:
    NearestHit(const Group::Accel& accel, const Ray& ray, Hit& best, float tmin,
               const DepthOrigin* origin = nullptr)
        : m_accel(accel), m_ray(ray), m_best(best), m_tmin(tmin), m_origin(origin) {
        // A hit from elsewhere is re-expressed from this origin (its t and bound unchanged).
        if (best.hasHit() && best.getDepthOrigin() != origin) [[unlikely]] {
            const Bounded whole{best.getT(), best.getTError()};
            best.setFromOrigin(origin, fromThisOrigin(whole), whole, best.getMaterial(), best.getObject(),
                               best.getIntersectionPoint());
        }
    }

    const Hit& best() const { return m_best; }
    bool changed() const { return m_changed; }
    // No hit farther than this (as an offset from the origin) can replace the best one.
    double limit() const { return m_best.getDepthOffset().value + m_best.getDepthOffset().error; }

    // Keeps a hit at t on prim if it is nearer than the best (or as near and earlier).
    void keep(Bounded t, const Group::Accel::Primitive& prim, const Material* material) {
        const int s = m_best.hasHit() ? compareDepths(m_ray, m_origin, t, *prim.object, m_best, m_tmin) : -1;
        if (s < 0 || (s == 0 && static_cast<int64_t>(prim.order) < m_bestOrder)) {
            if (m_origin) {
                const Bounded whole = m_origin->total(t);
                m_best.setFromOrigin(m_origin, t, whole, material, prim.object, m_ray.pointAtParameter(whole.value));
            } else {
                m_best.set(t.value, t.error, material, prim.object, m_ray.pointAtParameter(t.value));
            }
            m_bestOrder = prim.order;
            m_changed = true;
        }
    }

    // Tests primitive i with its own intersection code and keeps what it finds.
    void consider(uint32_t i) {
        const Group::Accel::Primitive& prim = m_accel.primitives[i];
        std::optional<Bounded> t;
        const Material* material = prim.object->getMaterial();
        if (prim.sphere) {
            t = prim.sphere->nearestT(m_ray, m_tmin);
        } else {
            Hit own;
            if (prim.object->intersect(m_ray, own, m_tmin)) {
                t = Bounded{own.getT(), own.getTError()};
                material = own.getMaterial();
            }
        }
        if (t) keep(fromThisOrigin(*t), prim, material);
    }

    // Whether the ray, exactly, meets the sphere (for tmin = -infinity, the plane kernel's).
    // (The exact ray is not kept for the next such test of this ray: a member of its size
    // would cost every ray, and a second undecided sphere along one ray is rare.)
    [[gnu::noinline]] bool exactlyMeets(const Sphere& sphere) const {
        return sphere.exactDepth(m_ray.context().exactSource->exactRay(m_ray.sample()), m_tmin).has_value();
    }

private:
    // A whole t as an offset from the origin.
    Bounded fromThisOrigin(Bounded t) const { return m_origin ? t - m_origin->approx() : t; }

    const Group::Accel& m_accel;
    const Ray& m_ray;
    Hit& m_best;
    float m_tmin;
    const DepthOrigin* m_origin;
    int64_t m_bestOrder = -1;
    bool m_changed = false;
};

// Tests the disc of entry e against the ray at (u, v) of the plane grid. planeFast: decide
// spheres with the plane kernel below (the exact method with no tmin), else with their own
// code.
[[gnu::always_inline]] inline void considerInPlane(const Group::Accel& accel, const PlaneGrid& grid, const PlaneGrid::Entry& e,
                            double u, double v, bool planeFast, NearestHit& nearest) {
    const double du = u - e.u, dv = v - e.v;
    const double q = du * du + dv * dv;
    if (q > e.reach2) return;
    const PlaneGrid::SphereInPlane& ps = grid.spheres[e.primitive];
    if (!planeFast || !ps.isSphere()) {
        nearest.consider(e.primitive);
        return;
    }
    // The exact method in plane coordinates: the perpendicular from the centre to the ray
    // is (du, dv), so g = r^2 - du^2 - dv^2 and the near root is t = z - sqrt(g); g errs
    // by at most the sphere's discriminantError (buildPlaneGrid).
    const double g = ps.radius2 - q;
    const double eg = ps.discriminantError;
    if (g + eg < 0) return;  // certainly a miss
    if (g - eg <= 0) {       // too close to tell: exactly, in the frame if the grid has one
        if (!grid.exactFrame) {
            nearest.consider(e.primitive);
            return;
        }
        if (!nearest.exactlyMeets(*accel.primitives[e.primitive].sphere)) return;
    }
    const Group::Accel::Primitive& prim = accel.primitives[e.primitive];
    nearest.keep(Bounded{ps.z, ps.coordinateError} - sqrtOfNonNegative(Bounded{g, eg}), prim,
                 prim.object->getMaterial());
}

// The discs covering the ray's cell of the plane grid, nearest first, until the next one lies
// behind the nearest hit. False if the ray must go on in the grid's tree: it got to the end of
// a list that ends early.
bool intersectInCell(const Group::Accel& accel, const PlaneGrid& grid, size_t cell, double u, double v,
                     bool planeFast, NearestHit& nearest) {
    const uint64_t begin = grid.cellStart[cell], end = grid.cellStart[cell + 1];
    for (uint64_t k = begin; k < end; ++k) {
        const PlaneGrid::Entry& e = grid.cellEntry(k);
        if (e.tNear > nearest.limit()) return true;  // all the rest are behind
        considerInPlane(accel, grid, e, u, v, planeFast, nearest);
    }
    // (A kContinueInTree entry, always last, is passed over as a disc no ray reaches.)
    return end == begin || grid.cellEntry(end - 1).primitive != PlaneGrid::kContinueInTree;
}

// Every disc of the grid's tree that may hold the ray and may start before its nearest hit,
// nearer nodes first. It finds again what the cell's list held: a primitive is never nearer
// than itself.
void intersectInTree(const Group::Accel& accel, const PlaneGrid& grid, double u, double v, bool planeFast,
                     NearestHit& nearest) {
    uint32_t stack[64];  // the tree halves at every level: at most 33 deep
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const uint32_t index = stack[--top];
        const PlaneGrid::TreeNode& node = grid.tree[index];
        if (node.tNear > nearest.limit()) continue;
        const double du = u - node.u, dv = v - node.v;
        if (du * du + dv * dv > node.reach2) continue;
        if (node.count > 0) {
            for (uint32_t k = node.first; k < node.first + node.count; ++k) {
                const PlaneGrid::Entry& e = grid.treeEntry(k);
                if (e.tNear <= nearest.limit())
                    considerInPlane(accel, grid, e, u, v, planeFast, nearest);
            }
            continue;
        }
        // The child that starts nearer is visited first: pushed last.
        const uint32_t left = index + 1, right = node.first;
        const bool leftFirst = grid.tree[left].tNear <= grid.tree[right].tNear;
        stack[top++] = leftFirst ? right : left;
        stack[top++] = leftFirst ? left : right;
    }
}

// Every primitive whose box the ray may cross, nearer boxes first.
void intersectBvh(const Group::Accel& accel, const Ray& r, float tmin, NearestHit& nearest) {
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    const glm::dvec3 invD(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
    // The exact ray may lie up to originError + directionError * |t| away from this one; t is
    // at most the L1 distance from the origin to the far side of the bounds.
    double reach = 0.0;
    for (int i = 0; i < 3; ++i)
        reach += std::max(std::fabs(o[i] - accel.bounds.min[i]), std::fabs(o[i] - accel.bounds.max[i]));
    const double pad =
        roundBoundUp(ctx.originError + (ctx.directionError + 4 * kUnitRoundoff) * reach * 2);

    uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Group::Accel::Node& node = accel.nodes[stack[--top]];
        double tNear;
        const double tLimit = nearest.best().getT() + nearest.best().getTError();
        if (!rayOverlapsBox(o, d, invD, node.box, pad, tmin, tLimit, tNear)) continue;
        if (node.count == 0) {
            // Visit the nearer child first: push it last.
            const uint32_t left = static_cast<uint32_t>(&node - accel.nodes.data()) + 1;
            const uint32_t right = node.first;
            if (d[node.axis] < 0) {
                stack[top++] = left;
                stack[top++] = right;
            } else {
                stack[top++] = right;
                stack[top++] = left;
            }
            continue;
        }
        for (uint32_t i = node.first; i < node.first + node.count; ++i)
            nearest.consider(accel.leafPrimitives[i]);
    }
}

}  // namespace

bool Group::intersect(const Ray& r, Hit& h, float tmin) {
    // The common case first: a ray of the context the plane grid was built for, within the
    // view (a screen point outside (0,0)..(1,1) goes through the BVH).
    if (const Accel* accel = m_planeReady.load(std::memory_order_acquire)) {
        const PlaneGrid& grid = *accel->grid;
        const double u = r.planeU();
        const double v = r.planeV();
        const bool noTMin = tmin == -std::numeric_limits<float>::infinity();
        if (grid.contextId == r.context().id && std::fabs(u) <= grid.rayLimit && std::fabs(v) <= grid.rayLimit &&
            (noTMin || !grid.leavesOutHidden)) [[likely]] {
            NearestHit nearest(*accel, r, h, tmin, grid.origin.get());
            size_t cell;
            if (grid.cellOf(u, v, cell)) {
                // The plane kernel computes the exact method's answer for the nearer root;
                // the other methods, and a finite tmin, keep their own formulas.
                const bool planeFast = grid.exactKernel && noTMin;
                if (!intersectInCell(*accel, grid, cell, u, v, planeFast, nearest))
                    intersectInTree(*accel, grid, u, v, planeFast, nearest);
            }
            for (const uint32_t i : accel->unbounded) nearest.consider(i);
            return nearest.changed();
        }
    }
    return intersectOther(r, h, tmin);
}

bool Group::intersectOther(const Ray& r, Hit& h, float tmin) {
    build();
    const Accel& accel = *m_accel;
    if (accel.primitives.empty()) return false;
    const RayContext& ctx = r.context();
    if (ctx.parallel && !m_planeReady.load(std::memory_order_acquire)) {
        prepare(ctx);  // the grid, for this and the next rays of this context
        return intersect(r, h, tmin);
    }
    NearestHit nearest(accel, r, h, tmin);
    if (!accel.bvhBuilt.load(std::memory_order_acquire)) prepare(RayContext{});
    if (!accel.nodes.empty()) intersectBvh(accel, r, tmin, nearest);
    for (const uint32_t i : accel.unbounded) nearest.consider(i);
    return nearest.changed();
}

const DepthOrigin* Group::depthOrigin(const RayContext& context) const {
    const Accel* accel = m_planeReady.load(std::memory_order_acquire);
    if (!accel || accel->grid->contextId != context.id) return nullptr;
    return accel->grid->origin.get();
}

BoundingBox Group::boundingBox() const {
    BoundingBox box;
    for (const Object3D* child : m_objects)
        if (child) box.extend(child->boundingBox());
    return box;
}

glm::dvec3 Group::normalAt(const Ray&, const Hit&, float) const {
    // A hit always names the primitive it was found on, never a group.
    return glm::dvec3(0.0);
}

std::optional<exact::Depth> Group::exactDepth(const exact::ExactRay&, float) const {
    // A hit always names the primitive it was found on, never a group.
    return std::nullopt;
}

}  // namespace rt
