#include "raytracer/plane_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <glm/geometric.hpp>

#include "raytracer/bounding_box.h"
#include "raytracer/object3d.h"
#include "raytracer/robust.h"
#include "raytracer/sphere.h"

namespace rt {

namespace {

// floor(x) clamped to 0..n-1, for any x (a plain cast is undefined beyond int's range).
int cellIndex(double x, int n) {
    if (!(x >= 0)) return 0;
    if (x >= n - 1) return n - 1;
    return static_cast<int>(x);
}

}  // namespace

std::unique_ptr<PlaneGrid> buildPlaneGrid(const std::vector<FlatPrimitive>& primitives,
                                          const RayContext& context) {
    const ParallelRays& rays = *context.parallel;
    auto grid = std::make_unique<PlaneGrid>();
    grid->contextId = context.id != 0 ? context.id : std::numeric_limits<uint64_t>::max();
    grid->exactKernel = context.method == IntersectionMethod::Exact;
    const glm::dvec3& c = rays.planeOrigin;
    const double cMax = std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)});
    const bool single = context.method == IntersectionMethod::FloatAlgebraic ||
                        context.method == IntersectionMethod::FloatGeometric;
    // Rays start within extent of the plane origin: discs beyond cannot be hit.
    const double view = rays.extent * (1 + 16 * kUnitRoundoff) + context.originError * 4;
    grid->view = view;

    std::vector<PlaneGrid::Entry> entries;
    entries.reserve(primitives.size());
    grid->spheres.resize(primitives.size());
    for (uint32_t i = 0; i < primitives.size(); ++i) {
        const FlatPrimitive& prim = primitives[i];
        glm::dvec3 center;
        double radius;
        double pMax;
        if (prim.sphere) {
            center = prim.sphere->getCenter();
            radius = prim.sphere->getRadius();
            pMax = std::max({std::fabs(center.x), std::fabs(center.y), std::fabs(center.z)});
        } else {
            // Any other primitive: the sphere around its bounding box.
            const BoundingBox box = prim.object->boundingBox();
            if (box.empty()) continue;
            center = box.center();
            const glm::dvec3 half = (box.max - box.min) * 0.5;
            radius = squareRoot(glm::dot(half, half)) * (1 + 4 * kUnitRoundoff);
            pMax = std::max({std::fabs(box.min.x), std::fabs(box.min.y), std::fabs(box.min.z),
                             std::fabs(box.max.x), std::fabs(box.max.y), std::fabs(box.max.z)});
        }
        const glm::dvec3 rel = center - c;
        const double u = glm::dot(rel, rays.axisU);
        const double v = glm::dot(rel, rays.axisV);
        const double z = glm::dot(rel, rays.direction);
        // How far the computed plane coordinates (of this centre, and of a ray origin, which
        // is computed from u and v within originError) may be from the exact ones: the
        // rounding of the inputs and of the dot products (gamma(4) of the magnitudes) and the
        // basis error over the distance; quadrupled, since a generous pad costs only a few
        // extra candidates, which the exact test then rejects.
        const double distance = std::fabs(rel.x) + std::fabs(rel.y) + std::fabs(rel.z);
        double pad = 4 * (context.originError + (distance + 2 * rays.extent) * (2 * rays.basisError + gamma(4)) +
                          gamma(2) * (pMax + cMax) + kUnderflowSlack);
        if (single)  // single precision errs near silhouettes by about 2^-24 of the magnitudes
            pad += 0x1p-16 * (pMax + cMax + radius + distance + rays.extent);
        const double reach = (radius + pad) * (1 + 4 * kUnitRoundoff);
        if (std::fabs(u) - reach > view || std::fabs(v) - reach > view) continue;
        const double reach2 = reach * reach * (1 + 4 * kUnitRoundoff);
        entries.push_back({u, v, reach2, z - reach, i});
        if (prim.sphere) {
            // |u - u*| for u = fl(fl(center - c) . axisU), u* = (center* - c*) . axisU*: the
            // rounded inputs (u (|center| + |c|) per component), the subtraction and the dot
            // product (gamma(4) of |rel|), and the basis error over |rel|; with L1 norms for
            // Euclidean ones and 4 for the factors of sqrt(3), the same for v and z.
            const double nc = std::fabs(c.x) + std::fabs(c.y) + std::fabs(c.z);
            const double np = std::fabs(center.x) + std::fabs(center.y) + std::fabs(center.z);
            const double err = roundBoundUp(4 * (kUnitRoundoff * (np + nc) +
                                                 distance * (rays.basisError + gamma(4))));
            // The plane kernel's g = r^2 - du^2 - dv^2 (Group::intersect) errs by at most
            //   2 (4u r^2 + e_u (2|du| + e_u) + e_v (2|dv| + e_v) + gamma(2) q + u |g|),
            // the errors of u (gamma(4)|u|, see Ray) and of the centre's coordinates followed
            // through |du'^2 - du^2| <= e (2|du'| + e), plus the roundings of r^2 and of the
            // sums, doubled for the roundings of the bound itself. For every ray of the grid
            // |u|, |v| <= view and, past its disc test, q <= reach2, so |du|, |dv| <= reach
            // (1 + 16u) and |g| <= r^2 + reach2: one bound serves all, worked out here.
            const double r2 = radius * radius;
            const double duMax = reach * (1 + 16 * kUnitRoundoff);
            const double eu = err + gamma(4) * view + kUnitRoundoff * duMax;
            const double eg = roundBoundUp(2 * (4 * kUnitRoundoff * r2 + 2 * eu * (2 * duMax + eu) +
                                                gamma(2) * reach2 + kUnitRoundoff * (r2 + reach2)) +
                                           kUnderflowSlack);
            grid->spheres[i] = {z, r2, err, eg, true};
        }
    }
    // Nearest first; among equal depths, the depth-first order.
    std::sort(entries.begin(), entries.end(), [&](const auto& a, const auto& b) {
        if (a.tNear != b.tNear) return a.tNear < b.tNear;
        return primitives[a.primitive].order < primitives[b.primitive].order;
    });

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
    auto cellRange = [&](const PlaneGrid::Entry& e, int& iu0, int& iu1, int& iv0, int& iv1) {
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


}  // namespace rt
