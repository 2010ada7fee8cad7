#include "raytracer/triangle_in_plane.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <typeinfo>

#include <glm/geometric.hpp>

#include "raytracer/directed_float.h"
#include "raytracer/parallel_parts.h"
#include "raytracer/plane_grid.h"
#include "raytracer/triangle.h"

namespace rt {

namespace {

double norm1(const glm::dvec3& x) { return std::fabs(x.x) + std::fabs(x.y) + std::fabs(x.z); }

}  // namespace

const Triangle* TrianglePlacer::triangleOf(const FlatPrimitive& prim) {
    if (prim.isSphere) return nullptr;
    // Triangle is final: its exact type is all there is to compare.
    return typeid(*prim.object) == typeid(Triangle) ? static_cast<const Triangle*>(prim.object) : nullptr;
}

TrianglePlacer::TrianglePlacer(const std::vector<FlatPrimitive>& primitives, const ParallelRays& rays,
                               double rayError)
    : m_rays(rays), m_rayError(rayError), m_originNorm(norm1(rays.planeOrigin)) {
    // Each vertex array once, in the order first met (a mesh's triangles share one).
    std::vector<const TriangleVertices*> arrays;
    size_t total = 0;
    const TriangleVertices* last = nullptr;
    for (const FlatPrimitive& prim : primitives) {
        const Triangle* triangle = triangleOf(prim);
        if (!triangle) {
            m_allTriangles = false;
            continue;
        }
        const TriangleVertices* array = &triangle->vertices();
        if (array == last) continue;
        last = array;
        if (m_base.emplace(array, static_cast<uint32_t>(total)).second) {
            arrays.push_back(array);
            total += array->size();
        }
    }
    // Past 2^32 corners the indices would not fit: such a group keeps its triangles' own code.
    if (total > std::numeric_limits<uint32_t>::max()) {
        m_base.clear();
        return;
    }
    m_corners.resize(total);
    m_cornerErrors.resize(total);
    // (p - c) . U, V, D, exactly as a sphere's centre is projected (plane_grid.cpp), so the
    // same bound holds (cornerError).
    const glm::dvec3& c = rays.planeOrigin;
    for (const TriangleVertices* array : arrays) {
        VertexInPlane* out = m_corners.data() + m_base[array];
        double* outError = m_cornerErrors.data() + m_base[array];
        const size_t n = array->size();
        const int parts = preparationParts(n);
        runParts(parts, [&](int part) {
            const size_t end = partBegin(n, parts, part + 1);
            for (size_t j = partBegin(n, parts, part); j < end; ++j) {
                const glm::dvec3 rel = array->positions[j] - c;
                out[j] = {glm::dot(rel, rays.axisU), glm::dot(rel, rays.axisV), glm::dot(rel, rays.direction)};
                outError[j] = cornerError(array->positions[j]);
            }
        });
    }
}

// |u - u*| for u = fl(fl(p - c) . axisU), u* = (p* - c*) . axisU*: the rounded inputs
// (u (|p| + |c|) per component), the subtraction and the dot product (gamma(4) of |p - c|),
// and the basis error over |p - c|; with L1 norms for Euclidean ones and 4 for the factors of
// sqrt(3), the same for v and z (the bound a sphere's centre gets, plane_grid.cpp).
double TrianglePlacer::cornerError(const glm::dvec3& p) const {
    const double distance = norm1(p - m_rays.planeOrigin);
    return roundBoundUp(4 * (kUnitRoundoff * (norm1(p) + m_originNorm) + distance * (m_rays.basisError + gamma(4))));
}

std::optional<TrianglePlacer::Placement> TrianglePlacer::place(const Triangle& triangle, Cache& last) const {
    if (triangle.degenerate()) return std::nullopt;
    const TriangleVertices& array = triangle.vertices();
    if (last.array != &array) {
        const auto found = m_base.find(&array);
        if (found == m_base.end()) return std::nullopt;  // the group keeps its own code (too many corners)
        last = {&array, found->second};
    }
    uint32_t index[3];
    double err = 0;
    for (int k = 0; k < 3; ++k) {
        index[k] = last.base + triangle.vertexIndex(k);
        err = std::max(err, m_cornerErrors[index[k]]);
    }
    const VertexInPlane* w[3] = {&m_corners[index[0]], &m_corners[index[1]], &m_corners[index[2]]};

    // The projected area's sign: the order of the corners that makes it positive.
    const Bounded au{w[0]->u, err}, av{w[0]->v, err};
    const Bounded area = (Bounded{w[1]->u, err} - au) * (Bounded{w[2]->v, err} - av) -
                         (Bounded{w[1]->v, err} - av) * (Bounded{w[2]->u, err} - au);
    const bool decided = area.certainlyPositive() || area.certainlyNegative();
    if (area.certainlyNegative()) std::swap(index[1], index[2]);

    // The disc around the corners' box in the plane. A ray that meets the triangle exactly has
    // its exact (u*, v*) in the exact corners' box, each corner within err of its computed
    // one, and its computed (u, v) within rayError of that: within h + 2 (err + rayError) of
    // the box's centre as computed, h the half diagonal, plus the rounding of that centre.
    const double uLo = std::min({w[0]->u, w[1]->u, w[2]->u}), uHi = std::max({w[0]->u, w[1]->u, w[2]->u});
    const double vLo = std::min({w[0]->v, w[1]->v, w[2]->v}), vHi = std::max({w[0]->v, w[1]->v, w[2]->v});
    const double zLo = std::min({w[0]->z, w[1]->z, w[2]->z});
    Placement p;
    p.u = uLo + (uHi - uLo) * 0.5;
    p.v = vLo + (vHi - vLo) * 0.5;
    const double halfU = (uHi - uLo) * 0.5, halfV = (vHi - vLo) * 0.5;
    const double half = squareRoot(halfU * halfU + halfV * halfV);
    const double centreError = 2 * kUnitRoundoff * (std::fabs(uLo) + std::fabs(uHi) + std::fabs(vLo) + std::fabs(vHi));
    p.reach = (half * (1 + 4 * kUnitRoundoff) + 2 * (err + m_rayError) + centreError) * (1 + 16 * kUnitRoundoff) +
              kUnderflowSlack;
    // No hit is nearer than the nearest corner: t* >= min z* >= zLo - err.
    p.zNear = Bounded{zLo, err};

    // The edge functions' bound, for a ray past the disc test: its computed (u, v) within
    // reach (1 + 2^-23) of the centre (reach2, rounded up to a float, and the test's
    // roundings, plane_grid.cpp), every corner within reach of it, so each difference
    // p_u - u is at most M = 2 reach (1 + 2^-22) and within delta = err + rayError + u M (both
    // inputs and the subtraction) of the exact one. Then f = X1 Y2 - X2 Y1 errs by at most
    // 2 (2 M delta + delta^2) (the inputs) plus 4u M^2 (two products and a difference
    // rounded); 1 + 32u covers the roundings here.
    const double m = 2 * p.reach * (1 + PlaneGrid::kTestedReachSlack);
    const double delta = err + m_rayError + kUnitRoundoff * m;
    const double edgeError =
        roundBoundUp((4 * m * delta + 2 * delta * delta + 4 * kUnitRoundoff * m * m) * (1 + 32 * kUnitRoundoff)) +
        4 * kUnderflowSlack;
    p.plane = {{index[0], index[1], index[2]},
               roundUpToFloat(err),
               decided ? edgeError : std::numeric_limits<double>::infinity()};
    return p;
}

}  // namespace rt
