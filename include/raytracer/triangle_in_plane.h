#pragma once
// Triangles as the parallel rays of a plane grid see them (plane_grid.h).
//
// Every ray of an orthographic camera starts at o = c + u U + v V and runs along D, with U, V,
// D exactly orthonormal (camera_basis.h). In those coordinates a corner p is (p_u, p_v, p_z) =
// ((p - c) . U, (p - c) . V, (p - c) . D), and the triangle's edge function of edge (p, q),
// e = D . ((p - o) x (q - o)) (triangle.h), is exactly
//     -f,   f = (p_u - u) (q_v - v) - (p_v - v) (q_u - u),
// since D . (U x V) = -1 and the D components drop out: the 3D test becomes the 2D one. The ray
// meets the closed triangle iff the projected area A = f_0 + f_1 + f_2 is not zero and no f_k
// has the opposite sign (the same predicate as Triangle's, sign for sign, so a mesh stays
// watertight and the earlier triangle still wins a shared edge), and its t is the corners'
// depth interpolated, t = a_z + (f_1 (b_z - a_z) + f_2 (c_z - a_z)) / A.
//
// Each corner is projected once, in double, with a bound on its error; each triangle keeps its
// corners in the order that makes A certainly positive, and one bound on the error of its edge
// functions for every ray that passes its disc test, so a ray's test is six products and three
// comparisons. What the bound cannot settle (a ray within rounding of an edge, a triangle
// seen edge-on) goes to the triangle's own code, which settles it exactly.

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "raytracer/flat_primitive.h"
#include "raytracer/ray.h"
#include "raytracer/robust.h"

namespace rt {

class Triangle;
struct TriangleVertices;

// A corner in the plane coordinates of the grid's rays (from ParallelRays::planeOrigin).
struct VertexInPlane {
    double u, v, z;
};

struct TriangleInPlane {
    uint32_t vertex[3];     // into the grid's corners, ordered so that the area is positive
    float coordinateError;  // of every corner's u, v and z, rounded up
    // Of each f_k, for every ray whose (u, v) passes the triangle's disc test; infinity for a
    // triangle whose area's sign the doubles cannot tell (every ray is then undecided).
    double edgeError;
};

enum class PlaneTest { Miss, Hit, Undecided };

// The kernel: whether the ray at (u, v) (one that passed the triangle's disc test) meets the
// triangle, and at Hit its t (from the plane of the ray origins) with a rigorous bound.
// Undecided: the triangle's own intersection code must decide.
inline PlaneTest testTriangleInPlane(const TriangleInPlane& tri, const VertexInPlane* corners, double u, double v,
                                     Bounded& t) {
    const VertexInPlane& a = corners[tri.vertex[0]];
    const VertexInPlane& b = corners[tri.vertex[1]];
    const VertexInPlane& c = corners[tri.vertex[2]];
    const double au = a.u - u, av = a.v - v, bu = b.u - u, bv = b.v - v, cu = c.u - u, cv = c.v - v;
    const double f0 = bu * cv - bv * cu;
    const double f1 = cu * av - cv * au;
    const double f2 = au * bv - av * bu;
    const double e = tri.edgeError;
    if (f0 < -e || f1 < -e || f2 < -e) return PlaneTest::Miss;  // certainly outside an edge
    if (!(f0 > e && f1 > e && f2 > e)) return PlaneTest::Undecided;
    const Bounded area = Bounded{f0, e} + Bounded{f1, e} + Bounded{f2, e};
    if (!area.certainlyPositive()) return PlaneTest::Undecided;
    const Bounded az{a.z, tri.coordinateError};
    const Bounded bz{b.z, tri.coordinateError};
    const Bounded cz{c.z, tri.coordinateError};
    t = az + (Bounded{f1, e} * (bz - az) + Bounded{f2, e} * (cz - az)) / area;
    return PlaneTest::Hit;
}

// Places a group's triangles for the plane grid: projects the corners of every vertex array
// its triangles use, once each (in parallel parts), then gives each triangle its disc, nearest
// depth and TriangleInPlane.
class TrianglePlacer {
public:
    // The triangle a primitive is, if it is one.
    static const Triangle* triangleOf(const FlatPrimitive& prim);

    // rays: the grid's; rayError bounds |u - u*| and |v - v*| for every ray the grid decides.
    TrianglePlacer(const std::vector<FlatPrimitive>& primitives, const ParallelRays& rays, double rayError);

    // Whether every primitive is a triangle.
    bool allTriangles() const { return m_allTriangles; }

    struct Placement {
        double u, v;       // the disc's centre
        double reach;      // its radius: a ray farther from the centre misses
        Bounded zNear;     // the least corner depth: no hit is nearer than zNear.value - zNear.error
        TriangleInPlane plane;
    };
    // The triangle's placement (nothing for a degenerate triangle, which no ray hits). last
    // caches the previous triangle's vertex array: pass the same one for a run of triangles.
    struct Cache {
        const TriangleVertices* array = nullptr;
        uint32_t base = 0;
    };
    std::optional<Placement> place(const Triangle& triangle, Cache& last) const;

    // The projected corners, for the grid to keep.
    std::vector<VertexInPlane> takeCorners() { return std::move(m_corners); }

private:
    // |u - u*| (and v, z alike) for the corner p as projected.
    double cornerError(const glm::dvec3& p) const;

    const ParallelRays& m_rays;
    double m_rayError;
    double m_originNorm;  // |c|_1
    bool m_allTriangles = true;
    std::unordered_map<const TriangleVertices*, uint32_t> m_base;  // each array's first corner
    std::vector<VertexInPlane> m_corners;
    // cornerError of each corner, worked out with its projection (a corner is shared by about
    // six triangles), for place.
    std::vector<double> m_cornerErrors;
};

}  // namespace rt
