#include "raytracer/group.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <numeric>
#include <optional>

#include <glm/geometric.hpp>

#include "raytracer/depth_order.h"
#include "raytracer/depth_origin.h"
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
    struct Primitive {
        Object3D* object = nullptr;
        const Sphere* sphere = nullptr;  // the same object when it is a sphere: no virtual call
        uint32_t order = 0;              // depth-first index below the group
    };
    // For parallel rays (an orthographic camera): every primitive projects to a disc in the
    // plane of the ray origins. A uniform grid over that plane lists, per cell, the discs that
    // may cover it, nearest first, so a ray tests only what covers its origin and stops as
    // soon as the next disc lies behind its nearest hit.
    struct PlaneEntry {
        double u, v;       // the disc's centre in the plane
        double reach2;     // (radius + pad)^2: no ray farther from the centre can hit
        double tNear;      // no ray hits the primitive at a smaller t
        uint32_t primitive;
    };
    // A sphere as seen by the parallel rays: its depth along them; its centre's plane
    // coordinates (u, v) are in its PlaneEntry. Each of u, v and z is within coordinateError
    // of the exact one (see buildPlaneGrid).
    struct PlaneSphere {
        double z = 0;                // from PlaneGrid::origin
        double radius2 = 0;          // radius^2 as rounded
        double coordinateError = 0;  // of u, v and z alike
        double discriminantError = 0;  // of g = radius2 - du^2 - dv^2, for any ray of the grid
        bool isSphere = false;
    };
    struct PlaneGrid {
        // The RayContext::id it was built for; never matches if that was 0 (ids count from 1).
        uint64_t contextId = 0;
        bool exactKernel = false;  // the context's method is the exact one: the plane kernel decides
        // The context can rebuild its rays exactly (exact.h): a sphere the plane kernel cannot
        // decide is settled exactly in the frame, and spheres whose double plane coordinates
        // would be too coarse (a camera far away) have them worked out exactly.
        bool exactFrame = false;
        // Some entries hold only for tmin = -infinity (spheres placed by their exact plane
        // coordinates, padded for the plane kernel alone): other rays take the BVH.
        bool onlyForNearest = false;
        // Spheres' depths z, and the hits found here, are offsets from this (null: from the
        // plane of the ray origins).
        std::unique_ptr<DepthOrigin> origin;
        double rayLimit = 0;     // rays with |u|, |v| <= rayLimit are decided here
        std::vector<PlaneSphere> spheres;  // by primitive index
        double view = 0;         // |u|, |v| <= view for every ray of that context
        double u0 = 0, v0 = 0, invCell = 0;
        int nu = 0, nv = 0;
        double nuLimit = 0, nvLimit = 0;  // nu and nv as doubles, for the per-ray test
        std::vector<uint32_t> cellStart;  // nu * nv + 1 offsets into entries
        std::vector<PlaneEntry> entries;
    };
    std::vector<Primitive> primitives;  // depth-first
    BoundingBox bounds;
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
    for (const auto& prim : accel->primitives) accel->bounds.extend(prim.object->boundingBox());
    m_accel = std::move(accel);
}

namespace {

void buildBvh(Group::Accel& accel) {
    std::vector<BuildItem> items(accel.primitives.size());
    for (size_t i = 0; i < items.size(); ++i) {
        items[i].box = accel.primitives[i].object->boundingBox();
        items[i].centroid = items[i].box.center();
        items[i].index = static_cast<uint32_t>(i);
    }
    if (!items.empty()) {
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

namespace {

// floor(x) clamped to 0..n-1, for any x (a plain cast is undefined beyond int's range).
int cellIndex(double x, int n) {
    if (!(x >= 0)) return 0;
    if (x >= n - 1) return n - 1;
    return static_cast<int>(x);
}

// Spheres with exactly the same centre (however written: scene_number.h) never show but for
// the largest, for tmin = -infinity: a line that meets the smaller one meets the larger one
// strictly earlier; of equal ones the earliest in depth-first order wins every tie. So they
// are left out of the grid (which then holds for the plane kernel alone): where doubles
// cannot tell their radii apart, every pixel they cover would take exact arithmetic once for
// each of them; where they can, each pixel would still test every shell below the outermost.
// Two kinds of candidates are found without a search over the whole scene: neighbours in
// depth-first order (shells as one writes them), and entries whose tNear are nearly equal
// (radii closer than doubles separate: equal centres have equal plane coordinates in double,
// so such spheres are neighbours in the entries sorted by tNear).
void hideInnerConcentricSpheres(const Group::Accel& accel, Group::Accel::PlaneGrid& grid,
                                std::vector<Group::Accel::PlaneEntry>& entries) {
    std::vector<bool> hidden(accel.primitives.size(), false);
    bool any = false;
    // Of a and b, same centre, hides the one that cannot show; returns whether a is hidden.
    auto hideInner = [&](uint32_t a, uint32_t b) {
        const Group::Accel::Primitive& pa = accel.primitives[a];
        const Group::Accel::Primitive& pb = accel.primitives[b];
        const int s = pa.sphere->compareExactRadius(*pb.sphere);
        const bool aHidden = s < 0 || (s == 0 && pb.order < pa.order);
        hidden[aHidden ? a : b] = true;
        any = true;
        return aHidden;
    };
    // Runs in depth-first order: the largest of a run survives it.
    uint32_t keeper = 0;
    for (uint32_t i = 1; i < accel.primitives.size(); ++i) {
        const Sphere* s = accel.primitives[i].sphere;
        const Sphere* k = accel.primitives[keeper].sphere;
        if (s && k && s->hasSameExactCenter(*k)) {
            if (!hideInner(keeper, i)) continue;
        }
        keeper = i;
    }
    // Nearly equal tNear: runs of entries within a window of the first one's tNear (radii equal
    // to within 2^-20 of the reach; beyond that the doubles decide), sorted by plane
    // coordinates so that equal centres are neighbours: each run costs m log m, even when a
    // whole layer of equal spheres shares one tNear.
    std::vector<size_t> run;
    for (size_t a = 0; a < entries.size();) {
        const double window = std::fabs(entries[a].tNear) * 0x1p-40 + squareRoot(entries[a].reach2) * 0x1p-20;
        size_t end = a + 1;
        while (end < entries.size() && entries[end].tNear - entries[a].tNear <= window) ++end;
        if (end - a > 1) {
            run.clear();
            for (size_t k = a; k < end; ++k)
                if (accel.primitives[entries[k].primitive].sphere) run.push_back(k);
            auto key = [&](size_t k) {
                return std::array<double, 3>{entries[k].u, entries[k].v, grid.spheres[entries[k].primitive].z};
            };
            std::sort(run.begin(), run.end(), [&](size_t x, size_t y) {
                return key(x) != key(y) ? key(x) < key(y) : entries[x].primitive < entries[y].primitive;
            });
            for (size_t k = 1, keep = 0; k < run.size(); ++k) {
                const uint32_t ik = entries[run[k]].primitive, ikeep = entries[run[keep]].primitive;
                if (hidden[ik]) continue;
                if (!hidden[ikeep] && key(run[k]) == key(run[keep]) &&
                    accel.primitives[ikeep].sphere->hasSameExactCenter(*accel.primitives[ik].sphere) &&
                    !hideInner(ikeep, ik))
                    continue;
                keep = k;
            }
        }
        a = end;
    }
    if (!any) return;
    size_t kept = 0;
    for (size_t a = 0; a < entries.size(); ++a)
        if (!hidden[entries[a].primitive]) entries[kept++] = entries[a];
    entries.resize(kept);
    grid.onlyForNearest = true;
}

// Builds the plane grid of accel's primitives for the parallel rays of context.
std::unique_ptr<Group::Accel::PlaneGrid> buildPlaneGrid(const Group::Accel& accel,
                                                         const RayContext& context) {
    const ParallelRays& rays = *context.parallel;
    auto grid = std::make_unique<Group::Accel::PlaneGrid>();
    grid->contextId = context.id != 0 ? context.id : std::numeric_limits<uint64_t>::max();
    grid->exactKernel = context.method == IntersectionMethod::Exact;
    const glm::dvec3& c = rays.planeOrigin;
    const double cMax = std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)});
    const bool single = context.method == IntersectionMethod::FloatAlgebraic ||
                        context.method == IntersectionMethod::FloatGeometric;
    // Rays start within extent of the plane origin: discs beyond cannot be hit.
    const double view = rays.extent * (1 + 16 * kUnitRoundoff) + context.originError * 4;
    grid->view = view;

    // The rays' own plane coordinates err by gamma(4) of their magnitude (Ray); with an exact
    // frame only rays of the view itself are decided here, so that bound is independent of
    // the camera's distance (view also covers world-space origins, which err with it).
    const double rayExtent = rays.extent * (1 + 16 * kUnitRoundoff);
    std::optional<exact::ExactRay> frameRay;  // any exact ray of the frame: its field and frame
    if (grid->exactKernel && context.exactSource) {
        frameRay = context.exactSource->exactRay(ScreenSample{});
        grid->exactFrame = frameRay->plane != nullptr;
    }
    grid->rayLimit = grid->exactFrame ? rayExtent : view;

    // A primitive's plane coordinates in double (worked out twice for the few it takes to find
    // the first sphere placed exactly, rather than kept: a temporary per primitive would add
    // to the peak memory of a large scene).
    struct Placed {
        double u = 0, v = 0, z = 0, radius = 0, pad = 0, err = 0;
        bool skip = false;
        bool inExactFrame = false;  // a sphere whose coordinates are worked out exactly
    };
    auto placeInDouble = [&](uint32_t i) {
        const Group::Accel::Primitive& prim = accel.primitives[i];
        Placed p;
        glm::dvec3 center;
        double pMax;
        if (prim.sphere) {
            center = prim.sphere->getCenter();
            p.radius = prim.sphere->getRadius();
            pMax = std::max({std::fabs(center.x), std::fabs(center.y), std::fabs(center.z)});
        } else {
            // Any other primitive: the sphere around its bounding box.
            const BoundingBox box = prim.object->boundingBox();
            if (box.empty()) {
                p.skip = true;
                return p;
            }
            center = box.center();
            const glm::dvec3 half = (box.max - box.min) * 0.5;
            p.radius = squareRoot(glm::dot(half, half)) * (1 + 4 * kUnitRoundoff);
            pMax = std::max({std::fabs(box.min.x), std::fabs(box.min.y), std::fabs(box.min.z),
                             std::fabs(box.max.x), std::fabs(box.max.y), std::fabs(box.max.z)});
        }
        const glm::dvec3 rel = center - c;
        p.u = glm::dot(rel, rays.axisU);
        p.v = glm::dot(rel, rays.axisV);
        p.z = glm::dot(rel, rays.direction);
        // How far the computed plane coordinates (of this centre, and of a ray origin, which
        // is computed from u and v within originError) may be from the exact ones: the
        // rounding of the inputs and of the dot products (gamma(4) of the magnitudes) and the
        // basis error over the distance; quadrupled, since a generous pad costs only a few
        // extra candidates, which the exact test then rejects.
        const double distance = std::fabs(rel.x) + std::fabs(rel.y) + std::fabs(rel.z);
        p.pad = 4 * (context.originError + (distance + 2 * rays.extent) * (2 * rays.basisError + gamma(4)) +
                     gamma(2) * (pMax + cMax) + kUnderflowSlack);
        if (single)  // single precision errs near silhouettes by about 2^-24 of the magnitudes
            p.pad += 0x1p-16 * (pMax + cMax + p.radius + distance + rays.extent);
        if (prim.sphere) {
            // |u - u*| for u = fl(fl(center - c) . axisU), u* = (center* - c*) . axisU*: the
            // rounded inputs (u (|center| + |c|) per component), the subtraction and the dot
            // product (gamma(4) of |rel|), and the basis error over |rel|; with L1 norms for
            // Euclidean ones and 4 for the factors of sqrt(3), the same for v and z.
            const double nc = std::fabs(c.x) + std::fabs(c.y) + std::fabs(c.z);
            const double np = std::fabs(center.x) + std::fabs(center.y) + std::fabs(center.z);
            p.err = roundBoundUp(4 * (kUnitRoundoff * (np + nc) + distance * (rays.basisError + gamma(4))));
            // Coordinates coarser than 2^-24 of the radius (a camera far from the sphere, or a
            // sphere far from the origin) would leave the kernel undecided at a visible share
            // of its pixels: those are worked out exactly, once.
            p.inExactFrame = grid->exactFrame && p.err > 0x1p-24 * p.radius;
        }
        return p;
    };
    std::optional<uint32_t> firstInExactFrame;
    for (uint32_t i = 0; i < accel.primitives.size() && !firstInExactFrame; ++i)
        if (placeInDouble(i).inExactFrame) firstInExactFrame = i;

    // The depth origin: for spheres placed exactly, the exact depth t0 = s0 |D| of the first
    // one's centre (D the camera's direction as written, |D| = sqrt(delta): every centre's
    // depth is a rational multiple of it, see PlaneFrame), so that the others' offsets from it
    // are exact differences of rationals, times |D|.
    exact::Number originInField;  // t0 as an element of the field
    if (firstInExactFrame) {
        const exact::Tower& field = frameRay->field;
        const exact::Number& root = frameRay->plane->direction.root;  // |D|
        const auto rootValue = roundedInField(field, root);
        size_t term = 0;  // the one basis element of root: 1 or sqrt(R_k)
        int terms = 0;
        for (size_t k = 0; k < root.size(); ++k)
            if (sgn(root[k]) != 0) {
                term = k;
                ++terms;
            }
        const bool oneTerm = terms == 1 && (term & (term - 1)) == 0;
        int level = 0;
        while (term > (size_t{1} << level)) ++level;
        const bool rationalRadicand = term == 0 || exact::isRational(field.radicand(level));
        std::unique_ptr<Sphere::ExactInFrame> holder;
        const exact::Number& pz = accel.primitives[*firstInExactFrame].sphere->inFrame(*frameRay, holder).pz;
        if (rootValue && oneTerm && rationalRadicand) {
            const exact::Rational s0 = pz[term] / root[term];
            const exact::Rational scale = s0 * root[term];
            grid->origin = std::make_unique<DepthOrigin>(scale, term == 0 ? exact::Rational(1) : field.radicand(level)[0]);
            originInField = field.scale(root, s0);
        }
    }
    const bool anyInExactFrame = grid->origin != nullptr;  // else every sphere stays in double
    const DepthOrigin* origin = grid->origin.get();

    std::vector<Group::Accel::PlaneEntry> entries;
    entries.reserve(accel.primitives.size());
    grid->spheres.resize(accel.primitives.size());
    for (uint32_t i = 0; i < accel.primitives.size(); ++i) {
        const Group::Accel::Primitive& prim = accel.primitives[i];
        Placed p = placeInDouble(i);
        if (p.skip) continue;
        p.inExactFrame = p.inExactFrame && anyInExactFrame;
        double z = p.z;
        double zError = 0;  // of z as an offset from the origin, beyond p.err
        std::optional<Bounded> u, v, zOffset;
        if (p.inExactFrame) {
            // The centre's exact plane coordinates, rounded: errors of their own magnitude.
            std::unique_ptr<Sphere::ExactInFrame> holder;
            const Sphere::ExactInFrame& exactPlace = prim.sphere->inFrame(*frameRay, holder);
            const exact::Tower& field = frameRay->field;
            u = roundedInField(field, exactPlace.pu);
            v = roundedInField(field, exactPlace.pv);
            zOffset = roundedInField(field, field.sub(exactPlace.pz, originInField));
        }
        if (u && v && zOffset) {
            p.u = u->value;
            p.v = v->value;
            z = zOffset->value;
            p.err = std::max({u->error, v->error, zOffset->error});
            // Past the disc test only the plane kernel (tmin = -infinity) meets this sphere: the
            // pad covers its coordinates and the rays' (gamma(4) of rayExtent).
            p.pad = 4 * (p.err + gamma(4) * rayExtent + kUnderflowSlack);
            grid->onlyForNearest = true;
        } else if (origin) {
            // Measured from the origin: t0's rounding and the subtraction's.
            const Bounded offset = Bounded{p.z, 0} - origin->approx();
            z = offset.value;
            zError = offset.error;
        }
        const double reach = (p.radius + p.pad) * (1 + 4 * kUnitRoundoff);
        if (std::fabs(p.u) - reach > view || std::fabs(p.v) - reach > view) continue;
        const double reach2 = reach * reach * (1 + 4 * kUnitRoundoff);
        const Bounded near = Bounded{z, zError} - exactly(reach);
        entries.push_back({p.u, p.v, reach2, near.value - near.error, i});
        if (prim.sphere) {
            // The plane kernel's g = r^2 - du^2 - dv^2 (Group::intersect) errs by at most
            //   2 (4u r^2 + e_u (2|du| + e_u) + e_v (2|dv| + e_v) + gamma(2) q + u |g|),
            // the errors of u (gamma(4)|u|, see Ray) and of the centre's coordinates followed
            // through |du'^2 - du^2| <= e (2|du'| + e), plus the roundings of r^2 and of the
            // sums, doubled for the roundings of the bound itself. For every ray of the grid
            // |u|, |v| <= rayLimit and, past its disc test, q <= reach2, so |du|, |dv| <= reach
            // (1 + 16u) and |g| <= r^2 + reach2: one bound serves all, worked out here.
            const double r2 = p.radius * p.radius;
            const double duMax = reach * (1 + 16 * kUnitRoundoff);
            const double eu = p.err + gamma(4) * grid->rayLimit + kUnitRoundoff * duMax;
            const double eg = roundBoundUp(2 * (4 * kUnitRoundoff * r2 + 2 * eu * (2 * duMax + eu) +
                                                gamma(2) * reach2 + kUnitRoundoff * (r2 + reach2)) +
                                           kUnderflowSlack);
            grid->spheres[i] = {z, r2, roundBoundUp(p.err + zError), eg, true};
        }
    }
    // Nearest first; among equal depths, the depth-first order.
    std::sort(entries.begin(), entries.end(), [&](const auto& a, const auto& b) {
        if (a.tNear != b.tNear) return a.tNear < b.tNear;
        return accel.primitives[a.primitive].order < accel.primitives[b.primitive].order;
    });

    if (grid->exactFrame) hideInnerConcentricSpheres(accel, *grid, entries);

    // About two cells per disc, over the part of the plane the rays cover.
    double uMin = view, uMax = -view, vMin = view, vMax = -view;
    for (const auto& e : entries) {
        const double reach = squareRoot(e.reach2);
        uMin = std::min(uMin, e.u - reach);
        uMax = std::max(uMax, e.u + reach);
        vMin = std::min(vMin, e.v - reach);
        vMax = std::max(vMax, e.v + reach);
    }
    uMin = std::max(uMin, -view);
    vMin = std::max(vMin, -view);
    uMax = std::min(uMax, view);
    vMax = std::min(vMax, view);
    if (entries.empty() || !(uMax > uMin) || !(vMax > vMin)) {
        grid->nu = grid->nv = 1;
        grid->nuLimit = grid->nvLimit = 1;
        grid->u0 = uMin;
        grid->v0 = vMin;
        grid->invCell = 0;
        grid->cellStart = {0, static_cast<uint32_t>(entries.size())};
        grid->entries = std::move(entries);
        return grid;
    }
    const double width = uMax - uMin, height = vMax - vMin;
    // At least 32 x 32 cells: with few discs, coarser cells would make every ray test discs
    // that cover only a corner of its cell.
    const double targetCells = std::clamp(2.0 * static_cast<double>(entries.size()), 1024.0, double(1 << 22));
    double cell = squareRoot(width * height / targetCells);
    cell = std::max({cell, width / 4096, height / 4096});
    grid->nu = cellIndex(std::ceil(width / cell), 4097);  // 1 to 4096: NaN-safe
    grid->nv = cellIndex(std::ceil(height / cell), 4097);
    grid->nu = std::max(grid->nu, 1);
    grid->nv = std::max(grid->nv, 1);
    grid->nuLimit = grid->nu;
    grid->nvLimit = grid->nv;
    grid->u0 = uMin;
    grid->v0 = vMin;
    grid->invCell = 1.0 / cell;

    // Counting sort into cells; a disc goes into every cell its bounding square touches.
    auto cellRange = [&](const Group::Accel::PlaneEntry& e, int& iu0, int& iu1, int& iv0, int& iv1) {
        const double reach = squareRoot(e.reach2) * (1 + 4 * kUnitRoundoff);
        iu0 = cellIndex((e.u - reach - grid->u0) * grid->invCell, grid->nu);
        iu1 = cellIndex((e.u + reach - grid->u0) * grid->invCell, grid->nu);
        iv0 = cellIndex((e.v - reach - grid->v0) * grid->invCell, grid->nv);
        iv1 = cellIndex((e.v + reach - grid->v0) * grid->invCell, grid->nv);
    };
    const size_t cells = static_cast<size_t>(grid->nu) * static_cast<size_t>(grid->nv);
    std::vector<uint32_t> counts(cells + 1, 0);
    for (const auto& e : entries) {
        int iu0, iu1, iv0, iv1;
        cellRange(e, iu0, iu1, iv0, iv1);
        for (int iv = iv0; iv <= iv1; ++iv)
            for (int iu = iu0; iu <= iu1; ++iu) ++counts[static_cast<size_t>(iv) * grid->nu + iu + 1];
    }
    std::partial_sum(counts.begin(), counts.end(), counts.begin());
    grid->cellStart = counts;
    grid->entries.resize(counts.back());
    for (const auto& e : entries) {
        int iu0, iu1, iv0, iv1;
        cellRange(e, iu0, iu1, iv0, iv1);
        for (int iv = iv0; iv <= iv1; ++iv)
            for (int iu = iu0; iu <= iu1; ++iu)
                grid->entries[counts[static_cast<size_t>(iv) * grid->nu + iu]++] = e;
    }
    return grid;
}

}  // namespace

void Group::prepare(const RayContext& context) {
    build();
    Accel& accel = *m_accel;
    std::lock_guard lock(accel.buildMutex);
    if (context.parallel && !accel.grid) {
        accel.grid = buildPlaneGrid(accel, context);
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
    bool exactlyMeets(const Sphere& sphere) const {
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

// The discs covering the ray's cell of the plane grid, nearest first, until the next one lies
// behind the nearest hit. planeFast: decide spheres with the plane kernel below (the exact
// method with no tmin), else with their own code.
void intersectInPlane(const Group::Accel& accel, const Group::Accel::PlaneGrid& grid, size_t cell,
                      double u, double v, bool planeFast, NearestHit& nearest) {
    for (uint32_t k = grid.cellStart[cell]; k < grid.cellStart[cell + 1]; ++k) {
        const Group::Accel::PlaneEntry& e = grid.entries[k];
        if (e.tNear > nearest.limit()) break;  // all the rest are behind
        const double du = u - e.u, dv = v - e.v;
        const double q = du * du + dv * dv;
        if (q > e.reach2) continue;
        const Group::Accel::PlaneSphere& ps = grid.spheres[e.primitive];
        if (!planeFast || !ps.isSphere) {
            nearest.consider(e.primitive);
            continue;
        }
        // The exact method in plane coordinates: the perpendicular from the centre to the ray
        // is (du, dv), so g = r^2 - du^2 - dv^2 and the near root is t = z - sqrt(g); g errs
        // by at most the sphere's discriminantError (buildPlaneGrid).
        const double g = ps.radius2 - q;
        const double eg = ps.discriminantError;
        if (g + eg < 0) continue;  // certainly a miss
        if (g - eg <= 0) {  // too close to tell: exactly, in the frame if the grid has one
            if (!grid.exactFrame) {
                nearest.consider(e.primitive);
                continue;
            }
            if (!nearest.exactlyMeets(*accel.primitives[e.primitive].sphere)) continue;
        }
        const Group::Accel::Primitive& prim = accel.primitives[e.primitive];
        nearest.keep(Bounded{ps.z, ps.coordinateError} - sqrtOfNonNegative(Bounded{g, eg}), prim,
                     prim.object->getMaterial());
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
        const Accel::PlaneGrid& grid = *accel->grid;
        const double u = r.planeU();
        const double v = r.planeV();
        // The plane kernel computes the exact method's answer for the nearer root; the other
        // methods, and a finite tmin, keep their own formulas, or take the BVH if the grid
        // holds for the plane kernel only.
        const bool planeFast = grid.exactKernel && tmin == -std::numeric_limits<float>::infinity();
        if (grid.contextId == r.context().id && std::fabs(u) <= grid.rayLimit && std::fabs(v) <= grid.rayLimit &&
            (planeFast || !grid.onlyForNearest)) [[likely]] {
            NearestHit nearest(*accel, r, h, tmin, grid.origin.get());
            const double fu = (u - grid.u0) * grid.invCell;
            const double fv = (v - grid.v0) * grid.invCell;
            if (fu >= 0 && fv >= 0 && fu < grid.nuLimit && fv < grid.nvLimit) {  // false for NaN too
                const size_t cell = static_cast<size_t>(fv) * static_cast<size_t>(grid.nu) +
                                    static_cast<size_t>(fu);
                intersectInPlane(*accel, grid, cell, u, v, planeFast, nearest);
            }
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
    intersectBvh(accel, r, tmin, nearest);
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

std::optional<exact::Depth> Group::exactDepth(const exact::ExactRay&, float) const {
    // A hit always names the primitive it was found on, never a group.
    return std::nullopt;
}

}  // namespace rt
