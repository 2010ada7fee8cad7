#!/usr/bin/env python3
"""Write the numerical stress scenes into tests/stress/scenes/ with their manifest.

    generate_stress.py [output_dir]

Deterministic: every random choice comes from random.Random(seed) with a
fixed integer seed per scene, and only through Random.random(), whose
sequence Python keeps stable across versions.  All coordinates are built as
exact Fractions and written as exact decimal literals, so the files are
byte-for-byte stable and the geometry is exactly what the comments say
(a corner exactly on a silhouette really has a discriminant of exactly 0).

Many scenes use a camera whose basis is rational (for example a direction
along (3, 4, 0) or (2, 3, 6)), so that sphere centres can be placed at exact
screen coordinates and sample points land exactly on silhouettes, contact
points and equal-depth curves.  The scenes are designed on the lattice of pixel
corners (screen offsets (i/S - 1/2) size); the renderer samples pixel centres,
so Scene.text() moves the written camera by half a pixel against horizontal and
up' (exactly, where the basis is rational), or, where that is not a finite
decimal, renders one more row and column over a screen (S+1)/S as large: either
way the centres sample exactly the designed corner lattice (see
Scene.sampling).  Every literal that matters for an exact
boundary is a binary fraction, so a renderer that parses doubles sees the
same scene (`reference_renderer.py -binary` renders these scenes identically);
the one exception on purpose is silhouette_345_decimal, whose corners lie on
the silhouette only for the decimal values.  Depth ranges 255/32 (or 255/64,
255/128) wide make the depth byte an exact integer wherever t is rational.
"""

import os
import random
import sys
from fractions import Fraction as F

HERE = os.path.dirname(os.path.abspath(__file__))


# ---------------------------------------------------------------------------
# Exact numbers and vectors
# ---------------------------------------------------------------------------


def fmt(q):
    """The exact decimal literal of a Fraction whose denominator is 2^a 5^b."""
    q = F(q)
    den = q.denominator
    twos = fives = 0
    while den % 2 == 0:
        den //= 2
        twos += 1
    while den % 5 == 0:
        den //= 5
        fives += 1
    if den != 1:
        raise ValueError("%s has no finite decimal expansion" % q)
    places = max(twos, fives)
    n = q.numerator * (10 ** places) // q.denominator
    sign = "-" if n < 0 else ""
    digits = str(abs(n)).rjust(places + 1, "0")
    whole, frac = digits[:len(digits) - places], digits[len(digits) - places:]
    frac = frac.rstrip("0")
    return sign + whole + ("." + frac if frac else "")


def v(*c):
    return tuple(F(x) for x in c)


def decimal_literal(q):
    """Whether q has a finite decimal expansion (a denominator 2^a 5^b)."""
    den = F(q).denominator
    for p in (2, 5):
        while den % p == 0:
            den //= p
    return den == 1


def rational_sqrt(q):
    """The rational square root of q >= 0, or None."""
    q = F(q)
    from math import isqrt
    n, d = isqrt(q.numerator), isqrt(q.denominator)
    return F(n, d) if n * n == q.numerator and d * d == q.denominator else None


def rational_basis(direction, up):
    """(horizontal, up') of the camera, exactly, when both are rational; else None."""
    D, U = v(*direction), v(*up)
    delta = sum(c * c for c in D)
    along = sum(a * b for a, b in zip(U, D)) / delta
    Up = tuple(U[n] - along * D[n] for n in range(3))
    lam = sum(c * c for c in Up)
    rd, rl = rational_sqrt(delta), rational_sqrt(lam)
    if rd is None or rl is None:
        return None
    d = tuple(c / rd for c in D)
    u = tuple(c / rl for c in Up)
    hz = (d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0])
    return hz, u


def add(*vs):
    return tuple(sum(c) for c in zip(*vs))


def mul(k, a):
    return tuple(F(k) * c for c in a)


def fmt3(a):
    return " ".join(fmt(c) for c in a)


# ---------------------------------------------------------------------------
# Scene text
# ---------------------------------------------------------------------------


class Scene:
    """A stress scene: camera, background, materials and an object tree.

    Objects are ("mat", i), ("sphere", center, radius) or ("group", [objects]).
    """

    def __init__(self, name, width, height, dmin, dmax, comment):
        self.name = name
        self.width, self.height = width, height
        self.dmin, self.dmax = F(dmin), F(dmax)
        self.comment = comment
        self.camera = None
        self.background = v(0, 0, 0)
        self.materials = []
        self.objects = []

    def set_camera(self, center, direction, up, size):
        self.camera = (v(*center), v(*direction), v(*up), F(size))
        self.sampling = None

    def written_camera(self):
        """(center, size, width, height, how) of the camera as written, with pixel centres
        on the designed corner lattice.

        Corner i of the design is at screen offset (i/S - 1/2) size (S = max(W, H); a
        non-square image is the centre crop).  Pixel centres are half a pitch
        p = size / S further along: moving the camera by -(p/2)(horizontal + up') puts
        them back on the corners, exactly, when the basis is rational and the move a
        finite decimal.  Otherwise, an image one pixel wider and taller over a screen of
        size (S+1)/S size has its centres at (i - W/2) p, the same lattice (one row and
        column more).  Scenes with an irrational basis are generic, not designed on the
        lattice: they keep their camera."""
        center, direction, up, size = self.camera
        w, h = self.width, self.height
        S = max(w, h)
        basis = rational_basis(direction, up)
        if basis is not None:
            horizontal, up_orth = basis
            moved = add(center, mul(-size / (2 * S), add(horizontal, up_orth)))
            if all(decimal_literal(c) for c in moved):
                return moved, size, w, h, "camera moved half a pixel"
            grown = size * (S + 1) / S
            if decimal_literal(grown):
                return center, grown, w + 1, h + 1, "one more row and column"
        return center, size, w, h, "generic camera"

    def text(self):
        _, direction, up, _ = self.camera
        center, size, _, _, _ = self.written_camera()
        out = [""]
        out.append("OrthographicCamera {")
        out.append("    center %s" % fmt3(center))
        out.append("    direction %s" % fmt3(direction))
        out.append("    up %s" % fmt3(up))
        out.append("    size %s" % fmt(size))
        out.append("}")
        out.append("")
        out.append("Background { color %s }" % fmt3(self.background))
        out.append("")
        out.append("Materials {")
        out.append("    numMaterials %d" % len(self.materials))
        for m in self.materials:
            out.append("    PhongMaterial {")
            out.append("        diffuseColor %s" % fmt3(m))
            out.append("    }")
        out.append("}")
        out.append("")
        self._group(out, self.objects, 0)
        out.append("")
        return "\n".join(out)

    def _group(self, out, objects, depth):
        pad = "    " * depth
        count = sum(1 for o in objects if o[0] != "mat")
        out.append(pad + "Group {")
        out.append(pad + "    numObjects %d" % count)
        for o in objects:
            if o[0] == "mat":
                out.append(pad + "    MaterialIndex %d" % o[1])
            elif o[0] == "sphere":
                out.append(pad + "    Sphere {")
                out.append(pad + "        center %s" % fmt3(o[1]))
                out.append(pad + "        radius %s" % fmt(o[2]))
                out.append(pad + "    }")
            else:
                self._group(out, o[1], depth + 1)
        out.append(pad + "}")


# Depth ranges 255/32 wide make the depth byte 32 (dmax - t): integral wherever t is a
# multiple of 1/32, with dyadic (exactly binary) dmin and dmax.
W32 = F(255, 32)
# 1x1 scenes: t = 10 exactly gives the byte 128 (10.03125 - 10) = 4 exactly.
ONE_PIXEL_DMAX = F("10.03125")
ONE_PIXEL_DMIN = ONE_PIXEL_DMAX - F(255, 128)

PALETTE = [v("0.9", "0.2", "0.2"), v("0.2", "0.8", "0.3"), v("0.25", "0.35", "0.95"),
           v("0.95", "0.85", "0.1"), v("0.1", "0.8", "0.85"), v("0.8", "0.3", "0.9"),
           v(1, 1, 1), v("0.5", "0.5", "0.5")]


def sphere(c, r):
    return ("sphere", v(*c), F(r))


class RationalFrame:
    """A camera whose d, up', horizontal are rational: world point of screen (sx, sy, t)."""

    def __init__(self, center, d, u, h):
        self.center, self.d, self.u, self.h = v(*center), v(*d), v(*u), v(*h)

    def point(self, sx, sy, t):
        """center + t d + sx horizontal + sy up'."""
        return add(self.center, mul(t, self.d), mul(sx, self.h), mul(sy, self.u))


def rand_int(rng, lo, hi):
    """A uniform integer in lo..hi from Random.random() alone (stable across versions)."""
    return lo + int(rng.random() * (hi - lo + 1))


# ---------------------------------------------------------------------------
# The scenes
# ---------------------------------------------------------------------------


def far_cameras():
    """The same seeded cluster of spheres seen from 10^3, 10^5 and 10^7 units."""
    rng = random.Random(1001)
    cluster = []
    for k in range(7):
        c = (F(rand_int(rng, -16, 16), 8), F(rand_int(rng, -16, 16), 8),
             F(rand_int(rng, -16, 16), 8))
        r = F(rand_int(rng, 8, 20), 16)
        cluster += [("mat", k % len(PALETTE)), ("sphere", c, r)]
    scenes = []
    # Direction (-2,-1,-2)/4 has |D| = 3/4 (rational); centre (2,1,2)k is 3k away.
    for exp, k in ((3, 334), (5, 33334), (7, 3333334)):
        dist = 3 * k
        s = Scene("far_camera_1e%d" % exp, 64, 64, dist - F("2.5"), dist + F("2.5"),
                  "cluster seen from about 10^%d units, oblique unnormalised camera" % exp)
        s.set_camera((2 * k, k, 2 * k), ("-0.5", "-0.25", "-0.5"), (0, 1, 0), 6)
        s.background = v("0.1", "0.1", "0.1")
        s.materials = PALETTE
        s.objects = list(cluster)
        scenes.append(s)
    # Irrational basis: direction (-3,-1,-2), about 10^5 away; direction (-1,-1,-1), 10^7.
    s = Scene("far_camera_1e5_irrational", 64, 64, 100000, 100007,
              "cluster seen from about 10^5 units along (3,1,2)")
    s.set_camera((3 * 26727, 26727, 2 * 26727), (-3, -1, -2), (0, 0, 1), 6)
    s.materials = PALETTE
    s.objects = list(cluster)
    scenes.append(s)
    s = Scene("far_camera_1e7_irrational", 96, 48, 9999996, 10000004,
              "cluster seen from about 10^7 units along (1,1,1), wide image")
    s.set_camera((5773503, 5773503, 5773503), (-1, -1, -1), (0, 1, 0), 6)
    s.materials = PALETTE
    s.objects = list(cluster)
    scenes.append(s)
    return scenes


def far_axis_345():
    """Camera 10^7 away on the axis; radius-5 silhouette through corners (3,4)."""
    s = Scene("far_axis_1e7_345", 64, 64, F(10 ** 7) - W32, 10 ** 7,
              "r=5 at 1e7: tangent corners at (3,4); depth byte 32 z = 8c integral")
    s.set_camera((0, 0, 10 ** 7), (0, 0, -1), (0, 1, 0), 16)
    s.materials = PALETTE
    s.objects = [("mat", 0), sphere((0, 0, 0), 5), ("mat", 1),
                 sphere((6, -6, -2), "1.25")]
    return [s]


def tiny_offset():
    """Radius-10^-2 spheres 10^5 from the origin, camera 10 and 10^5 units away.

    The basis d = (-0.6,-0.8,0), horizontal = (-0.8,0.6,0), up' = (0,0,1) is rational;
    screen offsets and depths are multiples of 5 * 2^-13, so every centre is dyadic.
    """
    step = F(5, 2 ** 13)                    # the pixel pitch: size 96 * step
    frame_d = v("-0.6", "-0.8", 0)
    frame_h = v("-0.8", "0.6", 0)
    frame_u = v(0, 0, 1)
    base = v(100000, -100000, 100000)
    rng = random.Random(1002)
    # (sx, sy, depth offset, radius) in units of step; 15 = 5*3: tangent at offsets (9, 12);
    # the fourth is an exact duplicate of the third.
    placements = [(-30, -5, 0, 15), (25, 10, 6, 8), (30, -8, -5, 15), (30, -8, -5, 15)]
    for _ in range(5):
        placements.append((rand_int(rng, -40, 40), rand_int(rng, -18, 18),
                           rand_int(rng, -20, 20), rand_int(rng, 3, 18)))
    scenes = []
    for name, dist, direction in (
            ("offset_1e5_tiny_near", 10, (-3, -4, 0)),
            ("offset_1e5_tiny_far", 100000, (F(-3, 1024), F(-4, 1024), 0))):
        center = add(base, mul(-dist, frame_d))
        frame = RationalFrame(center, frame_d, frame_u, frame_h)
        width = F(255, 2 ** 12)  # K = 4096: the byte is 64 - 2.5 (dt - c) where sqrt(Delta) = c step
        s = Scene(name, 96, 48, dist + F(1, 64) - width, dist + F(1, 64),
                  "r~0.01 spheres at 1e5, camera %s away, rational oblique basis" % dist)
        s.set_camera(center, direction, (0, 0, 1), 96 * step)
        s.background = v("0.05", "0.05", "0.1")
        s.materials = PALETTE
        objs = []
        for k, (sx, sy, dt, r) in enumerate(placements):
            objs += [("mat", k % 6), ("sphere", frame.point(sx * step, sy * step,
                                                            dist + dt * step), r * step)]
        s.objects = objs
        scenes.append(s)
    return scenes


def silhouettes_345():
    scenes = []
    # Axis camera, 0.25 grid: r=5 touches the corners (±3,±4), (±4,±3), (±5,0), (0,±5).
    s = Scene("silhouette_345", 64, 64, 10 - W32, 10,
              "r=5 at the origin on a 0.25 grid: 12 corners exactly on the silhouette")
    s.set_camera((0, 0, 10), (0, 0, -1), (0, 1, 0), 16)
    s.materials = PALETTE
    s.objects = [("mat", 2), sphere((0, 0, 0), 5), ("mat", 3),
                 sphere(("6.25", "6.5", 1), "1.25")]
    scenes.append(s)
    # Same at a tenth of the size on a 0.025 grid: non-dyadic corners, 10^3 away.
    s = Scene("silhouette_345_decimal", 64, 64, "999.5", "1000.01",
              "DECIMAL on purpose: r=0.5 on a 0.025 grid 10^3 away, corners (0.3,0.4) on the "
              "silhouette; exact only for the decimal values")
    s.set_camera((0, 0, 1000), (0, 0, -1), (0, 1, 0), "1.6")
    s.materials = PALETTE
    s.objects = [("mat", 4), sphere((0, 0, 0), "0.5"), ("mat", 5),
                 sphere(("0.6", "-0.6", "0.1"), "0.125")]
    scenes.append(s)
    # Oblique camera along (2,3,6) with up (8,5,3) (not orthogonal): d = (2,3,6)/7,
    # up' = (6,2,-3)/7, horizontal = (-3,6,-2)/7, all rational; 0.5 grid.
    frame = RationalFrame((1, 2, 3), v(F(2, 7), F(3, 7), F(6, 7)),
                          v(F(6, 7), F(2, 7), F(-3, 7)), v(F(-3, 7), F(6, 7), F(-2, 7)))
    s = Scene("silhouette_345_oblique", 64, 64, 14 - W32, 14,
              "rational oblique basis, up not orthogonal: silhouettes through corners")
    s.set_camera((1, 2, 3), (1, "1.5", 3), (8, 5, 3), 32)
    s.materials = PALETTE
    s.objects = [("mat", 0), ("sphere", frame.point(0, 0, 14), F(5)),
                 ("mat", 1), ("sphere", frame.point(7, 7, 14), F("2.5")),
                 ("mat", 2), ("sphere", frame.point(-7, 7, 21), F("2.5")),
                 ("mat", 3), ("sphere", frame.point(7, -7, 7), F("2.5")),
                 ("mat", 4), ("sphere", frame.point(-7, -7, 14), F("2.5")),
                 ("mat", 5), ("sphere", frame.point(-7, -7, 14), F("2.5"))]
    scenes.append(s)
    return scenes


def touching_duplicates():
    """A 4x4 grid of touching spheres (ties at every contact point), duplicates,
    and overlapping equal pairs whose equal-depth plane is a pixel column.

    Rational basis d = (-0.6,-0.8,0), horizontal = (-0.8,0.6,0), up' = (0,0,1), with
    screen offsets that are multiples of 2.5, so all centres are dyadic."""
    frame = RationalFrame((30, 40, 0), v("-0.6", "-0.8", 0), v(0, 0, 1), v("-0.8", "0.6", 0))
    s = Scene("touching_duplicates", 128, 128, 50 - W32, 50,
              "touching grid, duplicates, tie columns; depth byte 32 z integral")
    s.set_camera((30, 40, 0), (-3, -4, 0), (3, 4, 10), 64)
    s.background = v("0.2", "0.2", "0.2")
    s.materials = PALETTE
    objs = []
    k = 0
    for sy in (-15, -5, 5, 15):
        for sx in (-15, -5, 5, 15):
            objs += [("mat", k % 6), ("sphere", frame.point(sx, sy, 50), F(5))]
            if (sx + sy) % 20 == 0:  # a duplicate with another material: never visible
                objs += [("mat", 7), ("sphere", frame.point(sx, sy, 50), F(5))]
            k += 1
    group = []
    for sx in (F("-22.5"), F("-17.5"), F("17.5"), F("22.5")):
        group += [("mat", k % 6), ("sphere", frame.point(sx, 26, 50), F(5))]
        k += 1
    objs.append(("group", [("group", group)]))
    s.objects = objs
    return [s]


def up_nearly_parallel():
    scenes = []
    # Axis view, up = 2^-26 (3, 4, 0) + (0, 0, 1): up' = (0.6, 0.8, 0), horizontal = (0.8, -0.6, 0).
    frame = RationalFrame((0, 0, 10), v(0, 0, -1), v("0.6", "0.8", 0), v("0.8", "-0.6", 0))
    s = Scene("up_nearly_parallel_axis", 64, 64, 10 - W32, 10,
              "up 7e-8 from the (anti)direction; off-centre r=5 with corners on the silhouette")
    s.set_camera((0, 0, 10), (0, 0, -1), (F(3, 2 ** 26), F(4, 2 ** 26), 1), 16)
    s.materials = PALETTE
    # Screen offsets that are multiples of 1.25 keep the centres dyadic.
    s.objects = [("mat", 0), ("sphere", frame.point("2.5", "1.25", 10), F(5)),
                 ("mat", 1), ("sphere", frame.point(-5, -5, 9), F("1.25"))]
    scenes.append(s)
    # Oblique, up = D + 2^-20 (2,1,-2): dyadic, so exact in binary; U' = 2^-20 (2,1,-2).
    eps = F(1, 2 ** 20)
    frame = RationalFrame((-4, -8, -8), v(F(1, 3), F(2, 3), F(2, 3)),
                          v(F(2, 3), F(1, 3), F(-2, 3)), v(F(-2, 3), F(2, 3), F(-1, 3)))
    s = Scene("up_nearly_parallel_oblique", 64, 64, 12 - W32, 12,
              "up = direction + 2^-20 (2,1,-2): rational basis, off-centre silhouettes")
    s.set_camera((-4, -8, -8), (1, 2, 2), add(v(1, 2, 2), mul(eps, v(2, 1, -2))), 16)
    s.materials = PALETTE
    # Screen offsets and depths are multiples of 3 so that the centres are decimal.
    s.objects = [("mat", 2), ("sphere", frame.point(0, -3, 12), F(5)),
                 ("mat", 3), ("sphere", frame.point(3, 3, 9), F("2.5")),
                 ("mat", 4), ("sphere", frame.point(-6, 6, 12), F("1.25"))]
    scenes.append(s)
    return scenes


def huge_spheres():
    scenes = []
    # Looking down at a radius-10^6 sphere whose top is at y = 0: t suffers the
    # cancellation (10^6 + 10) - sqrt(10^12 - rho^2); the depth range puts 255 - 5 rho^2
    # just below an integer wherever 64 | (a^2 + b^2).
    s = Scene("huge_floor", 64, 64, 10, "10.0000255",
              "r=1e6 floor seen from 10 above, depth range 2.55e-5 wide (a decimal dmax)")
    s.set_camera((0, 10, 0), (0, -1, 0), (0, 0, -1), 8)
    s.background = v("0.3", "0.5", "0.8")
    s.materials = PALETTE
    s.objects = [("mat", 7), sphere((0, -10 ** 6, 0), 10 ** 6)]
    scenes.append(s)
    s = Scene("huge_floor_spheres", 64, 64, 10 - W32 / 4, 10,
              "r=1e6 floor with small spheres resting on it (one exactly touching)")
    s.set_camera((0, 10, 0), (0, -1, 0), (0, 0, -1), 8)
    s.background = v("0.3", "0.5", "0.8")
    s.materials = PALETTE
    s.objects = [("mat", 7), sphere((0, -10 ** 6, 0), 10 ** 6),
                 ("mat", 0), sphere((0, 1, 0), 1),
                 ("mat", 1), sphere(("2.5", "0.5", "-1.5"), "0.5"),
                 ("mat", 2), sphere(("-2", "0.75", "2"), "0.75")]
    scenes.append(s)
    # Horizon: the top of the huge sphere seen edge-on; the corner (0, 0) is tangent
    # to both the floor and the unit sphere resting on it (a tie at t = 10).
    s = Scene("huge_horizon", 64, 64, 10 - W32 / 4, 10,
              "r=1e6 floor edge-on; a unit sphere touching it at a tangent corner")
    s.set_camera((0, 2, 10), (0, 0, -1), (0, 1, 0), 8)
    s.background = v("0.3", "0.5", "0.8")
    s.materials = PALETTE
    s.objects = [("mat", 7), sphere((0, -10 ** 6, 0), 10 ** 6),
                 ("mat", 0), sphere((0, 1, 0), 1),
                 ("mat", 1), sphere((0, 0, -10 ** 6 - 20), 10 ** 6)]
    scenes.append(s)
    # Inside a radius-10^7 sphere: every t is about -10^7.
    s = Scene("huge_inside", 64, 64, -10000008, -9999998,
              "camera inside r=1e7; spheres beyond its back wall win with t < -1e7")
    s.set_camera((0, 0, 0), (0, 0, -1), (0, 1, 0), 8)
    s.materials = PALETTE
    s.objects = [("mat", 6), sphere((0, 0, "0.5"), 10 ** 7),
                 ("mat", 0), sphere((1, 1, 10 ** 7 + 4), 3),
                 ("mat", 1), sphere((-2, -2, 10 ** 7 - 1), 2)]
    scenes.append(s)
    return scenes


def subpixel_spheres():
    rng = random.Random(1003)
    s = Scene("subpixel_spheres", 64, 64, 11 - W32 / 2, 11,
              "seeded spheres smaller than a pixel (0.125 grid), some exactly at corners")
    s.set_camera((0, 0, 10), (0, 0, -1), (0, 1, 0), 8)
    s.materials = PALETTE
    objs = []
    for k in range(40):
        c = (F(rand_int(rng, -250, 250), 64), F(rand_int(rng, -250, 250), 64),
             F(rand_int(rng, -64, 64), 64))
        objs += [("mat", k % 6), ("sphere", c, F(rand_int(rng, 1, 16), 256))]
    # On a corner (one pixel); tangent at two corners; tangent at one corner (3-4-5).
    objs += [("mat", 0), sphere((1, 1, 0), F(1, 128)),
             ("mat", 1), sphere((F(-2) + F(1, 16), -2, 0), F(1, 16)),
             ("mat", 2), sphere((F(2) + F(3, 64), F(-2) + F(4, 64), 0), F(5, 64))]
    s.objects = objs
    return [s]


def one_pixel():
    scenes = []
    frame = RationalFrame((6, 8, 1), v("-0.6", "-0.8", 0), v(0, 0, 1), v("-0.8", "0.6", 0))
    s = Scene("one_pixel_tangent", 1, 1, ONE_PIXEL_DMIN, ONE_PIXEL_DMAX,
              "1x1: the only corner (-1,-1) exactly on an oblique sphere's silhouette")
    s.set_camera((6, 8, 1), (-3, -4, 0), (0, 0, 1), 2)
    s.materials = PALETTE
    s.objects = [("mat", 0), ("sphere", frame.point("-0.625", "-0.5", 10), F("0.625"))]
    scenes.append(s)
    s = Scene("one_pixel_tie", 1, 1, ONE_PIXEL_DMIN, ONE_PIXEL_DMAX,
              "1x1: two spheres touching at the corner, then a duplicate pair")
    s.set_camera((0, 0, 10), (0, 0, -1), (0, 1, 0), 2)
    s.materials = PALETTE
    s.objects = [("mat", 3), sphere(("-0.625", "-0.5", 0), "0.625"),
                 ("mat", 4), sphere(("-1.375", "-1.5", 0), "0.625"),
                 ("mat", 5), sphere(("-1.375", "-1.5", 0), "0.625")]
    scenes.append(s)
    c = F(-1)
    s = Scene("one_pixel_far", 1, 1, 9999999, "10000000.5",
              "1x1 at 1e7: dyadic 3-4-5 tangency at the corner, depth byte exactly 85")
    s.set_camera((0, 0, 10 ** 7), (0, 0, -1), (0, 1, 0), 2)
    s.materials = PALETTE
    s.objects = [("mat", 1), sphere((c + F(3, 1024), c + F(4, 1024), 0), F(5, 1024))]
    scenes.append(s)
    return scenes


def thin_images():
    scenes = []
    rng = random.Random(1004)
    s = Scene("thin_256x2", 256, 2, 10 - W32 / 2, 10,
              "256x2: rows at y = -0.125 and 0; seeded spheres on a 1/16 lattice")
    s.set_camera((0, 0, 10), (0, 0, -1), (0, 1, 0), 32)
    s.materials = PALETTE
    objs = []
    for k in range(24):
        c = (F(rand_int(rng, -120, 120), 8), F(rand_int(rng, -8, 8), 16),
             F(rand_int(rng, -8, 8), 16))
        objs += [("mat", k % 6), ("sphere", c, F(rand_int(rng, 1, 20), 16))]
    s.objects = objs
    scenes.append(s)
    # 1 x 96: the column is at sx = -0.125; spheres centred on it touch each other
    # at corners of the column (ties with zero discriminant on both).
    s = Scene("column_1x96", 1, 96, 10 - 2 * W32 / 4, 10,
              "1x96: a stack of touching spheres centred on the single column")
    s.set_camera((0, 0, 10), (0, 0, -1), (0, 1, 0), 24)
    s.materials = PALETTE
    objs = []
    y = F(-12)
    for k, r in enumerate((F("1.5"), F(1), F("0.75"), F("0.5"), F("1.25"), F(2),
                           F("0.25"), F("1.75"))):
        y += r
        objs += [("mat", k % 6), sphere((F("-0.125"), y, 0), r)]
        y += r
    s.objects = objs
    scenes.append(s)
    return scenes


def depth_integers():
    """Four spheres of radius 15 pixels (3.75 on the 0.25 grid), each with 81 corners
    where sqrt(Delta) = c/4 is rational (a^2 + b^2 + c^2 = 225).  With K = 255/(dmax -
    dmin) = 4 the depth byte is 4 (dmax - t0) + c there: exactly an integer.  The far
    variant uses K = 6, integral for even c only."""
    scenes = []
    for name, dist, width in (("depth_integers", 10, F("63.75")),
                              ("depth_integers_far", 100010, F("42.5"))):
        s = Scene(name, 64, 64, dist + 30 - width, dist + 30,
                  "four r=3.75 spheres on a 0.25 grid: 324 corners with rational t, "
                  "integral depth bytes")
        s.set_camera((0, 0, dist), (0, 0, -1), (0, 1, 0), 16)
        s.materials = PALETTE
        objs = []
        for k, (x, y, z) in enumerate(((-4, -4, 0), (4, -4, "-0.5"), (-4, 4, -1),
                                       (4, 4, "-1.5"))):
            objs += [("mat", k), sphere((x, y, z), "3.75")]
        s.objects = objs
        scenes.append(s)
    return scenes


def near_tangent():
    """Silhouettes 10^-12 inside and outside a corner, 10^5 away on an oblique camera."""
    frame_d = v("-0.6", "-0.8", 0)
    frame_h = v("-0.8", "0.6", 0)
    frame_u = v(0, 0, 1)
    dist = 100000
    center = mul(-dist, frame_d)
    frame = RationalFrame(center, frame_d, frame_u, frame_h)
    s = Scene("near_tangent_far", 64, 64, dist - 6, dist + 6,
              "r = 5 +- 1e-12 with corners at (3,4): hit and miss by 1e-11 in the discriminant")
    s.set_camera(center, (-3, -4, 0), (0, 0, 1), 32)
    s.materials = PALETTE
    # Screen offsets +-10 keep the centres integral.  5.000000000001 and 4.999999999999
    # round to doubles on the same side of 5; 5.0000000000000000001 rounds to 5 itself,
    # which is tangent, a hit either way.
    s.objects = [("mat", 0), ("sphere", frame.point(-10, 10, dist), F("5.000000000001")),
                 ("mat", 1), ("sphere", frame.point(10, 10, dist), F("4.999999999999")),
                 ("mat", 2), ("sphere", frame.point(-10, -10, dist), F(5)),
                 ("mat", 3), ("sphere", frame.point(10, -10, dist), F("5.0000000000000000001"))]
    return [s]


def random_oblique():
    scenes = []
    sizes = ((64, 64), (96, 48), (48, 96))
    for n in range(3):
        rng = random.Random(2000 + n)
        w, h = sizes[n]
        while True:
            d = tuple(F(rand_int(rng, -32, 32), 8) for _ in range(3))
            u = tuple(F(rand_int(rng, -32, 32), 8) for _ in range(3))
            cr = (d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2],
                  d[0] * u[1] - d[1] * u[0])
            if any(d) and any(cr):
                break
        dnorm = sum(float(c) ** 2 for c in d) ** 0.5
        dist = rand_int(rng, 15, 40)
        target = tuple(F(rand_int(rng, -8, 8), 4) for _ in range(3))
        center = tuple(target[i] - F(round(dist * float(d[i]) / dnorm * 100), 100)
                       for i in range(3))
        spheres = []
        for k in range(8):
            c = tuple(target[i] + F(rand_int(rng, -24, 24), 8) for i in range(3))
            r = F(rand_int(rng, 4, 24), 8)
            spheres.append((c, r))
        spheres.append(spheres[rand_int(rng, 0, 3)])  # an exact duplicate, later in the file
        ts = []
        for c, r in spheres:
            t0 = sum(float(c[i] - center[i]) * float(d[i]) for i in range(3)) / dnorm
            ts += [t0 - float(r), t0 + float(r)]
        dmin = F(int(min(ts) * 4) - 1, 4)
        dmax = F(int(max(ts) * 4) + 1, 4)
        s = Scene("random_oblique_%d" % (n + 1), w, h, dmin, dmax,
                  "seeded oblique unnormalised camera, up not orthogonal, nested groups")
        s.set_camera(center, d, u, F(rand_int(rng, 16, 40), 4))
        s.background = v("0.1", "0.15", "0.2")
        s.materials = PALETTE
        objs = []
        inner = []
        for k, (c, r) in enumerate(spheres):
            item = [("mat", rand_int(rng, 0, len(PALETTE) - 1)), ("sphere", c, r)]
            (inner if k % 3 == 1 else objs).extend(item)
        objs.append(("group", [("group", inner), ("group", [])]))
        s.objects = objs
        scenes.append(s)
    return scenes


def all_scenes():
    return (far_cameras() + far_axis_345() + tiny_offset() + silhouettes_345()
            + touching_duplicates() + up_nearly_parallel() + huge_spheres()
            + subpixel_spheres() + one_pixel() + thin_images() + depth_integers()
            + near_tangent() + random_oblique())


def main(argv):
    out_dir = argv[0] if argv else os.path.join(HERE, "scenes")
    os.makedirs(out_dir, exist_ok=True)
    lines = ["# Numerical stress scenes, written by tests/stress/generate_stress.py (do not edit).",
             "# One line per scene, the render command's arguments:",
             "#   file.txt W H dmin dmax"]
    for s in all_scenes():
        path = os.path.join(out_dir, s.name + ".txt")
        with open(path, "w", newline="\n") as f:
            f.write(s.text())
        _, _, width, height, how = s.written_camera()
        lines.append("# %s (%s)" % (s.comment, how))
        lines.append("%s.txt %d %d %s %s" % (s.name, width, height, fmt(s.dmin), fmt(s.dmax)))
    with open(os.path.join(out_dir, "manifest.txt"), "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
