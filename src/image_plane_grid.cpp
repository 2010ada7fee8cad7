#include "raytracer/image_plane_grid.h"

#include "raytracer/nearest_hit.h"
#include "raytracer/robust.h"

namespace rt {

namespace {

// Tests the disc of entry e against the ray at (u, v) of the plane grid. planeFast: decide
// spheres with the plane kernel below (the exact method with no tmin), else with their own
// code.
[[gnu::always_inline]] inline void considerInPlane(const FlatPrimitive* primitives, const PlaneGrid& grid, const PlaneGrid::Entry& e,
                            double u, double v, bool planeFast, NearestHit& nearest) {
    const double du = u - e.u, dv = v - e.v;
    const double q = du * du + dv * dv;
    if (q > e.reach2) return;
    if (e.triangle != PlaneGrid::kNoTriangle) {
        // The triangle kernel (triangle_in_plane.h) where it decides; the triangle's own code,
        // exact where it must be, where it cannot or with a finite tmin.
        Bounded t;
        const PlaneTest test = planeFast ? testTriangleInPlane(grid.triangles[e.triangle], grid.corners.data(), u, v, t)
                                         : PlaneTest::Undecided;
        if (test == PlaneTest::Miss) return;
        if (test == PlaneTest::Undecided) {
            nearest.consider(e.primitive);
            return;
        }
        const FlatPrimitive& prim = primitives[e.primitive];
        nearest.keep(grid.origin ? t - grid.origin->approx() : t, prim, prim.object->getMaterial());
        return;
    }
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
        if (!nearest.exactlyMeets(*primitives[e.primitive].sphere())) return;
    }
    const FlatPrimitive& prim = primitives[e.primitive];
    nearest.keep(Bounded{ps.z, ps.coordinateError} - sqrtOfNonNegative(Bounded{g, eg}), prim,
                 prim.object->getMaterial());
}

// The discs covering the ray's cell of the plane grid, nearest first, until the next one lies
// behind the nearest hit. False if the ray must go on in the grid's tree: it got to the end of
// a list that ends early.
bool intersectInCell(const FlatPrimitive* primitives, const PlaneGrid& grid, size_t cell, double u, double v,
                     bool planeFast, NearestHit& nearest) {
    const uint64_t begin = grid.cellStart[cell], end = grid.cellStart[cell + 1];
    for (uint64_t k = begin; k < end; ++k) {
        const PlaneGrid::Entry& e = grid.cellEntry(k);
        if (e.tNear > nearest.limit()) return true;  // all the rest are behind
        considerInPlane(primitives, grid, e, u, v, planeFast, nearest);
    }
    // (A kContinueInTree entry, always last, is passed over as a disc no ray reaches.)
    return end == begin || grid.cellEntry(end - 1).primitive != PlaneGrid::kContinueInTree;
}

// Every disc of the grid's tree that may hold the ray and may start before its nearest hit,
// nearer nodes first. It finds again what the cell's list held: a primitive is never nearer
// than itself.
void intersectInTree(const FlatPrimitive* primitives, const PlaneGrid& grid, double u, double v, bool planeFast,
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
                    considerInPlane(primitives, grid, e, u, v, planeFast, nearest);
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

}  // namespace

bool ImagePlaneGrid::intersect(const Ray& r, Hit& h, float tmin) const {
    const PlaneGrid& grid = *m_grid;
    const FlatPrimitive* primitives = m_primitives.list.data();
    NearestHit nearest(m_primitives.list, r, h, tmin, grid.origin.get());
    const double u = r.planeU();
    const double v = r.planeV();
    size_t cell;
    if (grid.cellOf(u, v, cell)) {
        // The plane kernel computes the exact method's answer for the nearer root;
        // the other methods, and a finite tmin, keep their own formulas.
        const bool planeFast = grid.exactKernel && noTMin(tmin);
        if (!intersectInCell(primitives, grid, cell, u, v, planeFast, nearest))
            intersectInTree(primitives, grid, u, v, planeFast, nearest);
    }
    for (const uint32_t i : m_primitives.unbounded) nearest.consider(i);
    return nearest.changed();
}

}  // namespace rt
