#!/usr/bin/env python3
"""Deterministic benchmark scene generator ("Fast at every scale").

Writes, into the directory given on the command line (default bench/out/scenes):

  random_1e3.txt, random_1e5.txt, random_1e6.txt
      N random spheres in a 20x20x20 box, radii chosen so that about 60% of the
      box's silhouette is covered, eight materials, an oblique camera whose
      direction and up are not unit length (and up is not perpendicular to
      direction). The camera centre is inside the box, so part of every scene
      lies at negative t (the orthographic camera's tmin is minus infinity).
  nested_8x4.txt
      Groups nested 8 levels deep, 4 children each: 4^7 = 16384 innermost
      groups of 4 spheres, 4^8 = 65536 leaf spheres, laid out as a jittered
      quadtree so each group is spatially compact.
  stack_*.txt, shells_*.txt, one_cell_*.txt, stack_with_dust_*.txt
      Adversarial shapes for the image-plane grid (see write_adversarial), listed in
      adversarial_manifest.txt; not with --skip-adversarial.
  manifest.txt
      One line per 4096x4096 benchmark case: `name path W H dmin dmax`. The
      seven course scenes are listed by their path in the shared conformance
      directory; they are not copied.

Every MaterialIndex that a sphere depends on is written inside the sphere's
own group, so the scenes do not depend on whether a nested group inherits its
parent's current material.

  exactness/*.txt, exactness_manifest.txt
      Scenes whose image is ordinary but where doubles cannot decide (a far
      camera, concentric shells, equal values written differently), each with
      the yardstick it is timed against: bench/exactness_scenes.py. Manifest
      lines: `name path W H dmin dmax yardstick` (yardstick `-` for a yardstick).

  scaling/random_1eK.txt, scaling_manifest.txt
      The scaling curves' scenes: write_random's spheres for K = 3 up to
      --scaling-max (default 7: 10^7 spheres, about 850 MB), one line each
      (`name path N dmin dmax`); run.py picks the image sizes. Only with --scaling
      or --scaling-only.

Usage: generate_scenes.py [OUTDIR] [--seed N] [--skip-1e6] [--skip-adversarial] [--course-dir DIR]
                          [--exactness-only] [--new-only] [--skip-new] [--new-scale F] [--new-size S]
                          [--scaling] [--scaling-only] [--scaling-max K]

  new/*.txt, new/torus_1e6.obj, new_manifest.txt
      The new paths' cases (perspective, meshes, transforms, cylinders and cones):
      bench/new_path_scenes.py.
"""

import argparse
import math
import os
import random
import sys
import time

import exactness_scenes
import new_path_scenes
from vec3 import cross, dot, normalize, scale, sub

BENCH_DIR = os.path.dirname(os.path.abspath(__file__))
REPO_DIR = os.path.dirname(BENCH_DIR)
DEFAULT_OUT = os.path.join(BENCH_DIR, "out", "scenes")
DEFAULT_COURSE_DIR = os.path.normpath(
    os.path.join(REPO_DIR, "..", "shared", "conformance", "assignment1"))

BIG = 4096  # image size of the large cases

# Eight diffuse colours; 0.1 and 0.7 truncate to 25 and 178 (not exact bytes).
MATERIALS = [
    (0.9, 0.1, 0.1), (0.1, 0.8, 0.2), (0.2, 0.3, 0.95), (0.95, 0.85, 0.1),
    (0.7, 0.2, 0.8), (0.1, 0.75, 0.8), (1.0, 1.0, 1.0), (0.55, 0.35, 0.15),
]

CHUNK = 1 << 22  # flush the text buffer every ~4 MB


class Camera:
    """Orthographic camera basis, computed as the conformance README states."""

    def __init__(self, center, direction, up):
        self.center, self.direction, self.up = center, direction, up
        self.d = normalize(direction)
        self.u = normalize(sub(up, scale(self.d, dot(up, self.d))))
        self.h = cross(self.d, self.u)
        self.size = None

    def fit(self, corners, margin=1.02):
        """Choose `size` so that every corner projects inside the image."""
        ext = 0.0
        for p in corners:
            q = sub(p, self.center)
            ext = max(ext, abs(dot(q, self.h)), abs(dot(q, self.u)))
        self.size = 2.0 * ext * margin

    def text(self):
        f = lambda v: "%g %g %g" % v
        return ("OrthographicCamera {\n    center %s\n    direction %s\n"
                "    up %s\n    size %.6f\n}\n\n" %
                (f(self.center), f(self.direction), f(self.up), self.size))


def header_text(camera, background, materials):
    out = [camera.text()]
    out.append("Background { color %g %g %g }\n\n" % background)
    out.append("Materials {\n    numMaterials %d\n" % len(materials))
    for m in materials:
        out.append("    PhongMaterial { diffuseColor %g %g %g }\n" % m)
    out.append("}\n\n")
    return "".join(out)


def box_corners(lo, hi):
    return [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
            for z in (lo[2], hi[2])]


class Writer:
    """Large buffered text writes."""

    def __init__(self, path):
        self.f = open(path, "w", buffering=CHUNK, newline="\n")
        self.parts, self.size = [], 0

    def put(self, s):
        self.parts.append(s)
        self.size += len(s)
        if self.size >= CHUNK:
            self.flush()

    def flush(self):
        self.f.write("".join(self.parts))
        self.parts, self.size = [], 0

    def close(self):
        self.flush()
        self.f.close()


def depth_range(lo, hi):
    # Round outwards to 3 decimals so the manifest is short and exact.
    return math.floor(lo * 1000) / 1000, math.ceil(hi * 1000) / 1000


def write_random(path, n, seed):
    """N random spheres in [-10, 10]^3; returns (count, dmin, dmax, bytes)."""
    rng = random.Random(seed)
    half = 10.0
    cam = Camera(center=(3.0, 1.5, 4.0), direction=(-1.3, -0.7, -2.1),
                 up=(0.3, 2.0, 0.2))
    cam.fit(box_corners((-half,) * 3, (half,) * 3))
    # Coverage of the box silhouette ~ 1 - exp(-N pi E[r^2] / A), A = projected
    # area of the cube = side^2 * (|dx| + |dy| + |dz|) for unit d. Aim for 0.9
    # in the exponent (about 60% covered); radii uniform in [0.5, 1.5] r0.
    area = (2 * half) ** 2 * sum(abs(c) for c in cam.d)
    r0 = math.sqrt(0.9 * area / (math.pi * n * (1.0 + 1.0 / 12.0)))
    w = Writer(path)
    w.put(header_text(cam, (0.15, 0.15, 0.2), MATERIALS))
    w.put("Group {\n    numObjects %d\n" % n)
    dx, dy, dz = cam.d
    cx, cy, cz = cam.center
    tlo, thi = math.inf, -math.inf
    current = -1
    uni = rng.random
    nmat = len(MATERIALS)
    lines = []
    for _ in range(n):
        x = (2 * uni() - 1) * half
        y = (2 * uni() - 1) * half
        z = (2 * uni() - 1) * half
        r = r0 * (0.5 + uni())
        m = int(uni() * nmat)
        # Round first so the depth range is computed from the written values.
        xs, ys, zs, rs = "%.6f" % x, "%.6f" % y, "%.6f" % z, "%.7f" % r
        t = (float(xs) - cx) * dx + (float(ys) - cy) * dy + (float(zs) - cz) * dz
        rv = float(rs)
        if t - rv < tlo:
            tlo = t - rv
        if t + rv > thi:
            thi = t + rv
        if m != current:
            lines.append("    MaterialIndex %d\n" % m)
            current = m
        lines.append("    Sphere { center %s %s %s radius %s }\n" % (xs, ys, zs, rs))
        if len(lines) >= 65536:
            w.put("".join(lines))
            lines = []
    w.put("".join(lines))
    w.put("}\n")
    w.close()
    dmin, dmax = depth_range(tlo, thi)
    return n, dmin, dmax


def write_nested(path, levels, fanout, seed):
    """Groups nested `levels` deep with `fanout` (4) children each."""
    assert fanout == 4
    rng = random.Random(seed)
    half = 16.0
    direction = (0.4, -0.3, -1.0)  # looking at the origin from 30 units away
    back = 30.0 / math.sqrt(dot(direction, direction))
    cam = Camera(center=scale(direction, -back), direction=direction,
                 up=(0.0, 1.0, 0.3))
    w = Writer(path)
    # The header needs `size`, which needs the extent; the extent is bounded by
    # the jitter: z stays within +-half (sum of s/2 over the levels < half).
    cam.fit(box_corners((-half, -half, -half), (half, half, half)))
    w.put(header_text(cam, (0.05, 0.05, 0.05), MATERIALS[:6]))
    state = {"leaves": 0, "tlo": math.inf, "thi": -math.inf}
    dx, dy, dz = cam.d
    cx, cy, cz = cam.center
    offsets = ((-1, -1), (1, -1), (-1, 1), (1, 1))
    parts = []

    def emit(level, center, s, indent):
        # A group at `level` (1-based) whose cell is centre +- s in x and y.
        pad = " " * indent
        parts.append("%sGroup {\n%s numObjects %d\n" % (pad, pad, fanout))
        c = s / 2.0
        if level == levels:
            current = -1
            for ox, oy in offsets:
                x = center[0] + ox * c
                y = center[1] + oy * c
                z = center[2] + (2 * rng.random() - 1) * c
                r = c * (0.45 + 0.5 * rng.random())
                m = int(rng.random() * 6)
                xs, ys, zs, rs = "%.6f" % x, "%.6f" % y, "%.6f" % z, "%.7f" % r
                if m != current:
                    parts.append("%s MaterialIndex %d\n" % (pad, m))
                    current = m
                parts.append("%s Sphere { center %s %s %s radius %s }\n" %
                             (pad, xs, ys, zs, rs))
                t = (float(xs) - cx) * dx + (float(ys) - cy) * dy + (float(zs) - cz) * dz
                rv = float(rs)
                state["tlo"] = min(state["tlo"], t - rv)
                state["thi"] = max(state["thi"], t + rv)
                state["leaves"] += 1
        else:
            for ox, oy in offsets:
                child = (center[0] + ox * c, center[1] + oy * c,
                         center[2] + (2 * rng.random() - 1) * c)
                emit(level + 1, child, c, indent + 1)
        parts.append("%s}\n" % pad)
        if len(parts) > 65536:
            w.put("".join(parts))
            parts.clear()

    emit(1, (0.0, 0.0, 0.0), half, 0)
    w.put("".join(parts))
    w.close()
    dmin, dmax = depth_range(state["tlo"], state["thi"])
    return state["leaves"], dmin, dmax


def course_cases(course_dir):
    """The course's published command lines: (name, path, dmin, dmax)."""
    cases = []
    cmds = os.path.join(course_dir, "commands.txt")
    with open(cmds) as f:
        for line in f:
            tok = line.split()
            if not tok:
                continue
            scene = tok[tok.index("-input") + 1]
            k = tok.index("-depth")
            name = os.path.splitext(scene)[0]
            cases.append((name, os.path.join(course_dir, scene),
                          float(tok[k + 1]), float(tok[k + 2])))
    return cases


# ---- Adversarial shapes for the image-plane grid ---------------------------------------
# Scenes whose shape, not their size, used to make the orthographic grid quadratic (every
# disc listed in every cell: 8,000 stacked spheres took 18 s and 5 GB, 46,341 overflowed
# 32-bit counts and crashed). Written by the benchmark step, never committed; listed in
# adversarial_manifest.txt (`name path W H dmin dmax`), timed by run.py's adversarial section.

AXIS_CAMERA = ("OrthographicCamera {\n    center 0 0 10\n    direction 0 0 -1\n"
               "    up 0 1 0\n    size %s\n}\n\n")


def write_spheres(path, camera_size, spheres, materials=MATERIALS[:2]):
    """One group of (x, y, z, r, material) spheres under the axis camera."""
    w = Writer(path)
    w.put(AXIS_CAMERA % camera_size)
    w.put("Background { color 0.1 0.1 0.1 }\n\n")
    w.put("Materials {\n    numMaterials %d\n" % len(materials))
    for m in materials:
        w.put("    PhongMaterial { diffuseColor %g %g %g }\n" % m)
    w.put("}\n\nGroup {\n    numObjects %d\n" % len(spheres))
    current = -1
    lines = []
    for x, y, z, r, m in spheres:
        if m != current:
            lines.append("    MaterialIndex %d\n" % m)
            current = m
        lines.append("    Sphere { center %s %s %s radius %s }\n" % (x, y, z, r))
        if len(lines) >= 65536:
            w.put("".join(lines))
            lines = []
    w.put("".join(lines))
    w.put("}\n")
    w.close()


def stack(n):
    """n unit spheres on the view axis, one behind the other (`center 0 0 -k`), camera
    size 1: every disc covers the whole view."""
    return "1", [("0", "0", "%d" % -k, "1", k % 2) for k in range(n)]


def shells(n, seed):
    """n nearly concentric spheres (centres within 10^-3 of the origin, radii 1 to 2, in
    random order), camera size 1: each covers the view, none hides the next one everywhere."""
    rng = random.Random(seed)
    order = list(range(n))
    rng.shuffle(order)
    out = []
    for k in order:
        c = ["%.6f" % ((2 * rng.random() - 1) * 1e-3) for _ in range(3)]
        out.append((c[0], c[1], c[2], "%.9f" % (1 + k / n), k % 2))
    return "1", out


def one_cell(n, seed):
    """n spheres of radius 10^-4 within 10^-3 of one point, before a backdrop sphere that
    fills the view (size 10): all of them fall into one cell of the grid."""
    rng = random.Random(seed)
    out = [("0", "0", "-100", "20", 0)]
    for _ in range(n - 1):
        out.append(("%.7f" % (1.2345 + rng.random() * 1e-3), "%.7f" % (0.5678 + rng.random() * 1e-3),
                    "%.6f" % ((2 * rng.random() - 1) * 5), "0.0001", 1))
    return "10", out


def stack_with_dust(n, seed):
    """n / 2 stacked unit spheres and n / 2 specks of dust scattered over the rest of the
    view (size 4): the dust keeps cells open in every row the stacked discs span."""
    rng = random.Random(seed)
    half = n // 2
    out = [("0", "0", "%d" % -k, "1", 0) for k in range(half)]
    for _ in range(n - half):
        out.append(("%.6f" % ((2 * rng.random() - 1) * 2), "%.6f" % ((2 * rng.random() - 1) * 2),
                    "%.6f" % (2 + rng.random()), "0.001", 1))
    return "4", out


def write_adversarial(outdir, seed):
    """Writes the adversarial scenes and their manifest; returns the manifest rows."""
    cases = [
        ("stack_8000", stack(8000), 200, 9, 11),
        ("stack_46341", stack(46341), 200, 9, 11),
        ("shells_46341", shells(46341, seed), 200, 7, 9),
        ("one_cell_100000", one_cell(100000, seed + 1), 1024, 5, 90),
        ("stack_with_dust_200000", stack_with_dust(200000, seed + 2), 1024, 5, 11),
    ]
    rows = []
    for name, (size, spheres), pixels, dmin, dmax in cases:
        path = os.path.join(outdir, name + ".txt")
        t0 = time.perf_counter()
        write_spheres(path, size, spheres)
        rows.append((name, os.path.abspath(path), pixels, pixels, dmin, dmax))
        print("wrote    %-22s %s: %d spheres, %.1f MB, %.1f s" %
              (name, path, len(spheres), os.path.getsize(path) / 1e6, time.perf_counter() - t0))
    with open(os.path.join(outdir, "adversarial_manifest.txt"), "w") as f:
        f.write("# name path W H dmin dmax (written by bench/generate_scenes.py)\n")
        for row in rows:
            f.write("%s %s %d %d %g %g\n" % row)
    return rows


def write_scaling(outdir, seed, max_exponent):
    """The scaling curves' scenes, 10^3 up to 10^max_exponent random spheres (write_random),
    and scaling_manifest.txt (`name path N dmin dmax`)."""
    os.makedirs(os.path.join(outdir, "scaling"), exist_ok=True)
    rows = []
    for k in range(3, max_exponent + 1):
        name = "random_1e%d" % k
        path = os.path.join(outdir, "scaling", name + ".txt")
        t0 = time.perf_counter()
        count, dmin, dmax = write_random(path, 10 ** k, seed + k)
        rows.append((name, os.path.abspath(path), count, dmin, dmax))
        print("wrote    scaling %-8s %s: %d spheres, %.1f MB, %.1f s" %
              (name, path, count, os.path.getsize(path) / 1e6, time.perf_counter() - t0))
    mpath = os.path.join(outdir, "scaling_manifest.txt")
    with open(mpath, "w") as f:
        f.write("# name path N dmin dmax (written by bench/generate_scenes.py)\n")
        for row in rows:
            f.write("%s %s %d %g %g\n" % row)
    print("wrote    scaling        %s: %d scenes" % (mpath, len(rows)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("outdir", nargs="?", default=DEFAULT_OUT)
    ap.add_argument("--seed", type=int, default=6837)
    ap.add_argument("--skip-1e6", action="store_true",
                    help="do not write the 10^6-sphere scene")
    ap.add_argument("--course-dir", default=DEFAULT_COURSE_DIR)
    ap.add_argument("--skip-adversarial", action="store_true",
                    help="do not write the adversarial scenes (adversarial_manifest.txt)")
    ap.add_argument("--exactness-only", action="store_true",
                    help="write only the exactness scenes and their manifest")
    ap.add_argument("--new-only", action="store_true",
                    help="write only the new paths' scenes (new_manifest.txt)")
    ap.add_argument("--skip-new", action="store_true", help="do not write the new paths' scenes")
    ap.add_argument("--new-scale", type=float, default=1.0,
                    help="multiply the new paths' primitive counts (e.g. 0.01 while developing)")
    ap.add_argument("--new-size", type=int, default=new_path_scenes.BIG,
                    help="image size of the new paths' cases (default %d)" % new_path_scenes.BIG)
    ap.add_argument("--scaling", action="store_true",
                    help="also write the scaling curves' scenes (scaling_manifest.txt)")
    ap.add_argument("--scaling-only", action="store_true",
                    help="write only the scaling curves' scenes")
    ap.add_argument("--scaling-max", type=int, default=7,
                    help="the largest scaling scene has 10^K spheres (default 7)")
    args = ap.parse_args(argv)

    os.makedirs(args.outdir, exist_ok=True)
    # --- The scaling curves (run.py --scaling) ---
    if args.scaling or args.scaling_only:
        write_scaling(args.outdir, args.seed * 100 + 80, args.scaling_max)
    if args.scaling_only:
        return 0
    # --- The new paths (bench/new_path_scenes.py) ---
    if not args.skip_new and not args.exactness_only:
        t0 = time.perf_counter()
        rows = new_path_scenes.write_new_paths(os.path.join(args.outdir, "new"), args.seed,
                                               args.new_scale, args.new_size, args.skip_1e6)
        new_path_scenes.write_manifest(os.path.join(args.outdir, "new_manifest.txt"), rows)
        print("wrote    new paths      %s: %d cases, %.1f s" % (
            os.path.join(args.outdir, "new_manifest.txt"), len(rows), time.perf_counter() - t0))
    if args.new_only:
        return 0
    # --- Exactness where doubles cannot decide (bench/exactness_scenes.py) ---
    rows = exactness_scenes.write_exactness(os.path.join(args.outdir, "exactness"), args.seed)
    epath = os.path.join(args.outdir, "exactness_manifest.txt")
    with open(epath, "w") as f:
        f.write("# name path W H dmin dmax yardstick (written by bench/generate_scenes.py)\n")
        for name, path, w, h, dmin, dmax, yardstick in rows:
            f.write("%s %s %d %d %s %s %s\n" % (name, os.path.abspath(path), w, h, dmin, dmax,
                                                yardstick or "-"))
    print("wrote    exactness      %s: %d scenes" % (epath, len(rows)))
    if args.exactness_only:
        return 0
    # --- end of the exactness block ---
    manifest = []
    for name, path, dmin, dmax in course_cases(args.course_dir):
        manifest.append((name, os.path.abspath(path), BIG, BIG, dmin, dmax))
        print("course   %-14s %s (referenced, %dx%d)" % (name, path, BIG, BIG))

    jobs = [("random_1e3", 10 ** 3), ("random_1e5", 10 ** 5)]
    if not args.skip_1e6:
        jobs.append(("random_1e6", 10 ** 6))
    for i, (name, n) in enumerate(jobs):
        path = os.path.join(args.outdir, name + ".txt")
        t0 = time.perf_counter()
        count, dmin, dmax = write_random(path, n, args.seed * 100 + i)
        dt = time.perf_counter() - t0
        manifest.append((name, os.path.abspath(path), BIG, BIG, dmin, dmax))
        print("wrote    %-14s %s: %d spheres, %.1f MB, depth %g..%g, %.1f s" %
              (name, path, count, os.path.getsize(path) / 1e6, dmin, dmax, dt))

    name = "nested_8x4"
    path = os.path.join(args.outdir, name + ".txt")
    t0 = time.perf_counter()
    count, dmin, dmax = write_nested(path, 8, 4, args.seed * 100 + 50)
    dt = time.perf_counter() - t0
    manifest.append((name, os.path.abspath(path), BIG, BIG, dmin, dmax))
    print("wrote    %-14s %s: 8 levels x 4 children, %d leaf spheres, %.1f MB, "
          "depth %g..%g, %.1f s" % (name, path, count, os.path.getsize(path) / 1e6,
                                     dmin, dmax, dt))

    mpath = os.path.join(args.outdir, "manifest.txt")
    with open(mpath, "w") as f:
        f.write("# name path W H dmin dmax (written by bench/generate_scenes.py)\n")
        for row in manifest:
            f.write("%s %s %d %d %g %g\n" % row)
    print("wrote    manifest       %s: %d cases" % (mpath, len(manifest)))
    if not args.skip_adversarial:
        write_adversarial(args.outdir, args.seed * 100 + 70)
    return 0


if __name__ == "__main__":
    sys.exit(main())
