"""Closed cylinders and cones of the assignment-2 reference renderer (reference_renderer2.py).

A `Cylinder { base top radius }` or `Cone { base apex radius }` is a solid bounded by a
quadric side and flat cap discs perpendicular to its axis a = end - base (a cylinder has
two caps of its radius, a cone one at its base; it narrows to the apex).  Along the
object-space ray P(t) = w + t e (w = origin - base, e the direction, not normalised; t is
the world t), the axial coordinate s(t) = P(t).a runs from 0 at the base to a.a at the end.
With r the radius, aa = a.a and the dot products dd = e.e, da = e.a, wd = w.e, wa = w.a,
ww = w.w:

  cylinder side: aa |P|^2 - (P.a)^2 - r^2 aa = 0               (distance r from the axis)
  cone side:     aa (aa |P|^2 - (P.a)^2) - r^2 (aa - P.a)^2 = 0  (distance r (1 - s/aa))

each a quadratic A t^2 + 2 B t + C with
  cylinder: A = aa dd - da^2, B = aa wd - wa da, C = aa ww - wa^2 - r^2 aa;
  cone:     A = aa^2 dd - (aa + r^2) da^2, B = aa^2 wd - aa wa da + r^2 (aa - wa) da,
            C = aa^2 ww - aa wa^2 - r^2 (aa - wa)^2,
and a side hit is a root with 0 <= s <= aa (A = 0: the single root -C/(2B), none if B = 0
too).  A cap at s = s_k (0 or aa) of radius r is hit at t = (s_k - wa)/da when
|P|^2 aa - s_k^2 - r^2 aa <= 0; a ray perpendicular to the axis (da = 0) misses the caps,
as a ray parallel to a plane misses it.  Every set is closed: a ray through the rim hits.
The hit is the nearest candidate at t >= tmin, tried in the order: side roots
(-B - sqrt(B^2 - AC))/A, (-B + sqrt(B^2 - AC))/A, base cap, end cap.

Normals (object space, outward, not normalised; the world normal is A^T n): the side's
gradient (cylinder: aa P - (P.a) a, the radial direction; cone:
aa (aa P - (P.a) a) + r^2 (aa - P.a) a), the base cap -a, the end cap a; at a cone's apex,
where the gradient vanishes, a.  Where several candidates meet at exactly the nearest t (the
rim), the first of them in the order above whose world normal the ray sees (n.r <= 0) gives
the normal, else the first.

As for the other primitives, every decision is taken on Balls and, when a Ball cannot tell,
again exactly in the ray's tower: t = p/q with q > 0, p and q in the tower (the side's root
adds sqrt(B^2 - AC) to it).
"""

from fractions import Fraction

from ref2_numbers import Ball, Ex, UNKNOWN, ball

MISS, UNSURE = None, "unsure"
ZERO_BALL = Ball(0.0, 0.0)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def _apply(m, v):
    return tuple(m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] for i in range(3))


def _apply_t(m, v):
    return tuple(m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2] for i in range(3))


class CappedPrim:
    bounded = False

    def __init__(self, w):
        self.order, self.material = w.order, w.material
        self.cone = w.kind == "cone"
        self.A = w.A
        self.axis = tuple(e - b for e, b in zip(w.end, w.base))
        self.aa = _dot(self.axis, self.axis)
        self.r2 = w.radius ** 2
        base = w.base
        # w = A O + b - base (object space), or O - base
        self.shift = tuple(-x for x in base) if w.A is None else \
            tuple(bi - ci for bi, ci in zip(w.b, base))
        # caps: (s_k, s_k^2 + r_k^2 aa)
        caps = [(Fraction(0), self.r2 * self.aa)]
        if not self.cone:
            caps.append((self.aa, self.aa ** 2 + self.r2 * self.aa))
        self.caps = caps
        self.bA = None if w.A is None else [[ball(x) for x in row] for row in w.A]
        self.bshift = tuple(ball(x) for x in self.shift)
        self.baxis = tuple(ball(x) for x in self.axis)
        self.baa, self.br2 = ball(self.aa), ball(self.r2)
        self.bcaps = [(ball(s), ball(lim)) for s, lim in caps]

    # -- the side's quadratic, for Balls (constants Balls) and Ex (constants Fractions) --

    def _coefficients(self, dd, da, wd, wa, ww, aa, r2):
        if not self.cone:
            return aa * dd - da * da, aa * wd - wa * da, aa * ww - wa * wa - r2 * aa
        aa2 = aa * aa
        return (aa2 * dd - (aa + r2) * da * da,
                aa2 * wd - aa * wa * da + r2 * (aa - wa) * da,
                aa2 * ww - aa * wa * wa - r2 * (aa - wa) * (aa - wa))

    def _object_ray(self, ray, A, shift):
        if A is None:
            return _add(ray.O, shift), ray.r
        return _add(_apply(A, ray.O), shift), _apply(A, ray.r)

    # -- Ball test -----------------------------------------------------------------

    def ball_hit(self, ray):
        w, e = self._object_ray(ray, self.bA, self.bshift)
        a, aa = self.baxis, self.baa
        dd, da, wd, wa, ww = _dot(e, e), _dot(e, a), _dot(w, e), _dot(w, a), _dot(w, w)
        qa, qb, qc = self._coefficients(dd, da, wd, wa, ww, aa, self.br2)
        ts = [None, None, None, None]
        sa = qa.sign()
        if sa is None:
            return UNSURE
        roots = []
        if sa != 0:
            disc = qb * qb - qa * qc
            sd = disc.sign()
            if sd is None:
                return UNSURE
            if sd >= 0:
                root = disc.sqrt() if sd > 0 else ZERO_BALL
                roots = [(-qb - root).div(qa), (root - qb).div(qa)]
        else:
            sb = qb.sign()
            if sb is None:
                return UNSURE
            if sb != 0:
                roots = [(-qc).div(qb.scale(2.0))]
        for k, t in enumerate(roots):
            s = wa + t * da
            lo, hi = s.sign(), (aa - s).sign()
            if lo is None or hi is None:
                return UNSURE
            if lo >= 0 and hi >= 0:
                ts[k] = t
        sda = da.sign()
        if sda is None:
            return UNSURE
        if sda != 0:
            for k, (sk, lim) in enumerate(self.bcaps):
                t = (sk - wa).div(da)
                P = _add(w, _scale(e, t))
                sr = (_dot(P, P) * aa - lim).sign()
                if sr is None:
                    return UNSURE
                if sr <= 0:
                    ts[2 + k] = t
        best = None
        for k, t in enumerate(ts):
            if t is None:
                continue
            if ray.tmin is not None:
                st = t.sign()
                if st is None:
                    return UNSURE
                if st < 0:
                    continue
            if best is None:
                best = k
                continue
            d = (t - ts[best]).sign()
            if d is None or d == 0:
                return UNSURE      # too close to tell, or the rim: decided exactly
            if d < 0:
                best = k
        if best is None:
            return MISS
        t = ts[best]
        return t, ("ball", best, t, w, e)

    # -- exact test -----------------------------------------------------------------

    def exact_hit(self, chain, ray):
        """None or (p, q, data) with t = p/q, q > 0, the nearest hit at t >= tmin."""
        w, e = self._object_ray(ray, self.A, self.shift)
        a, aa = self.axis, self.aa
        dd, da, wd, wa, ww = _dot(e, e), _dot(e, a), _dot(w, e), _dot(w, a), _dot(w, w)
        qa, qb, qc = self._coefficients(dd, da, wd, wa, ww, aa, self.r2)
        cands = [None, None, None, None]

        def positive(p, q):
            return (p, q) if q.sign() > 0 else (-p, -q)

        roots = []
        sa = qa.sign()
        if sa != 0:
            disc = qb * qb - qa * qc
            if disc.sign() >= 0:
                root = chain.sqrt(disc)
                roots = [positive(-qb - root, qa), positive(root - qb, qa)]
        elif qb.sign() != 0:
            roots = [positive(-qc, qb * 2)]
        for k, (p, q) in enumerate(roots):
            sq = wa * q + p * da                      # s q
            if sq.sign() >= 0 and (q * aa - sq).sign() >= 0:
                cands[k] = (p, q)
        if da.sign() != 0:
            for k, (sk, lim) in enumerate(self.caps):
                p, q = positive(Ex.rational(sk) - wa, da)
                P = _add(_scale(w, q), _scale(e, p))  # q times the point
                if (_dot(P, P) * aa - q * q * lim).sign() <= 0:
                    cands[2 + k] = (p, q)
        best, tied = None, []
        for k, c in enumerate(cands):
            if c is None or (ray.tmin is not None and c[0].sign() < 0):
                continue
            if best is None:
                best, tied = c, [k]
                continue
            d = (c[0] * best[1] - best[0] * c[1]).sign()
            if d < 0:
                best, tied = c, [k]
            elif d == 0:
                tied.append(k)
        if best is None:
            return None
        return best[0], best[1], ("exact", tied, w, e)

    # -- normals ----------------------------------------------------------------------

    def _normal(self, k, P, q, axis, aa, r2, world):
        """Object-space normal of candidate k at q times the point P (q > 0), in world."""
        if k >= 2:
            n = tuple(-x for x in axis) if k == 2 else axis
        else:
            pa = _dot(P, axis)
            radial = _add(_scale(P, aa), _scale(axis, -pa))
            if not self.cone:
                n = radial
            else:
                n = _add(_scale(radial, aa), _scale(axis, r2 * (aa * q - pa)))
        return world(n)

    def _world(self, A):
        return (lambda n: n) if A is None else (lambda n: _apply_t(A, n))

    def ball_normal(self, ray, data):
        _, k, t, w, e = data
        P = _add(w, _scale(e, t))
        N = self._normal(k, P, Ball(1.0, 0.0), self.baxis, self.baa, self.br2,
                         self._world(self.bA))
        lo, _ = _dot(N, N).bounds()
        if not lo > 0:        # perhaps a cone's apex (no gradient): decide exactly
            return (UNKNOWN,) * 3
        return N

    def exact_normal(self, ray, p, q, data):
        _, tied, w, e = data
        P = _add(_scale(w, q), _scale(e, p))
        world = self._world(self.A)
        axis = tuple(Ex.rational(x) for x in self.axis)

        def normal(k):
            n = self._normal(k, P, q, axis, self.aa, self.r2, world)
            if all(x.sign() == 0 for x in n):     # a cone's apex
                n = world(axis)
            return n

        for k in tied:
            n = normal(k)
            if _dot(n, ray.r).sign() <= 0:
                return n
        return normal(tied[0])
