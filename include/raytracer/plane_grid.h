#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "raytracer/depth_origin.h"
#include "raytracer/directed_float.h"
#include "raytracer/flat_primitive.h"
#include "raytracer/ray.h"
#include "raytracer/triangle_in_plane.h"

namespace rt {

// For parallel rays (an orthographic camera): every primitive projects to a disc in the
// plane of the ray origins. A uniform grid over that plane lists, per cell, the discs that
// may cover it, nearest first, so a ray tests only what covers its origin and stops as soon
// as the next disc lies behind its nearest hit (the walk is Group::intersect's). A list may
// leave out discs hidden behind one that covers the whole cell, and may end early, in the
// tree of bounding discs (plane_grid.cpp, fillCells): memory and build time stay linear in the discs whatever
// their shape.
struct PlaneGrid {
    // The primitive of an entry that ends a list early: a ray that has not stopped before it
    // (its tNear is that of the first disc left out) goes on in the tree below. Its reach2
    // is negative, so no ray takes it for a disc.
    static constexpr uint32_t kContinueInTree = 0xFFFFFFFF;
    static constexpr uint32_t kNoTriangle = 0xFFFFFFFF;

    // 32 bytes: the centre in double (the kernel's du, dv are differences of it), the two
    // bounds as floats rounded outward (makeEntry), which only lets a ray test a disc or go
    // on past one a little longer than it must: a million discs take 8 MB less. Reckon with
    // them in double (double{e.reach2}): squareRoot of a float rounds in float, and may fall
    // below the root, a disc's reach short by 2^-24 of it (a grid one ulp too small lost a
    // tangent ray's hit).
    struct Entry {
        double u, v;       // the disc's centre in the plane
        float reach2;      // >= (radius + pad)^2: no ray farther from the centre can hit
        float tNear;       // no ray hits the primitive at a smaller t
        uint32_t primitive;
        // A triangle's index in triangles (its disc then bounds its corners in the plane, not
        // its box); kNoTriangle for every other primitive.
        uint32_t triangle = kNoTriangle;
    };
    // A ray past an entry's disc test lies within reach (1 + kTestedReachSlack) of its centre,
    // reach2 = reach^2 (1 + 4u) as computed: the float reach2 is at most 2^-23 above that, and
    // the test's own roundings are far below the rest of 2^-22. (The error bounds of the plane
    // kernels, plane_grid.cpp and triangle_in_plane.cpp, start from it.)
    static constexpr double kTestedReachSlack = 0x1p-22;
    // The entry of a disc whose bounds are reach2 and tNear in double: rounded outward.
    static Entry makeEntry(double u, double v, double reach2, double tNear, uint32_t primitive,
                           uint32_t triangle = kNoTriangle) {
        return {u, v, roundUpToFloat(reach2), roundDownToFloat(tNear), primitive, triangle};
    }
    // A sphere as seen by the parallel rays: its depth along them; its centre's plane
    // coordinates (u, v) are in its Entry. Each of u, v and z is within coordinateError of
    // the exact one (see buildPlaneGrid).
    struct SphereInPlane {
        double z = 0;                  // from PlaneGrid::origin
        double radius2 = 0;            // radius^2 as rounded
        // The two error bounds rounded up to floats (a bound only needs to hold): 24 bytes a
        // sphere, not 32. A sphere whose bounds pass float's range is not placed here at all
        // (radius2 0: its own code decides it).
        float coordinateError = 0;    // of u, v and z alike
        float discriminantError = 0;  // of g = radius2 - du^2 - dv^2, for any ray of the grid
        // A sphere's radius2 is positive (radius >= 1e-100); any other primitive's is 0: no
        // flag of its own.
        bool isSphere() const { return radius2 > 0; }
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
    bool exactKernel = false;  // the context's arithmetic is exact: the plane kernel decides
    // The context can rebuild its rays exactly (exact.h): a sphere the plane kernel cannot
    // decide is settled exactly in the frame, and spheres whose double plane coordinates
    // would be too coarse (a camera far away) have them worked out exactly.
    bool exactFrame = false;
    // Spheres' depths z, and the hits found here, are offsets from this (null: from the
    // plane of the ray origins).
    std::unique_ptr<DepthOrigin> origin;
    double rayLimit = 0;  // rays with |u|, |v| <= rayLimit are decided here
    // By primitive index; empty when every entry is a triangle (nothing reads it then).
    std::vector<SphereInPlane> spheres;
    // Triangles, where the rays are exact (exactKernel, and rebuilt exactly): the corners of
    // their vertex arrays in the plane, and each triangle's kernel data (triangle_in_plane.h).
    std::vector<VertexInPlane> corners;
    std::vector<TriangleInPlane> triangles;
    double view = 0;         // |u|, |v| <= view for every ray of that context
    double u0 = 0, v0 = 0, invCell = 0;
    int nu = 0, nv = 0;
    double nuLimit = 0, nvLimit = 0;  // nu and nv as doubles, for the per-ray test
    // nu * nv + 1 offsets into cellDiscs: under 2^32 listings in all (fillCells).
    std::vector<uint32_t> cellStart;
    // Each cell's list, nearest first, as indices into discs: a disc is listed in about six
    // cells, and 4 bytes a listing instead of a copy of the disc keep a million spheres' grid
    // to about 60 MB.
    std::vector<uint32_t> cellDiscs;
    // Every disc, in the order of the cells their centres lie in (so that a cell's discs lie
    // near each other in memory), then one kContinueInTree entry for each list that ends early.
    std::vector<Entry> discs;
    const Entry& cellEntry(uint64_t k) const { return discs[cellDiscs[k]]; }
    // Some list leaves out discs hidden behind a nearer one, or some entries hold only for
    // the plane kernel (spheres placed by their exact plane coordinates, concentric spheres
    // left out): right for tmin = -infinity only; a ray with a finite tmin takes the BVH.
    bool leavesOutHidden = false;
    // Some list ends in kContinueInTree.
    bool truncated = false;

    // Where lists end early: every disc in a tree of bounding discs in the plane (built only
    // then). A node holds every disc below it within reach of (u, v); none starts before
    // tNear. Leaves hold treeEntries[first, first + count); an inner node (count 0) has its
    // children at the next index and at first.
    struct TreeNode {
        double u, v, reach2, tNear;
        uint32_t first, count;
    };
    std::vector<TreeNode> tree;
    std::vector<uint32_t> treeDiscs;  // indices into discs
    const Entry& treeEntry(uint32_t k) const { return discs[treeDiscs[k]]; }
};

// The plane grid of primitives for the parallel rays of context (context.parallel set).
std::unique_ptr<PlaneGrid> buildPlaneGrid(const std::vector<FlatPrimitive>& primitives,
                                          const RayContext& context);

}  // namespace rt
