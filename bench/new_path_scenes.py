"""Benchmark scenes for the paths added after assignment 1 (issues 11 and 12): the
perspective camera, triangle meshes, transforms, cylinders and cones.

Written by generate_scenes.py into OUTDIR/new/ and listed in OUTDIR/new_manifest.txt
(`name path W H dmin dmax`), or alone: `new_path_scenes.py OUTDIR [--scale F] [--size S]`.
`--scale` multiplies every primitive count (0.01 for a quick look while developing),
`--size` sets the image size (default 2048: one of these cases at 4096x4096 under the
perspective camera would take most of the benchmark's time budget on two cores).

Every scene is flat-shaded (no Lights: ambient 1, each pixel the material's colour), as
the assignment-1 cases are, so that the benchmark times intersection, not shading:

  persp_random_1e5, persp_random_1e6
      The random spheres of random_1e5 / 1e6 (a 20-unit box, ~60% of its silhouette
      covered), seen by a PerspectiveCamera from outside the box, oblique.
  mesh_1e6_ortho, mesh_1e6_persp
      One TriangleMesh of 10^6 triangles (torus_1e6.obj): a torus with bumps,
      tessellated on a 1000 x 500 grid of quads, 500,000 shared vertices. A finely
      tessellated surface, not random triangles: a mesh in practice is a connected
      surface of small triangles that share vertices, which is what an acceleration
      structure is built for; 10^6 random triangles in a box would either be tiny specks
      or long slivers that all overlap, which measures the degenerate case of a BVH
      rather than a mesh. Under an oblique orthographic camera (tmin = -infinity) and a
      perspective one.
  transformed_1e5
      10^5 spheres in 100 groups of 1000, each group two Transforms deep: an outer
      Translate + YRotate (10 of them, on a ring), an inner Scale (non-uniform, so the
      spheres become ellipsoids) + Rotate { axis angle } + Matrix (a shear with a
      translation), perspective camera.
  cyl_cone_1e5_ortho, _persp, cyl_cone_1e6_ortho, _persp
      10^5 and 10^6 closed cylinders and cones, half of each, random axes and sizes in
      the 20-unit box, ~60% of the silhouette covered; both cameras.
"""

import math
import os
import random

from vec3 import cross, dot, norm, normalize, scale, sub

BIG = 2048

MATERIALS = [
    (0.9, 0.1, 0.1), (0.1, 0.8, 0.2), (0.2, 0.3, 0.95), (0.95, 0.85, 0.1),
    (0.7, 0.2, 0.8), (0.1, 0.75, 0.8), (1.0, 1.0, 1.0), (0.55, 0.35, 0.15),
]
HALF = 10.0  # the box is [-HALF, HALF]^3


class View:
    """A camera and how to measure a point's depth under it (the renderer's t)."""

    def __init__(self, kind, center, direction, up):
        self.kind, self.center, self.direction, self.up = kind, center, direction, up
        self.d = normalize(direction)
        self.u = normalize(sub(up, scale(self.d, dot(up, self.d))))
        self.h = cross(self.d, self.u)
        self.size = self.angle = None

    def fit(self, points, margin=1.04):
        ext = 0.0
        for p in points:
            q = sub(p, self.center)
            if self.kind == "ortho":
                ext = max(ext, abs(dot(q, self.h)), abs(dot(q, self.u)))
            else:
                z = dot(q, self.d)
                ext = max(ext, abs(dot(q, self.h)) / z, abs(dot(q, self.u)) / z)
        if self.kind == "ortho":
            self.size = 2.0 * ext * margin
        else:
            self.angle = 2.0 * math.degrees(math.atan(ext * margin))

    def depth(self, p):
        q = sub(p, self.center)
        return dot(q, self.d) if self.kind == "ortho" else norm(q)

    def text(self):
        f = lambda v: "%g %g %g" % v
        if self.kind == "ortho":
            return ("OrthographicCamera {\n    center %s\n    direction %s\n    up %s\n"
                    "    size %.6f\n}\n\n" % (f(self.center), f(self.direction), f(self.up),
                                             self.size))
        return ("PerspectiveCamera {\n    center %s\n    direction %s\n    up %s\n"
                "    angle %.4f\n}\n\n" % (f(self.center), f(self.direction), f(self.up),
                                          self.angle))


def box_corners(lo, hi):
    return [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]


def ortho_view(lo=(-HALF,) * 3, hi=(HALF,) * 3):
    m = scale(tuple(lo[k] + hi[k] for k in range(3)), 0.5)
    v = View("ortho", (m[0] + 3.0, m[1] + 1.5, m[2] + 4.0), (-1.3, -0.7, -2.1), (0.3, 2.0, 0.2))
    v.fit(box_corners(lo, hi))
    return v


def persp_view(lo=(-HALF,) * 3, hi=(HALF,) * 3):
    # From outside the box, oblique: every ray starts outside the scene (tmin is 0).
    m = scale(tuple(lo[k] + hi[k] for k in range(3)), 0.5)
    back = scale(normalize((17.0, 13.0, 31.0)), 1.15 * norm(sub(hi, lo)))
    v = View("persp", tuple(round(m[k] + back[k], 3) for k in range(3)),
             (-17.0, -13.0, -31.0), (0.1, 1.0, 0.05))
    v.fit(box_corners(lo, hi))
    return v


def header(view, materials=MATERIALS):
    out = [view.text(), "Background { color 0.15 0.15 0.2 }\n\n",
           "Materials {\n    numMaterials %d\n" % len(materials)]
    out += ["    PhongMaterial { diffuseColor %g %g %g }\n" % m for m in materials]
    out.append("}\n\n")
    return "".join(out)


def depth_window(lo, hi):
    pad = 0.02 * (hi - lo)
    return math.floor((lo - pad) * 1000) / 1000, math.ceil((hi + pad) * 1000) / 1000


def box_depth_window(view, lo=(-HALF,) * 3, hi=(HALF,) * 3):
    ds = [view.depth(p) for p in box_corners(lo, hi)]
    if view.kind == "persp":
        # The nearest point of the box may be a face, not a corner.
        c = tuple(min(max(view.center[k], lo[k]), hi[k]) for k in range(3))
        ds.append(view.depth(c))
    return depth_window(min(ds), max(ds))


def write_lines(path, head, body_lines, tail):
    with open(path, "w", newline="\n") as f:
        f.write(head)
        buf = []
        for line in body_lines:
            buf.append(line)
            if len(buf) >= 65536:
                f.write("".join(buf))
                buf = []
        f.write("".join(buf))
        f.write(tail)


def random_spheres(path, view, n, seed):
    rng = random.Random(seed)
    uni = rng.random
    # Coverage ~ 1 - exp(-N pi E[r^2] / A) with A the cube's projected area (as random_1e5).
    area = (2 * HALF) ** 2 * 1.7
    r0 = math.sqrt(0.9 * area / (math.pi * n * (1.0 + 1.0 / 12.0)))

    def lines():
        current = -1
        for _ in range(n):
            x, y, z = ((2 * uni() - 1) * HALF for _ in range(3))
            r = r0 * (0.5 + uni())
            m = int(uni() * len(MATERIALS))
            if m != current:
                yield "    MaterialIndex %d\n" % m
                current = m
            yield "    Sphere { center %.6f %.6f %.6f radius %.7f }\n" % (x, y, z, r)

    write_lines(path, header(view) + "Group {\n    numObjects %d\n" % n, lines(), "}\n")
    return box_depth_window(view)


def torus_obj(path, nu, nv):
    """A bumpy torus, nu x nv quads as 2 nu nv triangles; returns its bounding box."""
    big, small = 6.0, 2.6
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    with open(path, "w", newline="\n") as f:
        f.write("# a bumpy torus, %d x %d quads, %d triangles\n" % (nu, nv, 2 * nu * nv))
        buf = []
        for i in range(nu):
            u = 2 * math.pi * i / nu
            cu, su = math.cos(u), math.sin(u)
            for j in range(nv):
                v = 2 * math.pi * j / nv
                r = small * (1 + 0.08 * math.sin(7 * u) * math.sin(5 * v))
                p = ((big + r * math.cos(v)) * cu, r * math.sin(v) * 1.2,
                     (big + r * math.cos(v)) * su)
                for k in range(3):
                    lo[k], hi[k] = min(lo[k], p[k]), max(hi[k], p[k])
                buf.append("v %.6f %.6f %.6f\n" % p)
            if len(buf) >= 65536:
                f.write("".join(buf))
                buf = []
        for i in range(nu):
            i1 = (i + 1) % nu
            for j in range(nv):
                j1 = (j + 1) % nv
                a, b = i * nv + j + 1, i1 * nv + j + 1
                c, d = i1 * nv + j1 + 1, i * nv + j1 + 1
                buf.append("f %d %d %d\nf %d %d %d\n" % (a, c, b, a, d, c))  # outward
            if len(buf) >= 65536:
                f.write("".join(buf))
                buf = []
        f.write("".join(buf))
    return tuple(lo), tuple(hi)


def mesh_scene(path, view, obj_name):
    with open(path, "w", newline="\n") as f:
        f.write(header(view, MATERIALS[3:4]))
        f.write("Group {\n    numObjects 1\n    MaterialIndex 0\n"
                "    TriangleMesh { obj_file %s }\n}\n" % obj_name)


# 4x4 matrices as lists of rows; the renderer composes a Transform's list on the right.
def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def mat_translate(t):
    return [[1, 0, 0, t[0]], [0, 1, 0, t[1]], [0, 0, 1, t[2]], [0, 0, 0, 1]]


def mat_scale(s):
    return [[s[0], 0, 0, 0], [0, s[1], 0, 0], [0, 0, s[2], 0], [0, 0, 0, 1]]


def mat_rotate(axis, degrees):
    x, y, z = normalize(axis)
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    t = 1 - c
    return [[t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0], [0, 0, 0, 1]]


def mat_apply(m, p):
    return tuple(m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3] for i in range(3))


def transformed_scene(path, view, groups_outer, groups_inner, per_group, seed):
    rng = random.Random(seed)
    uni = rng.random
    n = groups_outer * groups_inner * per_group
    # Object-space spheres in [-1, 1]^3, each group's box scaled to about 3 units.
    r0 = math.sqrt(0.9 * 4 * 1.7 / (math.pi * per_group * (1 + 1 / 12)))
    out = [header(view), "Group {\n    numObjects %d\n" % groups_outer]
    corners = []
    for i in range(groups_outer):
        a = 360.0 * i / groups_outer
        outer_t = (6.5 * math.cos(math.radians(a)), 0.0, 6.5 * math.sin(math.radians(a)))
        outer = mat_mul(mat_translate(outer_t), mat_rotate((0, 1, 0), -a))
        out.append("    Transform {\n        Translate %g %g %g\n        YRotate %g\n"
                   "        Group {\n            numObjects %d\n" % (outer_t + (-a,) +
                                                                    (groups_inner,)))
        for j in range(groups_inner):
            s = (1.2 + 0.6 * uni(), 0.8 + 0.6 * uni(), 1.0 + 0.5 * uni())
            axis = (uni() - 0.5, uni() - 0.5, uni() - 0.5)
            ang = 360 * uni()
            shear = [[1, 0.2, 0, 0], [0, 1, 0, -6 + 12.0 * (j + 0.5) / groups_inner],
                     [0.15, 0, 1, 0], [0, 0, 0, 1]]
            inner = mat_mul(shear, mat_mul(mat_scale(s), mat_rotate(axis, ang)))
            world = mat_mul(outer, inner)
            corners += [mat_apply(world, p) for p in box_corners((-1.1,) * 3, (1.1,) * 3)]
            out.append("            Transform {\n                Scale %.4f %.4f %.4f\n"
                       "                Rotate { %.4f %.4f %.4f %.3f }\n"
                       "                Matrix { %s }\n" % (
                           s + axis + (ang, " ".join("%g" % x for row in shear for x in row))))
            # The Matrix goes on the left of what came before, so write it first in the
            # composed product: Matrix * Scale * Rotate (the renderer's rule).
            out.append("                Group {\n                    numObjects %d\n" %
                       per_group)
            current = -1
            for _ in range(per_group):
                m = int(uni() * len(MATERIALS))
                if m != current:
                    out.append("                    MaterialIndex %d\n" % m)
                    current = m
                out.append("                    Sphere { center %.6f %.6f %.6f radius %.7f }\n"
                           % ((2 * uni() - 1), (2 * uni() - 1), (2 * uni() - 1),
                              r0 * (0.5 + uni())))
            out.append("                }\n            }\n")
        out.append("        }\n    }\n")
    out.append("}\n")
    with open(path, "w", newline="\n") as f:
        f.write("".join(out))
    ds = [view.depth(p) for p in corners]
    return n, depth_window(max(0.0, min(ds) - 1), max(ds))


def cylinders_cones(path, view, n, seed):
    rng = random.Random(seed)
    uni = rng.random
    # A solid of radius r and length l shows about 2 r l (side-on) to pi r^2: with l = 3 r
    # on average, a projected area of about 4.5 r^2 (cones somewhat less).
    area = (2 * HALF) ** 2 * 1.7
    r0 = math.sqrt(0.9 * area / (4.5 * n))

    def lines():
        current = -1
        for k in range(n):
            c = tuple((2 * uni() - 1) * HALF for _ in range(3))
            axis = normalize((uni() - 0.5, uni() - 0.5, uni() - 0.5))
            r = r0 * (0.5 + uni())
            half_len = r * (0.75 + 1.5 * uni())
            a = sub(c, scale(axis, half_len))
            b = tuple(c[i] + axis[i] * half_len for i in range(3))
            m = int(uni() * len(MATERIALS))
            if m != current:
                yield "    MaterialIndex %d\n" % m
                current = m
            yield "    %s { base %.6f %.6f %.6f %s %.6f %.6f %.6f radius %.7f }\n" % (
                ("Cylinder", ) + a + ("top",) + b + (r,) if k % 2 == 0 else
                ("Cone",) + a + ("apex",) + b + (r,))

    write_lines(path, header(view) + "Group {\n    numObjects %d\n" % n, lines(), "}\n")
    return box_depth_window(view, (-HALF - 1,) * 3, (HALF + 1,) * 3)


def write_new_paths(outdir, seed, count_scale=1.0, size=BIG, skip_1e6=False):
    """Writes the scenes; returns manifest rows (name, path, W, H, dmin, dmax)."""
    os.makedirs(outdir, exist_ok=True)
    rows = []

    def count(n):
        return max(1, int(round(n * count_scale)))

    def add(name, dwin):
        rows.append((name, os.path.abspath(os.path.join(outdir, name + ".txt")), size, size)
                    + tuple(dwin))

    ortho, persp = ortho_view(), persp_view()
    for k, exp in enumerate((5, 6)):
        if exp == 6 and skip_1e6:
            continue
        name = "persp_random_1e%d" % exp
        add(name, random_spheres(os.path.join(outdir, name + ".txt"), persp, count(10 ** exp),
                                 seed * 100 + 80 + k))
    side = max(2, int(round(math.sqrt(count(10 ** 6) / 2 / 2))))
    lo, hi = torus_obj(os.path.join(outdir, "torus_1e6.obj"), 2 * side, side)
    for view, suffix in ((ortho_view(lo, hi), "ortho"), (persp_view(lo, hi), "persp")):
        name = "mesh_1e6_" + suffix
        mesh_scene(os.path.join(outdir, name + ".txt"), view, "torus_1e6.obj")
        add(name, box_depth_window(view, lo, hi))
    per_group = max(1, count(1000))
    _, dwin = transformed_scene(os.path.join(outdir, "transformed_1e5.txt"), persp, 10, 10,
                                per_group, seed * 100 + 90)
    add("transformed_1e5", dwin)
    for k, exp in enumerate((5, 6)):
        if exp == 6 and skip_1e6:
            continue
        for view, suffix in ((ortho, "ortho"), (persp, "persp")):
            name = "cyl_cone_1e%d_%s" % (exp, suffix)
            add(name, cylinders_cones(os.path.join(outdir, name + ".txt"), view,
                                      count(10 ** exp), seed * 100 + 95 + k))
    return rows


def write_manifest(path, rows):
    with open(path, "w") as f:
        f.write("# name path W H dmin dmax (written by bench/new_path_scenes.py)\n")
        for row in rows:
            f.write("%s %s %d %d %g %g\n" % row)


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description="the new paths' benchmark scenes")
    ap.add_argument("outdir")
    ap.add_argument("--seed", type=int, default=6837)
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--size", type=int, default=BIG)
    ap.add_argument("--skip-1e6", action="store_true")
    a = ap.parse_args()
    rows = write_new_paths(os.path.join(a.outdir, "new"), a.seed, a.scale, a.size, a.skip_1e6)
    write_manifest(os.path.join(a.outdir, "new_manifest.txt"), rows)
    for r in rows:
        print("%s %s %dx%d depth %g..%g" % (r[0], r[1], r[2], r[3], r[4], r[5]))
