"""Colour bytes of reference_renderer2.py: Blinn-Phong shading and linear fog, decided exactly.

The rules (../shared/conformance/COURSE.md section 6, and the README's "Assignment 3 and
the extra credit"):

  c = ambient kd + sum_i light_i (kd max(N.L_i, 0) + ks spec_i)     per channel
  spec_i = (N.H_i)^exponent with H_i = normalize(L_i + V), V = -r/|r|, when N.L_i > 0 and
           N.H_i > 0, else 0; -specular_fix multiplies it by N.L_i.

with N the unit normal (flipped on a back face under -shade_back), L_i = -direction_i
normalised.  No lights: c = kd (ambient 1).  A back face without -shade_back is black
(c = 0).  Fog { color g near far }: z = t (the distance from the image plane: t along the
unnormalised ray r, because r.d = 1 for both cameras: orthographic r = d, perspective
r = d + x h + y u; so t |r| cos(r, d) = t), f = clamp((z - near)/(far - near), 0, 1) and
c becomes (1 - f) c + f g, the background untouched.  The byte is clamp(floor(255 c)).

How each byte is decided:

1. Balls (ref2_numbers): every quantity as a double with a rigorous error bound.  The power
   x^e of a Ball x in [lo, hi] (x > 0) is enclosed by the corners lo^e, hi^e computed with
   libm's pow at the two doubles around e, widened by 2^-48 relative (glibc's pow is
   accurate to within one unit in the last place, 2^-52 relative).  If the byte is settled,
   done.
2. Otherwise the byte is bisected with the exact test "c >= m/255", on the pixel's exact hit
   (its tower, ref2_numbers.Chain).  The signs of N.L_i, N.H_i and of the fog's clamps are
   exact signs in the tower.  The colour is a sum of terms, each a rational coefficient times
   quotients of tower elements (N.L = (N.l)/(|N| |l|), ...) and powers (N.H)^e:
   * without a power (no highlight) the sign of c - m/255 is taken in the tower;
   * with powers, the sum is first enclosed in a decimal interval (directed rounding for
     +, -, x, /; square root, ln and exp correctly rounded by Python's decimal and widened
     by two units of the last digit) at 40, 80 and 160 significant digits, which settles it
     unless c is within about 10^-150 of m/255;
   * then an integer exponent, or a dyadic one (denominator 2, 4 or 8), keeps every power
     in the tower: x^(p/2^k) is the p-th power of k nested square roots of numerator and
     denominator, and the sign is exact (slow for large p: the tower is deep);
   * any other exponent (a decimal such as 7.3 = 73/10) makes the power a root the tower
     cannot hold: the interval goes on at 320, 640 and 1280 digits.  N.H = 1 exactly (a
     highlight's centre) is recognised in the tower (the power is 1 then).  Only a colour
     exactly on a byte boundary through a non-dyadic power would exhaust the precision;
     that raises an error, never a guess.
"""

import decimal
import math
from fractions import Fraction

from ref2_numbers import Ball, Ex, INF, UNKNOWN, ball

POW_SLACK = 2.0 ** -48
PRECISIONS = (40, 80, 160, 320, 640, 1280)
TOWER_AFTER = 160    # a sum with powers goes to the tower (if it can) after this many digits
ZERO_BALL = Ball(0.0, 0.0)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _from_bounds(lo, hi):
    """A Ball enclosing [lo, hi] (doubles)."""
    if lo == hi:
        return Ball(lo, 0.0)
    m = (lo + hi) / 2
    return Ball(m, max(m - lo, hi - m) * (1 + 1e-14) + 1e-300)


def with_zero(b):
    """A Ball enclosing [0, max(b)]: a term that is b or 0 (an undecided clamp)."""
    _, hi = b.bounds()
    return _from_bounds(0.0, max(hi, 0.0)) if hi == hi else UNKNOWN


def ball_pow(x, e):
    """A Ball enclosing x^e for the true x > 0 inside the Ball x (0 <= e, e a Fraction)."""
    if e == 0:
        return Ball(1.0, 0.0)
    lo, hi = x.bounds()
    lo = max(lo, 0.0)
    if not hi < INF or hi != hi:
        return UNKNOWN
    ef = float(e)
    elo, ehi = (ef, ef) if Fraction(ef) == e else \
        (math.nextafter(ef, -INF), math.nextafter(ef, INF))
    try:
        corners = [(xx ** ee if xx > 0 else 0.0) for xx in (lo, hi) for ee in (elo, ehi)]
    except OverflowError:
        return UNKNOWN
    return _from_bounds(min(corners) * (1 - POW_SLACK), max(corners) * (1 + POW_SLACK))


# ---------------------------------------------------------------------------
# Decimal intervals (the non-dyadic exponents' precision ladder)
# ---------------------------------------------------------------------------


class Prec:
    def __init__(self, digits):
        self.down = decimal.Context(prec=digits, rounding=decimal.ROUND_FLOOR)
        self.up = decimal.Context(prec=digits, rounding=decimal.ROUND_CEILING)
        self.near = decimal.Context(prec=digits, rounding=decimal.ROUND_HALF_EVEN)

    def widen(self, lo, hi):
        for _ in range(2):
            lo, hi = lo.next_minus(self.near), hi.next_plus(self.near)
        return lo, hi


class DI:
    """The closed decimal interval [lo, hi]."""

    __slots__ = ("lo", "hi")

    def __init__(self, lo, hi):
        self.lo, self.hi = lo, hi


def di_rational(P, q):
    q = Fraction(q)
    n, d = decimal.Decimal(q.numerator), decimal.Decimal(q.denominator)
    return DI(P.down.divide(n, d), P.up.divide(n, d))


def di_add(P, a, b):
    return DI(P.down.add(a.lo, b.lo), P.up.add(a.hi, b.hi))


def di_mul(P, a, b):
    xs = [(x, y) for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
    return DI(min(P.down.multiply(x, y) for x, y in xs), max(P.up.multiply(x, y) for x, y in xs))


def di_div(P, a, b):
    if not (b.lo > 0 or b.hi < 0):
        raise ArithmeticError("interval division by an interval containing 0")
    xs = [(x, y) for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
    return DI(min(P.down.divide(x, y) for x, y in xs), max(P.up.divide(x, y) for x, y in xs))


def di_sqrt(P, a):
    lo = max(a.lo, decimal.Decimal(0))
    rlo, rhi = P.widen(P.near.sqrt(lo), P.near.sqrt(max(a.hi, lo)))
    return DI(max(rlo, decimal.Decimal(0)), rhi)


def di_pow(P, x, e):
    """x^e for an interval x > 0 and e >= 0: exp(e ln x), both monotone."""
    if not x.lo > 0:
        raise ArithmeticError("power of an interval not known to be positive")
    llo, lhi = P.widen(P.near.ln(x.lo), P.near.ln(x.hi))
    y = di_mul(P, DI(llo, lhi), di_rational(P, e))
    elo, ehi = P.widen(P.near.exp(y.lo), P.near.exp(y.hi))
    return DI(max(elo, decimal.Decimal(0)), ehi)


def di_of(P, ex, roots):
    """The interval of the tower element ex (roots: per-Field cache of root intervals)."""
    return _di_of(P, ex.F, ex.x, roots)


def _di_of(P, F, x, roots):
    if x is None:
        return DI(decimal.Decimal(0), decimal.Decimal(0))
    if F.parent is None:
        return di_rational(P, x)
    a = _di_of(P, F.parent, x[0], roots)
    if x[1] is None:
        return a
    root = roots.get(id(F))
    if root is None:
        root = di_sqrt(P, _di_of(P, F.parent, F.radicand, roots))
        roots[id(F)] = root
    return di_add(P, a, di_mul(P, _di_of(P, F.parent, x[1], roots), root))


# ---------------------------------------------------------------------------
# Exact colour of one pixel's hit
# ---------------------------------------------------------------------------
#
# A channel's colour is a list of terms (coef, factors): coef a Fraction, each factor
# ("q", n, d) the quotient n/d of tower elements with d > 0, or ("pow", n, d, e): (n/d)^e
# with n, d > 0.


def tower_exponent(e):
    """True when x^e stays in the tower: e an integer or a dyadic with denominator <= 8."""
    return e.denominator in (1, 2, 4, 8)


class ExactColour:
    def __init__(self, chain, terms):
        self.chain = chain
        self.terms = terms
        self.powers = any(f[0] == "pow" for _, fs in terms for f in fs)
        self.interval = any(f[0] == "pow" and not tower_exponent(f[3])
                            for _, fs in terms for f in fs)
        self._exact = None
        self._sums = {}

    def _power(self, n, d, e):
        for _ in range(int(math.log2(e.denominator))):
            n, d = self.chain.sqrt(n), self.chain.sqrt(d)
        p = e.numerator

        def ipow(x, k):
            result = Ex.rational(1)
            while k:
                if k & 1:
                    result = result * x
                k >>= 1
                if k:
                    x = x * x
            return result

        return ipow(n, p), ipow(d, p)

    def _tower_at_least(self, m):
        N, D = self._exact_sum()
        return (N - D * m).sign() >= 0

    def _exact_sum(self):
        """(N, D) with the colour N/D, D > 0, in the tower."""
        if self._exact is None:
            total_n, total_d = Ex.rational(0), Ex.rational(1)
            for coef, factors in self.terms:
                n, d = Ex.rational(coef), Ex.rational(1)
                for f in factors:
                    fn, fd = self._power(f[1], f[2], f[3]) if f[0] == "pow" else (f[1], f[2])
                    n, d = n * fn, d * fd
                total_n, total_d = total_n * d + n * total_d, total_d * d
            self._exact = (total_n, total_d)
        return self._exact

    def _interval_sum(self, digits):
        if digits not in self._sums:
            P = Prec(digits)
            roots = {}
            total = di_rational(P, 0)
            for coef, factors in self.terms:
                v = di_rational(P, coef)
                for f in factors:
                    x = di_div(P, di_of(P, f[1], roots), di_of(P, f[2], roots))
                    if f[0] == "pow":
                        x = di_pow(P, x, f[3])
                    v = di_mul(P, v, x)
                total = di_add(P, total, v)
            self._sums[digits] = total
        return self._sums[digits]

    def at_least(self, m):
        """Whether the colour is >= m (a Fraction), exactly."""
        if not self.powers:
            return self._tower_at_least(m)
        for digits in PRECISIONS:
            if digits > TOWER_AFTER and not self.interval:
                return self._tower_at_least(m)
            s = self._interval_sum(digits)
            mm = di_rational(Prec(digits), m)
            if s.lo >= mm.hi:
                return True
            if s.hi < mm.lo:
                return False
        raise ArithmeticError("a colour byte through a non-dyadic exponent lies exactly "
                              "on an integer (cannot decide at %d digits)" % PRECISIONS[-1])


# ---------------------------------------------------------------------------
# The shader
# ---------------------------------------------------------------------------


class Shader:
    def __init__(self, renderer, shade_back, specular_fix):
        self.r = renderer
        self.scene = renderer.scene
        self.shade_back, self.specular_fix = shade_back, specular_fix
        self.lights = renderer.lights
        self.lvec, self.bl, self.bln = renderer.lvec, renderer.bl, renderer.bln
        self.fog = self.scene.fog

    def colour(self, prim, back, N, sn, ray, t, exact, rr2):
        """The colour bytes (r, g, b) of a hit; exact() gives the pixel's ExactHit."""
        k = self.r.materials[prim.material]
        ks, e = self.scene.specular[prim.material]
        black = back and not self.shade_back
        flip = -1 if back else 1
        if black:
            values = [ZERO_BALL] * 3
        elif not self.lights:
            values = [ball(255 * x) for x in k]
        else:
            values = self._ball_phong(N, sn, ray, flip, k, ks, e, rr2)
        if self.fog is not None:
            values = self._ball_fog(values, t)
        state = []

        def exact_colour(c):
            if not state:
                state.append(self._exact_colours(exact(), black, flip, k, ks, e, rr2))
            return state[0][c]

        out = []
        for c in range(3):
            if self.fog is None and (black or (k[c] == 0 and (ks[c] == 0 or not self.lights))):
                out.append(0)
                continue
            out.append(self.r.byte(values[c], lambda m, c=c: exact_colour(c).at_least(
                Fraction(m, 255)), "colour"))
        return tuple(out)

    # -- Balls ----------------------------------------------------------------------

    def _ball_phong(self, N, sn, ray, flip, k, ks, e, rr2):
        amb = self.scene.ambient
        acc = [ball(255 * k[c] * amb[c]) for c in range(3)]
        specular = any(x != 0 for x in ks)
        V = None
        for n, light in enumerate(self.lights):
            d = _dot(N, self.bl[n]).scale(flip)
            s = d.sign()
            if s is not None and s <= 0:
                continue
            D = d.div(sn * self.bln[n])
            if s is None:
                D = with_zero(D)
            S = None
            if specular:
                if V is None:
                    rn = ball(rr2).sqrt()
                    V = tuple((-x).div(rn) for x in ray.r)
                L = tuple(x.div(self.bln[n]) for x in self.bl[n])
                LV = tuple(a + b for a, b in zip(L, V))
                nh = _dot(N, LV).scale(flip).div(sn * _dot(LV, LV).sqrt())
                snh = nh.sign()
                if snh is None or snh > 0:
                    S = ball_pow(nh, e) if snh else with_zero(ball_pow(with_zero(nh), e))
                    if self.specular_fix:
                        S = S * D
                    if s is None:
                        S = with_zero(S)
            for c in range(3):
                w = light.colour[c]
                if w * k[c] != 0:
                    acc[c] = acc[c] + ball(255 * w * k[c]) * D
                if S is not None and w * ks[c] != 0:
                    acc[c] = acc[c] + ball(255 * w * ks[c]) * S
        return acc

    def _ball_fog(self, values, t):
        g, near, far = self.fog
        F = (t - ball(near)).div(ball(far - near))
        lo, hi = F.bounds()
        if lo != lo or hi != hi:
            lo, hi = 0.0, 1.0
        f = _from_bounds(min(max(lo, 0.0), 1.0), min(max(hi, 0.0), 1.0))
        return [v + f * (ball(255 * g[c]) - v) for c, v in enumerate(values)]

    # -- exact ------------------------------------------------------------------------

    def _exact_colours(self, x, black, flip, k, ks, e, rr2):
        chain, N = x.chain, x.N
        terms = [[], [], []]
        if black:
            pass
        elif not self.lights:
            terms = [[(k[c], [])] for c in range(3)]
        else:
            amb = self.scene.ambient
            terms = [[(k[c] * amb[c], [])] for c in range(3)]
            specular = any(v != 0 for v in ks)
            V = None
            for n, light in enumerate(self.lights):
                l = self.lvec[n]
                nl = _dot(N, l) * flip
                if nl.sign() <= 0:
                    continue
                ll = sum(v * v for v in l)
                rl = chain.sqrt(ll)
                D = ("q", nl * rl * (1 / ll), x.norm())        # N.l / (|N| |l|)
                S = None
                if specular:
                    if V is None:
                        rn = chain.sqrt(rr2)
                        V = tuple(v * rn * (-1 / rr2) for v in x.ray.r)
                    L = tuple(rl * (v / ll) for v in l)
                    LV = tuple(a + b for a, b in zip(L, V))
                    nh = _dot(N, LV) * flip
                    if nh.sign() > 0:
                        den = x.norm() * chain.sqrt(_dot(LV, LV))
                        S = [] if e == 0 or (nh - den).sign() == 0 else [("pow", nh, den, e)]
                        if self.specular_fix:
                            S = S + [D]
                for c in range(3):
                    w = light.colour[c]
                    if w * k[c] != 0:
                        terms[c].append((w * k[c], [D]))
                    if S is not None and w * ks[c] != 0:
                        terms[c].append((w * ks[c], S))
        if self.fog is not None:
            terms = self._exact_fog(x, terms)
        return [ExactColour(chain, ts) for ts in terms]

    def _exact_fog(self, x, terms):
        g, near, far = self.fog
        p, q = (x.p, x.q) if x.q.sign() > 0 else (-x.p, -x.q)    # t = p/q, q > 0
        width = far - near
        ws = 1 if width > 0 else -1
        below = (p - q * near).sign() * ws                          # sign of F
        above = (p - q * far).sign() * ws                           # sign of F - 1
        if below <= 0:
            return terms
        if above >= 0:
            return [[(g[c], [])] for c in range(3)]
        den = q * abs(width)
        f = ("q", (p - q * near) * ws, den)
        one_minus_f = ("q", den - (p - q * near) * ws, den)
        return [[(coef, fs + [one_minus_f]) for coef, fs in terms[c]] + [(g[c], [f])]
                for c in range(3)]
