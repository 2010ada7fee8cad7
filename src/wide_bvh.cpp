#include "raytracer/wide_bvh.h"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "raytracer/directed_float.h"
#include "raytracer/nearest_hit.h"
#include "raytracer/robust.h"
#include "raytracer/sphere.h"
#include "raytracer/sphere_miss_filter.h"

namespace rt {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A child on the walk's stack: a node or a leaf, where the ray may enter its box, and (a
// packet's leaf) which node slot holds that box.
struct Pending {
    uint32_t child;
    uint32_t count;
    float tNear;
    uint32_t slot;  // node * 4 + child; no initializer: a stack of them is not to be zeroed per ray
};

// Float ray data, and the widening that makes a float slab test conservative (walk).
constexpr double kMaxInverse = 0x1p100;
constexpr float kDown = 1.0f - 0x1p-20f;
constexpr float kUp = 1.0f + 0x1p-20f;
// A ray's shift e per axis (floatRay) from its value in double: widened past the product's
// rounding, at least a normal float (2^-100), rounded to nearest float and then up by more
// than that rounding: no compare and step per axis.
constexpr double kShiftWiden = 1 + 0x1p-18;
constexpr double kShiftFloor = 0x1p-100;
constexpr float kShiftUp = 1.0f + 0x1p-20f;

// Whether float can take the ray; if so its origin, inverse direction and per-axis shift.
bool floatRay(const Ray& r, double pad, float* of, float* inv, float* e);

// Pushes the hit children of one node (hits[0, n), of four), the farthest first, so that the
// nearest is walked next. All four are copied, a fixed size (a copy of n compiles to a rep
// movs that costs more than a node's test); the stack keeps room for them.
inline void pushNearestLast(Pending* stack, int& top, Pending (&hits)[4], int n) {
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && hits[j - 1].tNear < hits[j].tNear; --j) std::swap(hits[j - 1], hits[j]);
    for (int i = 0; i < 4; ++i) stack[top + i] = hits[i];
    top += n;
}

// The double slab test of the old one-ray walk: the interval of t over which the ray is
// inside the box widened by pad, each end rounded outward past the three roundings of
// (bound - o) * invDir (pbrt-v4's 1 + 2 gamma(3) factor).
bool rayOverlapsBox(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& invD, const glm::dvec3& boxMin,
                    const glm::dvec3& boxMax, double pad, double tMin, double tMax, double& tNear) {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        const double bMin = boxMin[i] - pad;
        const double bMax = boxMax[i] + pad;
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

// In float, t = (bound - o) / d is computed as fl(fl(bound - of) * invf), with of and invf
// the origin and 1/d rounded to float: within 3.01 float roundings of (bound - of) / d, and
// (of - o) / d away from the t wanted. Each end is moved outward by a relative 2^-20 (kDown,
// kUp: over 16 float roundings, those three and the two of the widening itself) and by an
// absolute e per axis, bounding (|of - o| + pad) / |d| and underflow. A box is then culled
// only if the double ray, padded, misses it.
bool floatRay(const Ray& r, double pad, float* of, float* inv, float* e) {
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    for (int a = 0; a < 3; ++a) {
        const double invD = 1.0 / d[a];
        of[a] = static_cast<float>(o[a]);
        if (!(std::fabs(invD) < kMaxInverse) || !std::isfinite(of[a])) return false;
        inv[a] = static_cast<float>(invD);
        const double shift = (std::fabs(static_cast<double>(of[a]) - o[a]) + pad) * std::fabs(invD);
        e[a] = static_cast<float>(shift * kShiftWiden + kShiftFloor) * kShiftUp;
    }
    return true;
}

}  // namespace

WideBvh::Node WideBvh::singleLeafRoot(const BinaryNode& leaf) {
    Node root;
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 4; ++k) {
            root.bounds[a][0][k] = kInf;
            root.bounds[a][1][k] = -kInf;
            root.child[k] = root.count[k] = 0;
        }
    for (int a = 0; a < 3; ++a) {
        root.bounds[a][0][0] = leaf.lo[a];
        root.bounds[a][1][0] = leaf.hi[a];
    }
    root.child[0] = leaf.first;
    root.count[0] = leaf.count;
    return root;
}

void WideBvh::collapseInto(const std::vector<BinaryNode>& binary, std::vector<Node>& out,
                           std::vector<SubtreeLink>& links) {
    collapse(binary, 0, out, links);
}

// One wide node for the binary inner node at index: its children are the binary node's,
// with the largest inner ones replaced by their own children until there are four.
uint32_t WideBvh::collapse(const std::vector<BinaryNode>& binary, uint32_t index, std::vector<Node>& out,
                           std::vector<SubtreeLink>& links) {
    uint32_t kids[4] = {index + 1, binary[index].first, 0, 0};
    int n = 2;
    while (n < 4) {
        int widest = -1;
        double widestArea = -1;
        for (int k = 0; k < n; ++k) {
            const BinaryNode& b = binary[kids[k]];
            if (b.count == 0 && b.surfaceArea() > widestArea) {
                widest = k;
                widestArea = b.surfaceArea();
            }
        }
        if (widest < 0) break;
        const uint32_t split = kids[widest];
        kids[widest] = split + 1;
        kids[n++] = binary[split].first;
    }

    const uint32_t self = static_cast<uint32_t>(out.size());
    out.emplace_back();
    for (int k = 0; k < 4; ++k) {
        uint32_t child = 0;
        uint32_t count = 0;
        float lo[3] = {kInf, kInf, kInf};
        float hi[3] = {-kInf, -kInf, -kInf};
        if (k < n) {
            const BinaryNode& b = binary[kids[k]];
            for (int a = 0; a < 3; ++a) {
                lo[a] = b.lo[a];
                hi[a] = b.hi[a];
            }
            if (b.count == kSubtree) {
                links.push_back({self * 4 + static_cast<uint32_t>(k), b.first});
            } else if (b.count > 0) {
                child = b.first;
                count = b.count;
            } else {
                child = collapse(binary, kids[k], out, links);
            }
        }
        Node& node = out[self];  // collapse may have moved it
        for (int a = 0; a < 3; ++a) {
            node.bounds[a][0][k] = lo[a];
            node.bounds[a][1][k] = hi[a];
        }
        node.child[k] = child;
        node.count[k] = count;
    }
    return self;
}

void WideBvh::walk(const Ray& r, double pad, const FlatPrimitive* leaves, NearestHit& nearest) const {
    if (m_nodes.empty()) return;
    const glm::dvec3& d = r.getDirection();

    float of[3], inv[3], e[3];
    if (!floatRay(r, pad, of, inv, e)) {
        walkInDouble(r, pad, leaves, nearest);
        return;
    }
    int nearSide[3];
    for (int a = 0; a < 3; ++a) nearSide[a] = d[a] < 0 ? 1 : 0;
    const __m128 down = _mm_set1_ps(kDown);
    const __m128 up = _mm_set1_ps(kUp);
    const __m128 ox = _mm_set1_ps(of[0]), oy = _mm_set1_ps(of[1]), oz = _mm_set1_ps(of[2]);
    const __m128 ix = _mm_set1_ps(inv[0]), iy = _mm_set1_ps(inv[1]), iz = _mm_set1_ps(inv[2]);
    const __m128 ex = _mm_set1_ps(e[0]), ey = _mm_set1_ps(e[1]), ez = _mm_set1_ps(e[2]);
    const __m128 tMin = _mm_set1_ps(nearest.tmin());

    auto limitOf = [&nearest]() { return roundUpToFloat(nearest.best().getT() + nearest.best().getTError()); };
    float limit = limitOf();

    Pending stack[256];
    int top = 0;
    stack[top++] = Pending{0, 0, -kInf, 0};
    while (top > 0) {
        const Pending item = stack[--top];
        if (item.tNear > limit) continue;  // a nearer hit was found since it was pushed
        if (item.count > 0) {
            for (uint32_t i = item.child; i < item.child + item.count; ++i) nearest.consider(leaves[i]);
            limit = limitOf();
            continue;
        }
        const Node& node = m_nodes[item.child];
        auto slab = [&](int a, __m128 oa, __m128 ia, __m128 ea, __m128& lo, __m128& hi) {
            const __m128 tn = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(node.bounds[a][nearSide[a]]), oa), ia);
            const __m128 tf = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(node.bounds[a][1 - nearSide[a]]), oa), ia);
            lo = _mm_sub_ps(_mm_min_ps(_mm_mul_ps(tn, down), _mm_mul_ps(tn, up)), ea);
            hi = _mm_add_ps(_mm_max_ps(_mm_mul_ps(tf, down), _mm_mul_ps(tf, up)), ea);
        };
        __m128 lx, hx, ly, hy, lz, hz;
        slab(0, ox, ix, ex, lx, hx);
        slab(1, oy, iy, ey, ly, hy);
        slab(2, oz, iz, ez, lz, hz);
        const __m128 lo = _mm_max_ps(lx, _mm_max_ps(ly, lz));
        const __m128 hi = _mm_min_ps(hx, _mm_min_ps(hy, hz));
        const __m128 ok = _mm_and_ps(_mm_and_ps(_mm_cmple_ps(lo, hi), _mm_cmple_ps(lo, _mm_set1_ps(limit))),
                                     _mm_cmpge_ps(hi, tMin));
        int mask = _mm_movemask_ps(ok);
        if (!mask) continue;
        alignas(16) float los[4];
        _mm_store_ps(los, lo);
        Pending hits[4];
        int n = 0;
        for (; mask; mask &= mask - 1) {
            const int k = __builtin_ctz(static_cast<unsigned>(mask));
            hits[n++] = Pending{node.child[k], node.count[k], los[k], 0};
        }
        pushNearestLast(stack, top, hits, n);
    }
}

void WideBvh::walkInDouble(const Ray& r, double pad, const FlatPrimitive* leaves, NearestHit& nearest) const {
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    const glm::dvec3 invD(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
    const double tMin = nearest.tmin();
    auto limitOf = [&nearest]() { return nearest.best().getT() + nearest.best().getTError(); };
    double limit = limitOf();

    Pending stack[256];
    int top = 0;
    stack[top++] = Pending{0, 0, -kInf, 0};
    while (top > 0) {
        const Pending item = stack[--top];
        if (item.tNear > limit) continue;
        if (item.count > 0) {
            for (uint32_t i = item.child; i < item.child + item.count; ++i) nearest.consider(leaves[i]);
            limit = limitOf();
            continue;
        }
        const Node& node = m_nodes[item.child];
        Pending hits[4];
        int n = 0;
        for (int k = 0; k < 4; ++k) {
            const glm::dvec3 lo(node.bounds[0][0][k], node.bounds[1][0][k], node.bounds[2][0][k]);
            const glm::dvec3 hi(node.bounds[0][1][k], node.bounds[1][1][k], node.bounds[2][1][k]);
            if (lo.x > hi.x) continue;  // an empty slot
            double tNear;
            if (!rayOverlapsBox(o, d, invD, lo, hi, pad, tMin, limit, tNear)) continue;
            // Rounded down, so that a pending child is never dropped against a limit it meets.
            hits[n++] = Pending{node.child[k], node.count[k], roundDownToFloat(tNear), 0};
        }
        pushNearestLast(stack, top, hits, n);
    }
}

void WideBvh::walkPacket(const Ray* const* rays, int n, const double* pads, const FlatPrimitive* leaves,
                         const FloatSphere* spheres, NearestHit* const* nearest) const {
    if (m_nodes.empty() || n <= 0) return;
    auto eachAlone = [&]() {
        for (int k = 0; k < n; ++k) walk(*rays[k], pads[k], leaves, *nearest[k]);
    };
    if (n > kMaxPacket) return eachAlone();

    // Per ray, four rays to a group (lanes past n never pass: their limit is -infinity), four
    // groups to a part (16 consecutive rays: two rows of a tile).
    const glm::dvec3& o = rays[0]->getOrigin();
    const float tmin = nearest[0]->tmin();
    int nearSide[3];
    for (int a = 0; a < 3; ++a) nearSide[a] = rays[0]->getDirection()[a] < 0 ? 1 : 0;
    alignas(16) float inv[3][kMaxPacket];
    alignas(16) float e[3][kMaxPacket];
    alignas(16) float limit[kMaxPacket];
    alignas(16) float dir[3][kMaxPacket];  // the directions in float, for SphereMissFilter
    // Per part (the lanes of one vector): the intervals of its rays' inverses, the largest
    // shift, the largest limit.
    alignas(16) float partInvLo[3][4], partInvHi[3][4], partE[3][4], partLimit[4];
    for (int a = 0; a < 3; ++a)
        for (int q = 0; q < 4; ++q) {
            partInvLo[a][q] = partInvHi[a][q] = 1;
            partE[a][q] = 0;
        }
    float of[3] = {0, 0, 0};
    float invLo[3] = {kInf, kInf, kInf}, invHi[3] = {-kInf, -kInf, -kInf}, eMax[3] = {0, 0, 0};
    const int groups = (n + 3) / 4;
    const int parts = (groups + 3) / 4;
    // The origin in float, and how far that is from the double one (floatRay's).
    double originShift[3];
    for (int a = 0; a < 3; ++a) {
        of[a] = static_cast<float>(o[a]);
        if (!std::isfinite(of[a])) return eachAlone();
        originShift[a] = std::fabs(static_cast<double>(of[a]) - o[a]);
    }
    // Which rays can walk together (one origin, one tmin, each direction component of one
    // sign and not zero); their directions, limits.
    alignas(16) double direction[3][kMaxPacket];
    for (int k = 0; k < 4 * groups; ++k) {
        if (k >= n) {
            for (int a = 0; a < 3; ++a) inv[a][k] = e[a][k] = dir[a][k] = 0;
            limit[k] = -kInf;
            continue;
        }
        const Ray& r = *rays[k];
        if (r.getOrigin() != o || nearest[k]->tmin() != tmin) return eachAlone();
        for (int a = 0; a < 3; ++a) {
            const double da = r.getDirection()[a];
            if (da == 0 || (da < 0 ? 1 : 0) != nearSide[a]) return eachAlone();
            direction[a][k] = da;
            dir[a][k] = static_cast<float>(da);
        }
        limit[k] = roundUpToFloat(nearest[k]->best().getT() + nearest[k]->best().getTError());
    }
    // floatRay's inverses and shifts, two rays to a vector (the same operations: the same
    // values): the three divisions of one ray overlap the next's.
    {
        const __m128d maxInverse = _mm_set1_pd(kMaxInverse);
        const __m128d absMask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
        const __m128d one = _mm_set1_pd(1.0);
        const __m128d widen = _mm_set1_pd(kShiftWiden), shiftFloor = _mm_set1_pd(kShiftFloor);
        const __m128 shiftUp = _mm_set1_ps(kShiftUp);
        int fits = 3;
        for (int k = 0; k < n; k += 2) {
            const __m128d pad = _mm_set_pd(pads[std::min(k + 1, n - 1)], pads[k]);
            for (int a = 0; a < 3; ++a) {
                const __m128d d = k + 1 < n ? _mm_load_pd(&direction[a][k]) : _mm_set1_pd(direction[a][k]);
                const __m128d invD = _mm_div_pd(one, d);
                const __m128d absInv = _mm_and_pd(invD, absMask);
                fits &= _mm_movemask_pd(_mm_cmplt_pd(absInv, maxInverse));
                const __m128d shift = _mm_mul_pd(_mm_add_pd(_mm_set1_pd(originShift[a]), pad), absInv);
                const __m128 invF = _mm_cvtpd_ps(invD);
                const __m128 eF = _mm_mul_ps(_mm_cvtpd_ps(_mm_add_pd(_mm_mul_pd(shift, widen), shiftFloor)), shiftUp);
                alignas(16) float two[2][4];
                _mm_store_ps(two[0], invF);
                _mm_store_ps(two[1], eF);
                inv[a][k] = two[0][0];
                e[a][k] = two[1][0];
                if (k + 1 < n) {
                    inv[a][k + 1] = two[0][1];
                    e[a][k + 1] = two[1][1];
                }
            }
        }
        if (fits != 3) return eachAlone();
    }
    for (int k = 0; k < n; ++k) {
        const int q = k / 16;
        for (int a = 0; a < 3; ++a) {
            const float rayInv = inv[a][k], rayE = e[a][k];
            invLo[a] = std::min(invLo[a], rayInv);
            invHi[a] = std::max(invHi[a], rayInv);
            eMax[a] = std::max(eMax[a], rayE);
            if (k % 16 == 0) {
                partInvLo[a][q] = partInvHi[a][q] = rayInv;
                partE[a][q] = rayE;
            } else {
                partInvLo[a][q] = std::min(partInvLo[a][q], rayInv);
                partInvHi[a][q] = std::max(partInvHi[a][q], rayInv);
                partE[a][q] = std::max(partE[a][q], rayE);
            }
        }
    }
    auto limitOfPart = [&](int q) {
        float m = -kInf;
        for (int k = 16 * q; k < std::min(n, 16 * q + 16); ++k) m = std::max(m, limit[k]);
        return m;
    };
    for (int q = 0; q < 4; ++q) partLimit[q] = q < parts ? limitOfPart(q) : -kInf;
    auto packetLimit = [&]() { return std::max(std::max(partLimit[0], partLimit[1]), std::max(partLimit[2], partLimit[3])); };
    float tileLimit = packetLimit();

    const RayContext& ctx = rays[0]->context();
    const bool exactRays = ctx.arithmetic.exact;
    const double originOne = std::fabs(o.x) + std::fabs(o.y) + std::fabs(o.z);
    const __m128 down = _mm_set1_ps(kDown);
    const __m128 up = _mm_set1_ps(kUp);
    const __m128 tMin = _mm_set1_ps(tmin);
    // t = (bound - o) * inv over an interval of inv of one sign is smallest and largest at
    // its ends (for either sign of bound - o); both widened as walk's.
    auto lower = [&](__m128 t) { return _mm_min_ps(_mm_mul_ps(t, down), _mm_mul_ps(t, up)); };
    auto upper = [&](__m128 t) { return _mm_max_ps(_mm_mul_ps(t, down), _mm_mul_ps(t, up)); };

    Pending stack[256];
    int top = 0;
    stack[top++] = Pending{0, 0, -kInf, 0};
    while (top > 0) {
        const Pending item = stack[--top];
        if (item.tNear > tileLimit) continue;
        if (item.count > 0) {
            // The objects, for the rays the filter lets through, while they are filtered.
            for (uint32_t i = item.child; i < item.child + item.count; ++i) __builtin_prefetch(leaves[i].object);
            const Node& node = m_nodes[item.slot / 4];
            const uint32_t lane = item.slot % 4;
            __m128 bNear[3], bFar[3];
            for (int a = 0; a < 3; ++a) {
                bNear[a] = _mm_set1_ps(node.bounds[a][nearSide[a]][lane]);
                bFar[a] = _mm_set1_ps(node.bounds[a][1 - nearSide[a]][lane]);
            }
            // Its spheres, to be passed by the rays that certainly miss them.
            constexpr uint32_t kMostFiltered = 4;
            SphereMissFilter filters[kMostFiltered];
            bool filtered[kMostFiltered] = {};
            bool allFiltered = item.count <= kMostFiltered;
            if (item.count <= kMostFiltered) {
                for (uint32_t i = 0; i < item.count; ++i) {
                    const FloatSphere& sphere = spheres[item.child + i];
                    // A ball around a sphere below a Transform, for the exact method only:
                    // another's double test may meet what exactly misses it.
                    if (sphere.radius > 0 && (exactRays || leaves[item.child + i].isSphere)) {
                        filters[i] = SphereMissFilter(o, originOne, ctx.originError, ctx.directionError, sphere);
                        filtered[i] = true;
                    }
                    allFiltered = allFiltered && filtered[i];
                }
            }
            // The box's bounds from the origin, the same for every group.
            __m128 xNear[3], xFar[3];
            for (int a = 0; a < 3; ++a) {
                const __m128 oa = _mm_set1_ps(of[a]);
                xNear[a] = _mm_sub_ps(bNear[a], oa);
                xFar[a] = _mm_sub_ps(bFar[a], oa);
            }
            // The rays of group g that may cross the box: the slabs overlap, reach tmin and
            // start within the ray's limit.
            auto groupCrossing = [&](int g) {
                __m128 lo = tMin;
                __m128 hi = _mm_load_ps(&limit[4 * g]);
                for (int a = 0; a < 3; ++a) {
                    const __m128 ia = _mm_load_ps(&inv[a][4 * g]);
                    const __m128 ea = _mm_load_ps(&e[a][4 * g]);
                    lo = _mm_max_ps(lo, _mm_sub_ps(lower(_mm_mul_ps(xNear[a], ia)), ea));
                    hi = _mm_min_ps(hi, _mm_add_ps(upper(_mm_mul_ps(xFar[a], ia)), ea));
                }
                return _mm_movemask_ps(_mm_cmple_ps(lo, hi));
            };
            // The leaf's box for each part at once (a lane a part, as a node's test for the
            // whole packet), then for each ray of the parts that may cross it.
            int partMask = 0;
            {
                __m128 lo = tMin;
                __m128 hi = _mm_load_ps(partLimit);
                for (int a = 0; a < 3; ++a) {
                    const __m128 iLo = _mm_load_ps(partInvLo[a]);
                    const __m128 iHi = _mm_load_ps(partInvHi[a]);
                    const __m128 ea = _mm_load_ps(partE[a]);
                    const __m128 tn = _mm_min_ps(_mm_mul_ps(xNear[a], iLo), _mm_mul_ps(xNear[a], iHi));
                    const __m128 tf = _mm_max_ps(_mm_mul_ps(xFar[a], iLo), _mm_mul_ps(xFar[a], iHi));
                    lo = _mm_max_ps(lo, _mm_sub_ps(lower(tn), ea));
                    hi = _mm_min_ps(hi, _mm_add_ps(upper(tf), ea));
                }
                partMask = _mm_movemask_ps(_mm_cmple_ps(lo, hi));
            }
            for (; partMask; partMask &= partMask - 1) {
                const int q = __builtin_ctz(static_cast<unsigned>(partMask));
                bool changed = false;
                for (int g = 4 * q; g < std::min(groups, 4 * q + 4); ++g) {
                    const __m128 dx = _mm_load_ps(&dir[0][4 * g]);
                    const __m128 dy = _mm_load_ps(&dir[1][4 * g]);
                    const __m128 dz = _mm_load_ps(&dir[2][4 * g]);
                    // Each sphere's rays that may meet it, and those that may cross the box:
                    // a ray is offered a sphere if it may do both. With every primitive a
                    // sphere, the filter (the cheaper test, and the one that passes fewer rays
                    // of a leaf of small spheres) goes first, and the box only if it passes any.
                    int meets[kMostFiltered] = {0xf, 0xf, 0xf, 0xf};
                    int crossing;
                    if (allFiltered) {
                        int any = 0;
                        for (uint32_t i = 0; i < item.count; ++i) {
                            meets[i] = _mm_movemask_ps(filters[i].mayMeet(dx, dy, dz));
                            any |= meets[i];
                        }
                        if (!any) continue;
                        crossing = groupCrossing(g);
                    } else {
                        crossing = groupCrossing(g);
                        if (!crossing) continue;
                        for (uint32_t i = 0; i < std::min(item.count, kMostFiltered); ++i)
                            if (filtered[i]) meets[i] = _mm_movemask_ps(filters[i].mayMeet(dx, dy, dz));
                    }
                    int tested = 0;
                    for (uint32_t i = 0; i < item.count; ++i) {
                        int mask = crossing;
                        if (i < kMostFiltered) mask &= meets[i];
                        tested |= mask;
                        for (; mask; mask &= mask - 1) {
                            const int k = 4 * g + __builtin_ctz(static_cast<unsigned>(mask));
                            nearest[k]->consider(leaves[item.child + i]);
                        }
                    }
                    for (; tested; tested &= tested - 1) {
                        const int k = 4 * g + __builtin_ctz(static_cast<unsigned>(tested));
                        limit[k] = roundUpToFloat(nearest[k]->best().getT() + nearest[k]->best().getTError());
                        changed = true;
                    }
                }
                if (changed) partLimit[q] = limitOfPart(q);
            }
            tileLimit = packetLimit();
            continue;
        }
        const Node& node = m_nodes[item.child];
        __m128 lo = tMin;
        __m128 hi = _mm_set1_ps(tileLimit);
        for (int a = 0; a < 3; ++a) {
            const __m128 oa = _mm_set1_ps(of[a]);
            const __m128 iLo = _mm_set1_ps(invLo[a]);
            const __m128 iHi = _mm_set1_ps(invHi[a]);
            const __m128 ea = _mm_set1_ps(eMax[a]);
            const __m128 xn = _mm_sub_ps(_mm_load_ps(node.bounds[a][nearSide[a]]), oa);
            const __m128 xf = _mm_sub_ps(_mm_load_ps(node.bounds[a][1 - nearSide[a]]), oa);
            const __m128 tn = _mm_min_ps(_mm_mul_ps(xn, iLo), _mm_mul_ps(xn, iHi));
            const __m128 tf = _mm_max_ps(_mm_mul_ps(xf, iLo), _mm_mul_ps(xf, iHi));
            lo = _mm_max_ps(lo, _mm_sub_ps(lower(tn), ea));
            hi = _mm_min_ps(hi, _mm_add_ps(upper(tf), ea));
        }
        int mask = _mm_movemask_ps(_mm_cmple_ps(lo, hi));
        if (!mask) continue;
        alignas(16) float los[4];
        _mm_store_ps(los, lo);
        Pending hits[4];
        int m = 0;
        for (; mask; mask &= mask - 1) {
            const int k = __builtin_ctz(static_cast<unsigned>(mask));
            hits[m++] = Pending{node.child[k], node.count[k], los[k], item.child * 4 + static_cast<uint32_t>(k)};
            // What a child needs is fetched while the nodes before it are walked: a node's
            // boxes; a leaf's spheres in float, and its entries (which name the objects).
            if (node.count[k] > 0) {
                __builtin_prefetch(&spheres[node.child[k]]);
                __builtin_prefetch(&leaves[node.child[k]]);
            } else {
                __builtin_prefetch(&m_nodes[node.child[k]]);
                __builtin_prefetch(reinterpret_cast<const char*>(&m_nodes[node.child[k]]) + 64);
            }
        }
        pushNearestLast(stack, top, hits, m);
    }
}

}  // namespace rt
