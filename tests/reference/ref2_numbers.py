"""Number types of the assignment-2 reference renderer (reference_renderer2.py).

Three kinds of numbers, each for one job:

* `Ball`: a double with a rigorous absolute error bound (midpoint-radius
  interval arithmetic).  Every decision is first taken on Balls; a decision
  whose Ball straddles the boundary (its sign is unknown) is re-taken exactly.
* `Ex`: an exact element of a tower of quadratic extensions of Q
  (Q(sqrt R1)(sqrt R2)...), with exact signs.  A `Chain` owns the tower one
  exact decision builds: `Chain.sqrt(x)` extends the tower by sqrt(x) (or
  finds sqrt(x) already in it), so every element of one decision lies in one
  chain of fields and sums and products only ever lift an element upwards.
  No division: the renderer keeps quotients as (numerator, denominator)
  pairs and decides their signs as products of signs.
* `correctly_rounded_*`: the transcendental constants the scene asks for
  (tangent, sine and cosine of angles in degrees), rounded once, correctly,
  to the nearest double, and returned as exact rationals.  Multiples of 90
  degrees are exact.
"""

import decimal
import math
from fractions import Fraction

# ---------------------------------------------------------------------------
# Ball: double with a rigorous error bound
# ---------------------------------------------------------------------------

EPS = 2.0 ** -52      # >= twice the unit roundoff: |fl(x) - x| <= EPS/2 |x| <= EPS |fl(x)|
INFL = 1.0 + 1e-14    # covers the rounding of the (few) operations computing a bound
TINY = 1e-300         # absolute slack for underflow to zero or into subnormals
INF = float("inf")


def _slack(v):
    """Rounding error bound of a result v (plus underflow slack for tiny ones)."""
    a = abs(v)
    return a * EPS if a > 1e-290 else a * EPS + TINY


class Ball:
    """The real numbers within `e` of the double `v` (e may be inf: unknown)."""

    __slots__ = ("v", "e")

    def __init__(self, v, e):
        self.v, self.e = v, e

    def __add__(a, b):
        v = a.v + b.v
        return Ball(v, (a.e + b.e + abs(v) * EPS) * INFL)

    def __sub__(a, b):
        v = a.v - b.v
        return Ball(v, (a.e + b.e + abs(v) * EPS) * INFL)

    def __neg__(a):
        return Ball(-a.v, a.e)

    def __mul__(a, b):
        v = a.v * b.v
        e = (abs(a.v) * b.e + abs(b.v) * a.e + a.e * b.e) * INFL
        if v != 0 or (a.v != 0 and b.v != 0):
            e += _slack(v) * INFL
        return Ball(v, e)

    def scale(a, f):
        """Times the exact double f."""
        v = a.v * f
        return Ball(v, a.e * abs(f) * INFL + _slack(v) * INFL)

    def div(a, b):
        """a / b, or the unknown Ball if b's Ball contains 0."""
        m = abs(b.v) - b.e
        if not m > 0:
            return UNKNOWN
        v = a.v / b.v
        return Ball(v, ((a.e + abs(v) * b.e) / (m * (1 - 1e-15)) + _slack(v)) * INFL)

    def sqrt(a):
        """Square root, for a Ball whose true value is known to be >= 0."""
        hi = a.v + a.e
        if not hi < INF:
            return UNKNOWN
        lo = a.v - a.e
        if lo > 0:
            v = math.sqrt(a.v)
            return Ball(v, (a.e / (math.sqrt(lo) * (1 - 1e-15) + v) + _slack(v)) * INFL)
        h = math.sqrt(max(hi, 0.0)) * 0.5
        return Ball(h, h * (1 + 1e-14) + TINY)

    def sign(a):
        """-1, 0 (only for an exact zero) or 1 when certain, None otherwise."""
        if a.v > a.e:
            return 1
        if a.v < -a.e:
            return -1
        if a.v == 0 and a.e == 0:
            return 0
        return None

    def bounds(a):
        return a.v - a.e * INFL - _slack(a.v), a.v + a.e * INFL + _slack(a.v)

    def __repr__(self):
        return "Ball(%r, %r)" % (self.v, self.e)


UNKNOWN = Ball(0.0, INF)


def ball(q):
    """The Ball of a rational (or int); exact for 0."""
    if q == 0:
        return Ball(0.0, 0.0)
    try:
        v = float(q)
    except OverflowError:
        return UNKNOWN
    if v == 0 and q != 0:
        return Ball(0.0, TINY)
    return Ball(v, _slack(v))


# ---------------------------------------------------------------------------
# Towers of quadratic extensions
# ---------------------------------------------------------------------------
#
# An element of a field of depth 0 (Q) is a Fraction; of depth k, a pair
# (a, b) of elements of depth k-1 standing for a + b sqrt(R) with sqrt(R) the
# non-negative root of the field's radicand R.  None is zero at every depth,
# so an element lifted from a lower field carries no work in its zero parts.


class Field:
    __slots__ = ("parent", "radicand", "depth", "rational_radicand", "_root_ball")

    def __init__(self, parent=None, radicand=None):
        self.parent = parent
        self.radicand = radicand
        self.depth = 0 if parent is None else parent.depth + 1
        self.rational_radicand = None
        self._root_ball = None

    def root_ball(self):
        if self._root_ball is None:
            self._root_ball = to_ball(self.parent, self.radicand).sqrt()
        return self._root_ball


QQ = Field()


def _add(F, x, y):
    if x is None:
        return y
    if y is None:
        return x
    if F.parent is None:
        return x + y
    P = F.parent
    a, b = _add(P, x[0], y[0]), _add(P, x[1], y[1])
    return None if a is None and b is None else (a, b)


def _neg(F, x):
    if x is None:
        return None
    if F.parent is None:
        return -x
    P = F.parent
    return (_neg(P, x[0]), _neg(P, x[1]))


def _scale(F, x, q):
    if x is None or q == 0:
        return None
    if F.parent is None:
        return x * q
    P = F.parent
    return (_scale(P, x[0], q), _scale(P, x[1], q))


def _mul(F, x, y):
    if x is None or y is None:
        return None
    if F.parent is None:
        return x * y
    P = F.parent
    a1, b1 = x
    a2, b2 = y
    bb = _mul(P, b1, b2)
    a = _add(P, _mul(P, a1, a2), _mul(P, bb, F.radicand) if bb is not None else None)
    b = _add(P, _mul(P, a1, b2), _mul(P, b1, a2))
    return None if a is None and b is None else (a, b)


def _sign(F, x):
    """The exact sign of x: sign(a) if b sqrtR is 0 or agrees with a, sign(b) if a is 0,
    else sign(a) sign(a^2 - b^2 R)."""
    if x is None:
        return 0
    if F.parent is None:
        return (x > 0) - (x < 0)
    P = F.parent
    a, b = x
    sa = _sign(P, a)
    sb = _sign(P, b)
    if sb == 0 or sb == sa:
        return sa
    if sa == 0:
        return sb
    d = _add(P, _mul(P, a, a), _neg(P, _mul(P, _mul(P, b, b), F.radicand)))
    return sa * _sign(P, d)


def _lift(x, n):
    for _ in range(n):
        if x is not None:
            x = (x, None)
    return x


def _rational_part(F, x):
    """x as a Fraction if it is (structurally) rational, else None."""
    while F.parent is not None:
        if x is None:
            return Fraction(0)
        if x[1] is not None:
            return None
        x, F = x[0], F.parent
    return Fraction(0) if x is None else x


def to_ball(F, x):
    """A Ball enclosing the element x of F."""
    if x is None:
        return Ball(0.0, 0.0)
    if F.parent is None:
        return ball(x)
    P = F.parent
    a = to_ball(P, x[0])
    if x[1] is None:
        return a
    return a + to_ball(P, x[1]) * F.root_ball()


class Ex:
    """An exact element x of the field F (all fields of one computation on one chain)."""

    __slots__ = ("F", "x")

    def __init__(self, F, x):
        self.F, self.x = F, x

    @staticmethod
    def rational(q):
        return Ex(QQ, Fraction(q))

    def _pair(a, b):
        if not isinstance(b, Ex):
            b = Ex(QQ, Fraction(b))
        if a.F is b.F:
            return a.F, a.x, b.x
        if a.F.depth > b.F.depth:
            return a.F, a.x, _lift(b.x, a.F.depth - b.F.depth)
        return b.F, _lift(a.x, b.F.depth - a.F.depth), b.x

    def __add__(a, b):
        F, x, y = a._pair(b)
        return Ex(F, _add(F, x, y))

    __radd__ = __add__

    def __sub__(a, b):
        F, x, y = a._pair(b)
        return Ex(F, _add(F, x, _neg(F, y)))

    def __rsub__(a, b):
        return (-a) + b

    def __neg__(a):
        return Ex(a.F, _neg(a.F, a.x))

    def __mul__(a, b):
        if not isinstance(b, Ex):
            return Ex(a.F, _scale(a.F, a.x, Fraction(b)))
        F, x, y = a._pair(b)
        return Ex(F, _mul(F, x, y))

    __rmul__ = __mul__

    def sign(a):
        return _sign(a.F, a.x)

    def ball(a):
        return to_ball(a.F, a.x)

    def lifted(a, G):
        return _lift(a.x, G.depth - a.F.depth)


def _is_square(q):
    n, d = q.numerator, q.denominator
    if n < 0:
        return None
    rn, rd = math.isqrt(n), math.isqrt(d)
    return Fraction(rn, rd) if rn * rn == n and rd * rd == d else None


class Chain:
    """The tower of one exact computation: starts at `top`, grows by `sqrt`."""

    def __init__(self, top=QQ):
        self.top = top

    def sqrt(self, a):
        """The non-negative square root of a (which must be >= 0) as an Ex.

        A rational square is taken exactly; a rational radicand q with q/R a
        rational square for an earlier rational radicand R of the chain reuses
        sqrt(R); otherwise the chain grows by one level."""
        if not isinstance(a, Ex):
            a = Ex(QQ, Fraction(a))
        q = _rational_part(a.F, a.x)
        if q is not None:
            if q < 0:
                raise ArithmeticError("square root of a negative number")
            r = _is_square(q)
            if r is not None:
                return Ex(QQ, r)
            F = self.top
            while F.parent is not None:
                if F.rational_radicand is not None:
                    k = _is_square(q / F.rational_radicand)
                    if k is not None:
                        return Ex(F, (None, _lift(k, F.depth - 1)))
                F = F.parent
        s = a.sign()
        if s < 0:
            raise ArithmeticError("square root of a negative number")
        if s == 0:
            return Ex(QQ, Fraction(0))
        F = Field(self.top, a.lifted(self.top))
        F.rational_radicand = q
        self.top = F
        return Ex(F, (None, _lift(Fraction(1), F.depth - 1)))


# ---------------------------------------------------------------------------
# Correctly rounded transcendental constants
# ---------------------------------------------------------------------------

_PI_CACHE = {}


def _pi(prec):
    """pi to about `prec` digits (Machin's formula) in a context of prec + 10 digits."""
    if prec in _PI_CACHE:
        return _PI_CACHE[prec]
    ctx = decimal.Context(prec=prec + 10)

    def arctan_inv(n):
        x = ctx.divide(1, n)
        n2 = n * n
        total, term, k, sign = x, x, 1, 1
        eps = decimal.Decimal(10) ** (-(prec + 8))
        while abs(term) > eps:
            term = ctx.divide(term, n2)
            k += 2
            sign = -sign
            total = ctx.add(total, ctx.divide(term, k) if sign > 0 else -ctx.divide(term, k))
        return total

    pi = ctx.multiply(4, ctx.subtract(ctx.multiply(4, arctan_inv(5)), arctan_inv(239)))
    _PI_CACHE[prec] = pi
    return pi


def _sin_cos_reduced(deg, prec):
    """(sin, cos) of deg degrees, 0 <= deg <= 90, each within 10^-(prec-2) (Taylor)."""
    ctx = decimal.Context(prec=prec + 10)
    x = ctx.divide(ctx.multiply(_pi(prec), ctx.divide(deg.numerator, deg.denominator)), 180)
    x2 = ctx.multiply(x, x)
    eps = decimal.Decimal(10) ** (-(prec + 6))
    s, term, k = x, x, 1
    while abs(term) > eps:
        term = ctx.divide(ctx.multiply(-term, x2), (k + 1) * (k + 2))
        s = ctx.add(s, term)
        k += 2
    c, term, k = decimal.Decimal(1), decimal.Decimal(1), 0
    while abs(term) > eps:
        term = ctx.divide(ctx.multiply(-term, x2), (k + 1) * (k + 2))
        c = ctx.add(c, term)
        k += 2
    return s, c


def _reduce(deg):
    """deg (a Fraction) as (quadrant-reduced angle in [0, 90], sin sign/swap rules).

    Returns (r, swap, ssign, csign) with sin(deg) = ssign * (cos r if swap else sin r)
    and cos(deg) = csign * (sin r if swap else cos r)."""
    d = deg % 360
    q, r = divmod(d, 90)
    q = int(q)
    # sin(90q + r), cos(90q + r) for q = 0..3
    return r, q % 2 == 1, (1, 1, -1, -1)[q], (1, -1, -1, 1)[q]


def _round_to_double(approx, err):
    """The double nearest to the number within err of approx, or None if undecided."""
    a, e = Fraction(approx), Fraction(err)
    lo, hi = float(a - e), float(a + e)
    return Fraction(lo) if lo == hi else None


def _ziv(compute):
    for prec in (60, 120, 240, 480, 960):
        value, err = compute(prec)
        r = _round_to_double(value, err)
        if r is not None:
            return r
    raise ArithmeticError("cannot round a constant correctly")  # only for exact midpoints


def sin_cos_degrees(deg):
    """(sin, cos) of deg degrees, each rounded once, correctly, to a double (as Fractions)."""
    deg = Fraction(deg)
    if deg % 90 == 0:
        k = int(deg / 90) % 4
        return Fraction((0, 1, 0, -1)[k]), Fraction((1, 0, -1, 0)[k])
    r, swap, ssign, csign = _reduce(deg)

    def part(which):
        def compute(prec):
            s, c = _sin_cos_reduced(r, prec)
            v = (c if swap else s) if which == "sin" else (s if swap else c)
            sign = ssign if which == "sin" else csign
            return (v if sign > 0 else -v), decimal.Decimal(10) ** (-(prec - 2))
        return compute

    return _ziv(part("sin")), _ziv(part("cos"))


def tan_half_degrees(angle):
    """tan(angle/2) for a field of view 0 < angle < 180 degrees, correctly rounded."""
    half = Fraction(angle) / 2
    if half == 45:
        return Fraction(1)

    def compute(prec):
        s, c = _sin_cos_reduced(half, prec)
        ctx = decimal.Context(prec=prec + 10)
        t = ctx.divide(s, c)
        e = decimal.Decimal(10) ** (-(prec - 2))
        # |s/c - s'/c'| <= e (1 + |t|) / (|c'| - e), doubled for the division's rounding.
        bound = ctx.divide(ctx.multiply(e, 1 + abs(t)), c - e) * 2
        return t, bound

    return _ziv(compute)


def sin_over_norm_degrees(deg, norm2):
    """sin(deg degrees) / sqrt(norm2), correctly rounded (the Rotate axis' constant)."""
    norm2 = Fraction(norm2)
    s_exact = None
    if Fraction(deg) % 90 == 0:
        s_exact = sin_cos_degrees(deg)[0]
        if s_exact == 0:
            return Fraction(0)
        root = _is_square(norm2)
        if root is not None:
            return Fraction(float(s_exact / root))
    r, swap, ssign, _ = _reduce(Fraction(deg))

    def compute(prec):
        ctx = decimal.Context(prec=prec + 10)
        if s_exact is not None:
            s = decimal.Decimal(int(s_exact))
        else:
            sr, cr = _sin_cos_reduced(r, prec)
            s = (cr if swap else sr) if ssign > 0 else -(cr if swap else sr)
        n = ctx.sqrt(ctx.divide(norm2.numerator, norm2.denominator))
        e = decimal.Decimal(10) ** (-(prec - 2))
        v = ctx.divide(s, n)
        # errors: s within e, n within ~1e-(prec+8) n: relative 4e/|n| suffices
        return v, ctx.divide(4 * e * (1 + abs(v)), n - e)

    return _ziv(compute)
