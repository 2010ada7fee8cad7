#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "raytracer/flat_primitive.h"
#include "raytracer/ray.h"

namespace rt {

// For parallel rays (an orthographic camera): every primitive projects to a disc in the
// plane of the ray origins. A uniform grid over that plane lists, per cell, the discs that
// may cover it, nearest first, so a ray tests only what covers its origin and stops as soon
// as the next disc lies behind its nearest hit (the walk is Group::intersect's).
struct PlaneGrid {
    struct Entry {
        double u, v;       // the disc's centre in the plane
        double reach2;     // (radius + pad)^2: no ray farther from the centre can hit
        double tNear;      // no ray hits the primitive at a smaller t
        uint32_t primitive;
    };
    // A sphere as seen by the parallel rays: its depth along them; its centre's plane
    // coordinates (u, v) are in its Entry. Each of u, v and z is within coordinateError of
    // the exact one (see buildPlaneGrid).
    struct SphereInPlane {
        double z = 0;
        double radius2 = 0;            // radius^2 as rounded
        double coordinateError = 0;    // of u, v and z alike
        double discriminantError = 0;  // of g = radius2 - du^2 - dv^2, for any ray of the grid
        bool isSphere = false;
    };

    // The cell of plane point (u, v); false outside the grid (and for NaN).
    bool cellOf(double u, double v, size_t& cell) const {
        const double fu = (u - u0) * invCell;
        const double fv = (v - v0) * invCell;
        if (!(fu >= 0 && fv >= 0 && fu < nuLimit && fv < nvLimit)) return false;
        cell = static_cast<size_t>(fv) * static_cast<size_t>(nu) + static_cast<size_t>(fu);
        return true;
    }

    // The RayContext::id it was built for; never matches if that was 0 (ids count from 1).
    uint64_t contextId = 0;
    bool exactKernel = false;  // the context's method is the exact one: the plane kernel decides
    std::vector<SphereInPlane> spheres;  // by primitive index
    double view = 0;         // |u|, |v| <= view for every ray of that context
    double u0 = 0, v0 = 0, invCell = 0;
    int nu = 0, nv = 0;
    double nuLimit = 0, nvLimit = 0;  // nu and nv as doubles, for the per-ray test
    std::vector<uint32_t> cellStart;  // nu * nv + 1 offsets into entries
    std::vector<Entry> entries;
};

// The plane grid of primitives for the parallel rays of context (context.parallel set).
std::unique_ptr<PlaneGrid> buildPlaneGrid(const std::vector<FlatPrimitive>& primitives,
                                          const RayContext& context);

}  // namespace rt
