#!/usr/bin/env python3
"""Exact reference renderer for the 6.837 assignment-2 scene format.

    reference_renderer2.py -input scene.txt -size W H [-output out.tga]
                           [-depth dmin dmax depth.tga] [-normals normals.tga]
                           [-shade_back] [-specular_fix] [-exact] [-stats]

Renders perspective and orthographic cameras, spheres, planes, triangles, .obj meshes and
transforms with diffuse shading under directional lights, by the rules of
../shared/conformance/COURSE.md (sections 1, 2.2, 4, 5, 6 and, where the course is silent,
section 9).  Every decision the images depend on (hit or miss, the nearest hit and ties,
back faces, the sign of each N.L, and every colour, depth and normal byte) is made as exact
arithmetic on the scene's decimal numbers would make it, after rounding each transcendental
constant (tan of half the camera angle, sine and cosine of each rotation, sin/|axis| of a
Rotate) once, correctly, to the nearest double.  It shares no code with the C++ renderer.

How
---
Every quantity is an algebraic function of the scene's rationals, the camera's square roots
sqrt(D.D) and sqrt(U'.U') (the field K0 = Q(sqrt lam)(sqrt delta)), and per hit at most a
few more square roots (a sphere's discriminant, the normal's length, the lights' direction
lengths, the ray's length for depth).  Each decision is first taken on `Ball`s (doubles
with rigorous error bounds, ref2_numbers); when a Ball cannot tell (the value is too close
to the boundary), the decision is re-taken exactly in a tower of quadratic extensions
(`Ex`, `Chain`), where signs are exact.  Quotients are kept as numerator and denominator, so
the tower never divides.  -exact forces the exact path for every decision (slow: a check
of the fast path on small images); -stats counts the decisions that went exact.

Geometry (all exact; see ref2_scene for the transforms):
  camera: d = D/|D|, up' = U'/|U'| with U' = U - (U.D/D.D) D, horizontal = d x up';
    pixel (i, j), j from the bottom, samples x = (i + 1/2 + (S - W)/2)/S,
    y = (j + 1/2 + (S - H)/2)/S, S = max(W, H) (centre crop of the square);
    orthographic: origin center + (x - 1/2) size horizontal + (y - 1/2) size up',
      direction d, tmin = -inf;
    perspective: origin center, direction r = d + (2x - 1) tau horizontal
      + (2y - 1) tau up', tau = tan(angle/2) rounded once, tmin = 0; t is measured in
      units of r (|r|^2 = 1 + ((2x-1)^2 + (2y-1)^2) tau^2 is rational) and the depth
      image's distance is t |r|.
  sphere (object space, f = A O + b - c, e = A r): t = (-f.e -+ sqrt(D))/(e.e),
    D = (f.e)^2 - (e.e)(f.f - rho^2); the near root unless it is < tmin.
  plane (world): t = (offset' - O.N)/(r.N), missed when r.N = 0.
  triangle (world): the Pluecker side of the ray against each edge; hit when no side has
    the sign opposite to r.n (edges and vertices closed), missed when r.n = 0.
  nearest: smallest t; at exactly equal t the earlier primitive in the file.
  shading: c = 255 k (ambient + sum_i max(N.L_i, 0) light_i) with N, L_i unit, ambient 1
    when there are no lights; back faces (r.N > 0 strictly) black unless -shade_back,
    which flips N; each byte clamp(floor(c), 0, 255).
  depth byte clamp(floor(255 (dmax - t|r|)/(dmax - dmin)), 0, 255), normals byte
    clamp(floor(255 |N_k|/|N|), 0, 255); background 0 in both.
"""

import math
import sys
from fractions import Fraction

import reference_renderer as rr
import ref2_capped
import ref2_numbers as num
import ref2_scene
import ref2_shading
from ref2_numbers import Ball, Chain, Ex, UNKNOWN, ball

PROGRAM = "reference_renderer2"
InputError = rr.InputError
MISS, UNSURE = None, "unsure"


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def vsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def vadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def vscale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def mat_apply(m, v):
    return tuple(m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] for i in range(3))


def mat_apply_t(m, v):
    return tuple(m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2] for i in range(3))


def bvec(v):
    return tuple(ball(x) for x in v)


def bmat(m):
    return [[ball(x) for x in row] for row in m]


def exvec(v):
    return tuple(Ex.rational(x) for x in v)


def clamp_floor(x):
    if not x > 0:
        return 0
    if not x < 256:
        return 255
    return min(255, math.floor(x))


# ---------------------------------------------------------------------------
# Camera
# ---------------------------------------------------------------------------


class Ray:
    """A ray in either number type: origin O, direction r, tmin (None: -inf)."""

    __slots__ = ("O", "r", "tmin", "_mr")

    def __init__(self, O, r, tmin):
        self.O, self.r, self.tmin, self._mr = O, r, tmin, None

    def moment(self):
        if self._mr is None:
            self._mr = cross(self.O, self.r)
        return self._mr


class Camera:
    def __init__(self, scene, width, height, exact_only):
        kind, E, D, U, value = scene.camera
        self.kind = kind
        delta = rr.dot(D, D)
        k = rr.dot(U, D) / delta
        Up = tuple(U[n] - k * D[n] for n in range(3))
        lam = rr.dot(Up, Up)
        Hv = rr.cross(D, Up)
        chain = Chain()
        sd = chain.sqrt(delta)
        sl = chain.sqrt(lam)
        self.K0 = chain.top
        # unit vectors, exactly: d = D sqrt(delta)/delta, up' = U' sqrt(lam)/lam,
        # horizontal = H sqrt(delta) sqrt(lam)/(delta lam)
        self.xd = tuple(sd * (x / delta) for x in D)
        self.xu = tuple(sl * (x / lam) for x in Up)
        self.xh = tuple((sd * sl) * (x / (delta * lam)) for x in Hv)
        self.xE = exvec(E)
        self.bd = tuple(x.ball() for x in self.xd)
        self.bu = tuple(x.ball() for x in self.xu)
        self.bh = tuple(x.ball() for x in self.xh)
        self.bE = bvec(E)
        S = max(width, height)
        xs = [Fraction(2 * i + 1 + S - width, 2 * S) for i in range(width)]
        ys = [Fraction(2 * j + 1 + S - height, 2 * S) for j in range(height)]
        if kind == "ortho":
            size = value
            self.tmin = None
            self.qx = [(x - Fraction(1, 2)) * size for x in xs]
            self.qy = [(y - Fraction(1, 2)) * size for y in ys]
        else:
            tau = num.tan_half_degrees(value)
            self.tau = tau
            self.tmin = Fraction(0)
            self.qx = [(2 * x - 1) * tau for x in xs]
            self.qy = [(2 * y - 1) * tau for y in ys]
        self.colx = [vscale(self.bh, ball(q)) for q in self.qx]
        self.rowy = [vscale(self.bu, ball(q)) for q in self.qy]
        self.exact_only = exact_only
        self._xray_cache = {}

    def ball_ray(self, i, j):
        if self.kind == "ortho":
            O = vadd(vadd(self.bE, self.colx[i]), self.rowy[j])
            r = self.bd
        else:
            O = self.bE
            r = vadd(vadd(self.bd, self.colx[i]), self.rowy[j])
        if self.exact_only:
            O = tuple(Ball(x.v, num.INF) for x in O)
            r = tuple(Ball(x.v, num.INF) for x in r)
        return Ray(O, r, self.tmin)

    def exact_ray(self, i, j):
        key = (i, j)
        ray = self._xray_cache.get(key)
        if ray is None:
            h = vscale(self.xh, self.qx[i])
            u = vscale(self.xu, self.qy[j])
            if self.kind == "ortho":
                ray = Ray(vadd(vadd(self.xE, h), u), self.xd, self.tmin)
            else:
                ray = Ray(self.xE, vadd(vadd(self.xd, h), u), self.tmin)
            if len(self._xray_cache) > 64:
                self._xray_cache.clear()
            self._xray_cache[key] = ray
        return ray

    def length2(self, i, j):
        """|r|^2, rational."""
        if self.kind == "ortho":
            return Fraction(1)
        return 1 + self.qx[i] ** 2 + self.qy[j] ** 2


# ---------------------------------------------------------------------------
# Primitives: a Ball test (MISS, UNSURE or (t, data)) and an exact one
# (None or (p, q, data) with t = p/q); normals in the course's orientation.
# ---------------------------------------------------------------------------


class SpherePrim:
    bounded = False

    def __init__(self, w):
        self.order, self.material = w.order, w.material
        self.A = w.A
        self.rho2 = w.radius ** 2
        if w.A is None:
            self.shift = tuple(-x for x in w.center)       # f = O - c
        else:
            self.shift = rr.sub(w.b, w.center)              # f = A O + b - c
        self.bA = None if w.A is None else bmat(w.A)
        self.bshift = bvec(self.shift)
        self.brho2 = ball(self.rho2)

    def _setup(self, ray, A, shift, rho2):
        if A is None:
            f, e = vadd(ray.O, shift), ray.r
        else:
            f, e = vadd(mat_apply(A, ray.O), shift), mat_apply(A, ray.r)
        qa, qb, qc = dot(e, e), dot(f, e), dot(f, f) - rho2
        return f, e, qa, qb, qb * qb - qa * qc

    def ball_hit(self, ray):
        f, e, qa, qb, disc = self._setup(ray, self.bA, self.bshift, self.brho2)
        s = disc.sign()
        if s is None:
            return UNSURE
        if s < 0:
            return MISS
        root = disc.sqrt() if s > 0 else Ball(0.0, 0.0)
        p = -qb - root
        if ray.tmin is not None:
            sp = p.sign()
            if sp is None:
                return UNSURE
            if sp < 0:
                p = root - qb
                sp = p.sign()
                if sp is None:
                    return UNSURE
                if sp < 0:
                    return MISS
        return p.div(qa), (f, e, p, qa)

    def exact_hit(self, chain, ray):
        f, e, qa, qb, disc = self._setup(ray, self.A, self.shift, self.rho2)
        if disc.sign() < 0:
            return None
        root = chain.sqrt(disc)
        p = -qb - root
        if ray.tmin is not None and p.sign() < 0:
            p = root - qb
            if p.sign() < 0:
                return None
        return p, qa, (f, e)

    def _normal(self, f, e, p, qa, A):
        n = vadd(vscale(f, qa), vscale(e, p))   # qa (P - c), qa > 0
        return n if A is None else mat_apply_t(A, n)

    def ball_normal(self, ray, data):
        f, e, p, qa = data
        return self._normal(f, e, p, qa, self.bA)

    def exact_normal(self, ray, p, q, data):
        f, e = data
        return self._normal(f, e, p, q, self.A)


class PlanePrim:
    bounded = False

    def __init__(self, w):
        self.order, self.material = w.order, w.material
        self.N, self.nn, self.offset, self.bn = w.N, w.nn, w.offset, w.bn
        self.bN = bvec(w.N)
        self.boff = ball(w.offset) * ball(w.nn).sqrt() - ball(w.bn)

    def ball_hit(self, ray):
        q = dot(ray.r, self.bN)
        sq = q.sign()
        if sq is None:
            return UNSURE
        if sq == 0:
            return MISS
        p = self.boff - dot(ray.O, self.bN)
        if ray.tmin is not None:
            sp = p.sign()
            if sp is None:
                return UNSURE
            if sp * sq < 0:
                return MISS
        return p.div(q), None

    def exact_hit(self, chain, ray):
        q = dot(ray.r, self.N)
        sq = q.sign()
        if sq == 0:
            return None
        off = chain.sqrt(self.nn) * self.offset - self.bn
        p = off - dot(ray.O, self.N)
        if ray.tmin is not None and p.sign() * sq < 0:
            return None
        return p, q, None

    def ball_normal(self, ray, data):
        return self.bN

    def exact_normal(self, ray, p, q, data):
        return exvec(self.N)


class TrianglePrim:
    bounded = True

    def __init__(self, w):
        self.order, self.material = w.order, w.material
        W = w.W
        self.W = W
        self.n = rr.cross(rr.sub(W[1], W[0]), rr.sub(W[2], W[0]))
        self.c = rr.dot(W[0], self.n)
        self.edges = []
        for a, b in ((0, 1), (1, 2), (2, 0)):
            self.edges.append((rr.sub(W[b], W[a]), rr.cross(W[a], W[b])))
        self.N = tuple(w.orient * x for x in self.n)
        self.bn, self.bc, self.bN = bvec(self.n), ball(self.c), bvec(self.N)
        self.bedges = [(bvec(e), bvec(m)) for e, m in self.edges]
        fl = [[float(x) for x in v] for v in W]
        self.lo = [min(v[k] for v in fl) for k in range(3)]
        self.hi = [max(v[k] for v in fl) for k in range(3)]

    def ball_hit(self, ray):
        r = ray.r
        q = dot(r, self.bn)
        sq = q.sign()
        if sq is None:
            return UNSURE
        if sq == 0:
            return MISS
        mr = ray.moment()
        unsure = False
        for e, m in self.bedges:
            s = (dot(r, m) + dot(e, mr)).sign()
            if s is None:
                unsure = True
            elif s * sq < 0:
                return MISS
        if unsure:
            return UNSURE
        p = self.bc - dot(ray.O, self.bn)
        if ray.tmin is not None:
            sp = p.sign()
            if sp is None:
                return UNSURE
            if sp * sq < 0:
                return MISS
        return p.div(q), None

    def exact_hit(self, chain, ray):
        r = ray.r
        q = dot(r, self.n)
        sq = q.sign()
        if sq == 0:
            return None
        mr = ray.moment()
        for e, m in self.edges:
            if (dot(r, m) + dot(e, mr)).sign() * sq < 0:
                return None
        p = dot(ray.O, self.n) * -1 + self.c
        if ray.tmin is not None and p.sign() * sq < 0:
            return None
        return p, q, None

    def ball_normal(self, ray, data):
        return self.bN

    def exact_normal(self, ray, p, q, data):
        return exvec(self.N)


# ---------------------------------------------------------------------------
# Bounding volume hierarchy over the triangles (a conservative culling step only)
# ---------------------------------------------------------------------------


class BVH:
    LEAF = 4

    def __init__(self, prims, pad):
        self.pad = pad
        self.nodes = []  # (lo, hi, left, right, prims)
        self.root = self._build(list(prims)) if prims else None

    def _build(self, prims):
        lo = [min(p.lo[k] for p in prims) - self.pad for k in range(3)]
        hi = [max(p.hi[k] for p in prims) + self.pad for k in range(3)]
        index = len(self.nodes)
        self.nodes.append(None)
        if len(prims) <= self.LEAF:
            self.nodes[index] = (lo, hi, -1, -1, prims)
            return index
        cen = [[(p.lo[k] + p.hi[k]) for k in range(3)] for p in prims]
        ext = [max(c[k] for c in cen) - min(c[k] for c in cen) for k in range(3)]
        axis = ext.index(max(ext))
        order = sorted(range(len(prims)), key=lambda n: cen[n][axis])
        half = len(prims) // 2
        left = self._build([prims[n] for n in order[:half]])
        right = self._build([prims[n] for n in order[half:]])
        self.nodes[index] = (lo, hi, left, right, None)
        return index

    @staticmethod
    def slab(node, O, r, inv):
        lo, hi = node[0], node[1]
        t0, t1 = -math.inf, math.inf
        for k in range(3):
            if r[k] == 0:
                if O[k] < lo[k] or O[k] > hi[k]:
                    return None
                continue
            a = (lo[k] - O[k]) * inv[k]
            b = (hi[k] - O[k]) * inv[k]
            if a > b:
                a, b = b, a
            if a > t0:
                t0 = a
            if b < t1:
                t1 = b
            if t0 > t1:
                return None
        return t0, t1


# ---------------------------------------------------------------------------
# Renderer
# ---------------------------------------------------------------------------


class Renderer:
    def __init__(self, scene, width, height, depth_range=None, shade_back=False,
                 exact_only=False, specular_fix=False):
        self.scene = scene
        self.width, self.height = width, height
        self.shade_back = shade_back
        self.exact_only = exact_only
        self.camera = Camera(scene, width, height, exact_only)
        self.prims = []
        for w in ref2_scene.flatten(scene):
            cls = {"sphere": SpherePrim, "plane": PlanePrim, "triangle": TrianglePrim,
                   "cylinder": ref2_capped.CappedPrim, "cone": ref2_capped.CappedPrim}[w.kind]
            self.prims.append(cls(w))
        self.unbounded = [p for p in self.prims if not p.bounded]
        tris = [p for p in self.prims if p.bounded]
        scale = 1.0 + max([abs(float(x)) for x in scene.camera[1]]
                          + [abs(x) for p in tris for x in p.lo + p.hi] + [0.0])
        if scene.camera[0] == "ortho":
            scale += float(scene.camera[4])
        self.bvh = BVH(tris, 1e-9 * scale)
        self.materials = scene.materials
        self.lights = scene.lights
        # light vectors towards the light, l = -direction (not normalised), |l|^2 rational
        self.lvec = [tuple(-x for x in L.direction) for L in self.lights]
        self.bl = [bvec(v) for v in self.lvec]
        self.bln = [ball(rr.dot(v, v)).sqrt() for v in self.lvec]
        self.depth_range = depth_range
        if depth_range is not None:
            dmin, dmax = depth_range
            self.K = Fraction(255) / (dmax - dmin)
            self.dmax = dmax
            self.bK, self.bdmax = ball(self.K), ball(dmax)
        self.bg_bytes = tuple(clamp_floor_q(c) for c in scene.background)
        self.shader = ref2_shading.Shader(self, shade_back, specular_fix)
        self.stats = {"hit": 0, "nearest": 0, "facing": 0, "colour": 0, "depth": 0,
                      "normal": 0}

    # -- intersection ---------------------------------------------------------

    def candidates(self, ray, best_hi):
        for p in self.unbounded:
            yield p
        bvh = self.bvh
        if bvh.root is None:
            return
        O = [x.v for x in ray.O]
        r = [x.v for x in ray.r]
        inv = [1.0 / x if x != 0 else 0.0 for x in r]
        nodes = bvh.nodes
        stack = [bvh.root]
        tmin = ray.tmin
        while stack:
            node = nodes[stack.pop()]
            span = BVH.slab(node, O, r, inv)
            if span is None:
                continue
            t0, t1 = span
            if tmin is not None and t1 < -1e-12 * (abs(t1) + 1):
                continue
            bh = best_hi()
            if t0 > bh + 1e-12 * (abs(bh) + abs(t0)):
                continue
            if node[4] is not None:
                for p in node[4]:
                    yield p
            else:
                stack.append(node[3])
                stack.append(node[2])

    def nearest(self, i, j, ray):
        best = None   # [prim, t Ball, data]
        cam = self.camera

        def best_hi():
            if best is None:
                return math.inf
            return best[1].v + best[1].e

        for prim in self.candidates(ray, best_hi):
            res = prim.ball_hit(ray)
            if res is MISS:
                continue
            if res is UNSURE:
                self.stats["hit"] += 1
                ex = prim.exact_hit(Chain(cam.K0), cam.exact_ray(i, j))
                if ex is None:
                    continue
                t, data = ex[0].ball().div(ex[1].ball()), None
            else:
                t, data = res
            if best is None:
                best = [prim, t, data]
                continue
            d = None if self.exact_only else (t - best[1]).sign()
            if d is None:
                self.stats["nearest"] += 1
                chain = Chain(cam.K0)
                xr = cam.exact_ray(i, j)
                p1, q1, _ = prim.exact_hit(chain, xr)
                p2, q2, _ = best[0].exact_hit(chain, xr)
                d = (p1 * q2 - p2 * q1).sign() * q1.sign() * q2.sign()
            if d < 0 or (d == 0 and prim.order < best[0].order):
                best = [prim, t, data]
        return best

    # -- exact state of a pixel's hit (built on demand, shared by its decisions) ----

    class ExactHit:
        def __init__(self, renderer, i, j, prim):
            cam = renderer.camera
            self.chain = Chain(cam.K0)
            self.ray = cam.exact_ray(i, j)
            self.p, self.q, data = prim.exact_hit(self.chain, self.ray)
            self.N = prim.exact_normal(self.ray, self.p, self.q, data)
            self._sn = None

        def norm(self):
            if self._sn is None:
                self._sn = self.chain.sqrt(dot(self.N, self.N))
            return self._sn

    # -- bytes ------------------------------------------------------------------

    def byte(self, value, test, kind):
        """clamp(floor(value)) for a Ball `value`; test(m) tells exactly whether the
        true value is >= m (1 <= m <= 255) when the Ball cannot."""
        lo, hi = value.bounds()
        blo, bhi = clamp_floor(lo), clamp_floor(hi)
        if self.exact_only or lo != lo or hi != hi:  # NaN: nothing known
            blo, bhi = 0, 255
        if blo == bhi:
            return blo
        self.stats[kind] += 1
        while blo < bhi:
            mid = (blo + bhi + 1) // 2
            if test(mid):
                blo = mid
            else:
                bhi = mid - 1
        return blo

    def pixel(self, i, j):
        """(colour (r, g, b), depth byte, normal (x, y, z)) of pixel (i, j)."""
        ray = self.camera.ball_ray(i, j)
        best = self.nearest(i, j, ray)
        if best is None:
            return self.bg_bytes, 0, (0, 0, 0)
        prim, t, data = best
        state = []

        def exact():
            if not state:
                state.append(Renderer.ExactHit(self, i, j, prim))
            return state[0]

        N = (UNKNOWN,) * 3 if data is None and prim.__class__ in (SpherePrim,
                                                                  ref2_capped.CappedPrim) \
            else prim.ball_normal(ray, data)
        if self.exact_only:
            N = tuple(Ball(x.v, num.INF) for x in N)
        facing = dot(ray.r, N).sign()
        if facing is None:
            self.stats["facing"] += 1
            x = exact()
            facing = dot(x.ray.r, x.N).sign()
        back = facing > 0
        nn = dot(N, N)
        sn = nn.sqrt()

        # colour (Phong and fog: ref2_shading)
        colour = self.shader.colour(prim, back, N, sn, ray, t, exact,
                                    self.camera.length2(i, j))

        # depth
        depth = 0
        if self.depth_range is not None:
            rr2 = self.camera.length2(i, j)
            value = self.bK * (self.bdmax - t * ball(rr2).sqrt())

            def dtest(m):
                x = exact()
                R = x.chain.sqrt(rr2)
                s = x.q * (self.K * self.dmax - m) - x.p * R * self.K
                return s.sign() * x.q.sign() >= 0

            depth = self.byte(value, dtest, "depth")

        # normal
        normal = []
        for c in range(3):
            a = N[c]
            value = Ball(abs(a.v), a.e).div(sn).scale(255.0)

            def ntest(m, c=c):
                x = exact()
                s = x.N[c] * x.N[c] * (255 * 255) - dot(x.N, x.N) * (m * m)
                return s.sign() >= 0

            normal.append(self.byte(value, ntest, "normal"))
        return colour, depth, tuple(normal)

    def render(self):
        """Colour, depth and normal images as rows from the TOP of B,G,R bytearrays."""
        rows = ([], [], [])
        for j in range(self.height - 1, -1, -1):
            crow, drow, nrow = bytearray(), bytearray(), bytearray()
            for i in range(self.width):
                (r, g, b), d, (nx, ny, nz) = self.pixel(i, j)
                crow += bytes((b, g, r))
                drow += bytes((d, d, d))
                nrow += bytes((nz, ny, nx))
            rows[0].append(crow)
            rows[1].append(drow)
            rows[2].append(nrow)
        return rows


def clamp_floor_q(q):
    return rr.floor_byte(q)


# ---------------------------------------------------------------------------
# Command line
# ---------------------------------------------------------------------------

USAGE = ("usage: reference_renderer2.py -input scene.txt -size W H [-output out.tga]\n"
         "         [-depth dmin dmax depth.tga] [-normals normals.tga] [-shade_back]\n"
         "         [-specular_fix] [-exact] [-stats]\n"
         "  -exact  decide everything in exact arithmetic (slow; checks the fast path)\n"
         "  -gui, -tessellation a b, -gouraud: accepted (the course's preview), no effect\n"
         "  -stats  report how many decisions needed exact arithmetic")


def parse_args(argv):
    opts = {"input": None, "size": None, "output": None, "depth": None, "normals": None,
            "shade_back": False, "specular_fix": False, "exact": False, "stats": False}
    arity = {"-input": 1, "-size": 2, "-output": 1, "-depth": 3, "-normals": 1,
             "-shade_back": 0, "-specular_fix": 0, "-exact": 0, "-stats": 0,
             # the course's OpenGL preview (assignment 3): accepted, no effect on the image
             "-gui": 0, "-tessellation": 2, "-gouraud": 0}
    i = 0
    while i < len(argv):
        name = argv[i]
        if name in ("-h", "-help", "--help"):
            print(USAGE)
            sys.exit(0)
        if name not in arity:
            raise rr.UsageError("unknown option '%s'" % name)
        n = arity[name]
        args = argv[i + 1:i + 1 + n]
        if len(args) < n:
            raise rr.UsageError("option '%s' needs %d argument%s"
                                % (name, n, "s" if n > 1 else ""))
        i += 1 + n
        if name == "-size":
            dims = []
            for a in args:
                if not rr._INTEGER_RE.match(a) or not 1 <= int(a) <= 65535:
                    raise rr.UsageError("image size must be an integer in 1..65535, got '%s'"
                                        % a)
                dims.append(int(a))
            opts["size"] = tuple(dims)
        elif name == "-depth":
            try:
                dmin, dmax = rr.parse_decimal(args[0]), rr.parse_decimal(args[1])
            except ValueError:
                raise rr.UsageError("depth range out of range")
            if dmin is None or dmax is None:
                raise rr.UsageError("depth range must be two decimal numbers, got '%s' '%s'"
                                    % (args[0], args[1]))
            if dmin == dmax:
                raise rr.UsageError("depth range is empty (dmin == dmax)")
            opts["depth"] = (dmin, dmax, args[2])
        elif name in ("-gui", "-tessellation", "-gouraud"):
            continue
        elif n == 0:
            opts[name[1:]] = True
        else:
            opts[name[1:]] = args[0]
    if opts["input"] is None:
        raise rr.UsageError("missing -input")
    if opts["size"] is None:
        raise rr.UsageError("missing -size")
    return opts


def main(argv):
    try:
        opts = parse_args(argv)
    except rr.UsageError as e:
        sys.stderr.write("%s: %s\n%s\n" % (PROGRAM, e, USAGE))
        return 2
    try:
        scene = ref2_scene.load_scene(opts["input"])
        width, height = opts["size"]
        depth_range = opts["depth"][:2] if opts["depth"] else None
        renderer = Renderer(scene, width, height, depth_range, opts["shade_back"],
                            opts["exact"], opts["specular_fix"])
        colour, depth, normals = renderer.render()
        if opts["output"]:
            rr.write_tga(opts["output"], width, height, colour)
        if opts["depth"]:
            rr.write_tga(opts["depth"][2], width, height, depth)
        if opts["normals"]:
            rr.write_tga(opts["normals"], width, height, normals)
        if opts["stats"]:
            sys.stderr.write("%s: exact decisions: %s\n" % (PROGRAM, ", ".join(
                "%s %d" % kv for kv in renderer.stats.items())))
    except InputError as e:
        sys.stderr.write("%s: %s\n" % (PROGRAM, e))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
