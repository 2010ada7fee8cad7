#!/usr/bin/env python3
"""Exact reference renderer for the 6.837 assignment-1 scene format.

    reference_renderer.py -input scene.txt -size W H [-output out.tga]
                          [-depth dmin dmax depth.tga] [-exact] [-stats] [-binary]

Every number in the scene file and on the command line is read as the exact
rational its decimal literal denotes, and every decision the image depends on
(hit or miss, which of two hits is nearer, which integer a depth byte floors
to) is made as exact arithmetic on those rationals would make it.  The
conventions are those of /work/shared/conformance/assignment1/README.md.

This program shares no code with the C++ renderer in src/: it has its own
tokenizer, parser, camera, intersection and TGA writer, and uses only the
Python standard library.

How the exactness is achieved
-----------------------------
Write D, U for the camera's direction and up as given (not normalised) and E
for its centre.  Then, all rational,

    delta = D.D,   U' = U - ((U.D)/delta) D,   lam = U'.U',   H = D x U'

and d = D/sqrt(delta), up' = U'/sqrt(lam), horizontal = H/sqrt(delta*lam)
(|H|^2 = delta*lam because D and U' are orthogonal).  For a sphere of centre
C and radius r, and a pixel whose ray starts at the screen offset (sx, sy) =
((x - 1/2) size, (y - 1/2) size), let

    cx = (C-E).horizontal = ((C-E).H) / sqrt(delta*lam)
    cy = (C-E).up'        = ((C-E).U') / sqrt(lam)
    t0 = (C-E).d          = ((C-E).D) / sqrt(delta)

With f = origin - C the ray's f.d is -t0 (the screen offsets are orthogonal
to d), and f - (f.d)d has the components (sx - cx, sy - cy) in the screen
basis, so the discriminant and the hit are

    Delta = r^2 - (sx - cx)^2 - (sy - cy)^2,    t = t0 - sqrt(Delta).

Delta lies in Q(sqrt lam)(sqrt delta); a difference of two hits' t lies in
that field extended by sqrt(Delta_1) and sqrt(Delta_2), and a depth byte's
argument 255 (dmax - t)/(dmax - dmin) minus an integer in that field
extended by sqrt(Delta).  `Field` below represents such towers of quadratic
extensions exactly and decides signs in them exactly.

Exact tower arithmetic for all 40000 pixels would be slow, so each decision
is first taken in 100-digit decimal arithmetic and handed to the exact tower
only when the decimal value lies within a relative 1e-30 of the decision
boundary; see `FAST_DIGITS` and `MARGIN` for why that margin is safe.  The
option -exact skips the decimal path and decides everything in the tower
(slow; it exists to check the fast path).
"""

import decimal
import re
import sys
from fractions import Fraction

PROGRAM = "reference_renderer"


class InputError(Exception):
    """Bad scene file or bad number: reported as `file:line:col: error: msg`."""


class UsageError(Exception):
    """Bad command line."""


# ---------------------------------------------------------------------------
# Exact decimal literals
# ---------------------------------------------------------------------------

_DECIMAL_RE = re.compile(r"([+-]?)(\d+(?:\.\d*)?|\.\d+)(?:[eE]([+-]?\d+))?\Z")
_INTEGER_RE = re.compile(r"\d+\Z")
_DOUBLE_MAX = Fraction(1.7976931348623157e308)


def parse_decimal(text):
    """The exact rational a decimal literal denotes, or None if `text` is not one.

    Accepted: optional sign, digits with an optional fraction (or a fraction
    alone), optional exponent.  Magnitudes beyond the largest double, or
    below 1e-400 (but not zero), raise ValueError: a double-based renderer
    cannot represent them either.
    """
    m = _DECIMAL_RE.match(text)
    if not m:
        return None
    sign, mantissa, exponent = m.groups()
    whole, _, frac = mantissa.partition(".")
    digits = (whole + frac).lstrip("0")
    if not digits:
        return Fraction(0)
    exp = (int(exponent) if exponent else 0) - len(frac)
    if not -400 <= len(digits) + exp <= 400:
        raise ValueError("number out of range")
    value = Fraction(int(digits)) * (Fraction(10) ** exp)
    if value > _DOUBLE_MAX:
        raise ValueError("number out of range")
    return -value if sign == "-" else value


# ---------------------------------------------------------------------------
# Tokenizer and parser
# ---------------------------------------------------------------------------


class Token:
    __slots__ = ("text", "line", "col")

    def __init__(self, text, line, col):
        self.text, self.line, self.col = text, line, col


def tokenize(source):
    """Whitespace-separated words; '{' and '}' are always words of their own."""
    tokens = []
    for line_no, line in enumerate(source.split("\n"), start=1):
        for m in re.finditer(r"[{}]|[^\s{}]+", line):
            tokens.append(Token(m.group(0), line_no, m.start() + 1))
    return tokens


class Sphere:
    __slots__ = ("center", "radius", "material")

    def __init__(self, center, radius, material):
        self.center, self.radius, self.material = center, radius, material


class Scene:
    """Camera, background, materials and the spheres in depth-first file order."""

    def __init__(self):
        self.center = self.direction = self.up = self.size = None
        self.background = None
        self.materials = None  # list of diffuse colours
        self.spheres = []


class Parser:
    def __init__(self, source, filename, binary=False):
        self.tokens = tokenize(source)
        self.binary = binary
        self.pos = 0
        self.filename = filename
        self.current_material = None

    # -- token helpers ------------------------------------------------------

    def error(self, msg, token=None):
        if token is None:
            token = self.tokens[self.pos] if self.pos < len(self.tokens) else None
        if token is None:
            last = self.tokens[-1] if self.tokens else Token("", 1, 0)
            where = "%d:%d" % (last.line, last.col + len(last.text))
        else:
            where = "%d:%d" % (token.line, token.col)
        raise InputError("%s:%s: error: %s" % (self.filename, where, msg))

    def describe(self):
        if self.pos >= len(self.tokens):
            return "end of file"
        return "'%s'" % self.tokens[self.pos].text

    def next(self, what):
        if self.pos >= len(self.tokens):
            self.error("expected %s, got end of file" % what)
        tok = self.tokens[self.pos]
        self.pos += 1
        return tok

    def peek(self):
        return self.tokens[self.pos].text if self.pos < len(self.tokens) else None

    def expect(self, word):
        if self.peek() != word:
            self.error("expected '%s', got %s" % (word, self.describe()))
        self.pos += 1

    def number(self, after, colour=False):
        if self.pos >= len(self.tokens):
            self.error("expected a number after '%s', got end of file" % after)
        tok = self.tokens[self.pos]
        try:
            value = parse_decimal(tok.text)
        except ValueError:
            self.error("number '%s' is out of range" % tok.text, tok)
        if value is None:
            self.error("expected a number after '%s', got '%s'" % (after, tok.text), tok)
        self.pos += 1
        return to_binary(value) if self.binary and not colour else value

    def vec3(self, after, colour=False):
        return tuple(self.number(after, colour) for _ in range(3))

    def count(self, after):
        if self.pos >= len(self.tokens):
            self.error("expected a count after '%s', got end of file" % after)
        tok = self.tokens[self.pos]
        if not _INTEGER_RE.match(tok.text):
            self.error("expected a non-negative integer after '%s', got '%s'"
                       % (after, tok.text), tok)
        self.pos += 1
        return int(tok.text), tok

    # -- grammar ------------------------------------------------------------

    def parse(self):
        scene = Scene()
        seen = set()
        while self.pos < len(self.tokens):
            tok = self.tokens[self.pos]
            if tok.text not in ("OrthographicCamera", "Background", "Materials", "Group"):
                self.error("unknown keyword '%s'" % tok.text, tok)
            if tok.text in seen:
                self.error("second '%s' section" % tok.text, tok)
            if tok.text == "Group" and "Materials" not in seen:
                self.error("'Group' before 'Materials'", tok)
            seen.add(tok.text)
            self.pos += 1
            if tok.text == "OrthographicCamera":
                self.camera(scene)
            elif tok.text == "Background":
                # Keys optional, in any order, each at most once (as the course's parser
                # reads them; it keeps the last of a repeated key, we refuse it).
                self.expect("{")
                given = set()
                while self.peek() in ("color", "ambientLight"):
                    key = self.next("a key")
                    if key.text in given:
                        self.error("second '%s' in 'Background'" % key.text, key)
                    given.add(key.text)
                    value = self.vec3(key.text, colour=True)
                    if key.text == "color":
                        scene.background = value
                self.expect("}")
            elif tok.text == "Materials":
                self.materials(scene)
            else:
                self.group(scene)
        for section in ("OrthographicCamera", "Materials", "Group"):
            if section not in seen:
                self.error("missing '%s' section" % section)
        if scene.background is None:
            half = Fraction(1, 2)
            scene.background = (half, half, half)  # the course parser's default: grey
        return scene

    def camera(self, scene):
        self.expect("{")
        self.expect("center")
        scene.center = self.vec3("center")
        self.expect("direction")
        tok = self.tokens[self.pos] if self.pos < len(self.tokens) else None
        scene.direction = self.vec3("direction")
        if all(c == 0 for c in scene.direction):
            self.error("camera direction is zero", tok)
        self.expect("up")
        tok = self.tokens[self.pos] if self.pos < len(self.tokens) else None
        scene.up = self.vec3("up")
        if cross(scene.direction, scene.up) == (0, 0, 0):
            self.error("camera up is parallel to the direction", tok)
        self.expect("size")
        tok = self.tokens[self.pos] if self.pos < len(self.tokens) else None
        scene.size = self.number("size")
        if scene.size <= 0:
            self.error("camera size must be positive", tok)
        self.expect("}")

    def materials(self, scene):
        self.expect("{")
        self.expect("numMaterials")
        n, count_tok = self.count("numMaterials")
        scene.materials = []
        while self.peek() in ("PhongMaterial", "Material"):
            self.pos += 1
            self.expect("{")
            colour = (Fraction(1), Fraction(1), Fraction(1))
            if self.peek() == "diffuseColor":
                self.pos += 1
                colour = self.vec3("diffuseColor", colour=True)
            self.expect("}")
            scene.materials.append(colour)
        if self.peek() != "}":
            self.error("expected 'PhongMaterial', 'Material' or '}', got %s" % self.describe())
        if len(scene.materials) != n:
            self.error("numMaterials is %d but %d material(s) follow"
                       % (n, len(scene.materials)), count_tok)
        self.pos += 1

    def group(self, scene):
        self.expect("{")
        self.expect("numObjects")
        n, count_tok = self.count("numObjects")
        objects = 0
        while True:
            word = self.peek()
            if word == "}":
                break
            tok = self.next("an object or '}'")
            if word == "MaterialIndex":
                index, index_tok = self.count("MaterialIndex")
                if index >= len(scene.materials):
                    self.error("material index %d out of range (%d materials)"
                               % (index, len(scene.materials)), index_tok)
                self.current_material = index
            elif word == "Sphere":
                if self.current_material is None:
                    self.error("sphere before any 'MaterialIndex'", tok)
                self.expect("{")
                self.expect("center")
                center = self.vec3("center")
                self.expect("radius")
                rtok = self.tokens[self.pos] if self.pos < len(self.tokens) else None
                radius = self.number("radius")
                if radius <= 0:
                    self.error("sphere radius must be positive", rtok)
                self.expect("}")
                scene.spheres.append(Sphere(center, radius, self.current_material))
                objects += 1
            elif word == "Group":
                self.group(scene)
                objects += 1
            else:
                self.error("expected 'MaterialIndex', 'Sphere', 'Group' or '}', got '%s'"
                           % word, tok)
        if objects != n:
            self.error("numObjects is %d but %d object(s) follow" % (n, objects), count_tok)
        self.pos += 1


def to_binary(q):
    """The double nearest to q, as an exact rational (for -binary, which applies it to
    the geometry and the depth range; colours stay exact, as 255 * c computed in
    double lands on the exact decimal answer for every colour in these scenes)."""
    return Fraction(float(q))


def load_scene(path, binary=False):
    try:
        with open(path, "r", encoding="utf-8") as f:
            source = f.read()
    except OSError as e:
        raise InputError("%s: error: cannot read scene: %s" % (path, e.strerror))
    except UnicodeDecodeError:
        raise InputError("%s: error: scene is not UTF-8 text" % path)
    return Parser(source, path, binary).parse()


# ---------------------------------------------------------------------------
# Exact vectors over Q
# ---------------------------------------------------------------------------


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0])


# ---------------------------------------------------------------------------
# Towers of quadratic extensions
# ---------------------------------------------------------------------------


class Field:
    """Q, or K(sqrt R) for a field K of this kind and an element R >= 0 of K.

    An element of Q is a Fraction; an element of K(sqrt R) is a pair (a, b) of
    elements of K standing for a + b*sqrt(R), with sqrt(R) the non-negative
    root.  Nothing requires R to be a non-square, so the representation is
    not unique, but sums, products and signs are all exact.
    """

    def __init__(self, parent=None, radicand=None):
        self.parent = parent
        self.radicand = radicand
        if parent is None:
            self.zero, self.one = Fraction(0), Fraction(1)
        else:
            self.zero = (parent.zero, parent.zero)
            self.one = (parent.one, parent.zero)
            self.radicand_sign = parent.sign(radicand)
            if self.radicand_sign < 0:
                raise ArithmeticError("square root of a negative number")

    def extend(self, radicand):
        return Field(self, radicand)

    def rational(self, q):
        """The rational q as an element of this field."""
        return Fraction(q) if self.parent is None else (self.parent.rational(q), self.parent.zero)

    def lift(self, x, field):
        """x, an element of `field` (this field or one below it), as an element of this one."""
        if field is self:
            return x
        return (self.parent.lift(x, field), self.parent.zero)

    def add(self, x, y):
        if self.parent is None:
            return x + y
        p = self.parent
        return (p.add(x[0], y[0]), p.add(x[1], y[1]))

    def sub(self, x, y):
        if self.parent is None:
            return x - y
        p = self.parent
        return (p.sub(x[0], y[0]), p.sub(x[1], y[1]))

    def scale(self, x, q):
        """x times the rational q."""
        if self.parent is None:
            return x * q
        p = self.parent
        return (p.scale(x[0], q), p.scale(x[1], q))

    def mul(self, x, y):
        # (a1 + b1 sqrtR)(a2 + b2 sqrtR) = (a1 a2 + b1 b2 R) + (a1 b2 + b1 a2) sqrtR
        if self.parent is None:
            return x * y
        p = self.parent
        a1, b1 = x
        a2, b2 = y
        return (p.add(p.mul(a1, a2), p.mul(p.mul(b1, b2), self.radicand)),
                p.add(p.mul(a1, b2), p.mul(b1, a2)))

    def sign(self, x):
        """-1, 0 or +1: the exact sign of x.

        For a + b sqrtR: if b sqrtR is 0 or has a's sign, the sign is a's; if
        a is 0 it is b's; otherwise a and b sqrtR have opposite signs and the
        larger magnitude wins, which sign(a^2 - b^2 R) tells.
        """
        if self.parent is None:
            return (x > 0) - (x < 0)
        p = self.parent
        a, b = x
        sa = p.sign(a)
        sb = p.sign(b) if self.radicand_sign else 0
        if sb == 0 or sb == sa:
            return sa
        if sa == 0:
            return sb
        return sa * p.sign(p.sub(p.mul(a, a), p.mul(p.mul(b, b), self.radicand)))


# ---------------------------------------------------------------------------
# The renderer
# ---------------------------------------------------------------------------

# Fast-path precision and decision margin.
#
# The fast path evaluates each decision quantity from the exact rational
# inputs in decimal arithmetic with FAST_DIGITS significant digits and
# round-half-even, so each operation (+, -, *, /, sqrt, and the conversion of
# a rational) has a relative error of at most u = 5e-100.  Let
# sigma = r + |sx| + |cx| + |sy| + |cy| for the sphere and pixel in question.
#   * Delta' (the decimal Delta) comes from at most about ten such operations
#     on quantities bounded by sigma, so |Delta' - Delta| <= 40 u sigma^2
#     ~ 2e-98 sigma^2.  The hit test goes exact when |Delta'| <= MARGIN sigma^2,
#     a 1e68 times wider band, so outside it sign(Delta') = sign(Delta).
#   * sqrt loses at most the square root of its argument's absolute error
#     (|sqrt x - sqrt y| <= sqrt|x - y| for x, y >= 0), so with Delta >= 0
#     established exactly, |sqrt(max(Delta', 0)) - sqrt(Delta)| <=
#     sqrt(2e-98) sigma + u sigma < 2e-49 sigma, and |t' - t| <
#     2e-49 sigma + 4 u |t0| < 1e-48 (sigma + |t0|).  Two hits are compared
#     exactly when |t'_1 - t'_2| <= MARGIN (sigma_1 + |t0_1| + sigma_2 + |t0_2|),
#     at least 1e17 times the worst error of the difference.
#   * The depth argument v = K (dmax - t), K = 255/(dmax - dmin), has
#     |v' - v| < 1e-47 |K| (|dmax| + |t0| + sigma); the floor is settled
#     exactly when v' is within MARGIN |K| (|dmax| + |t0| + sigma) of an integer.
# Outside the bands the decimal decision is therefore the exact one.  Inside
# them the exact tower decides, so the margin's only cost is time.
FAST_DIGITS = 100
MARGIN = decimal.Decimal("1e-30")
QUARTER = decimal.Decimal("0.25")


def floor_byte(q):
    """clamp(floor(255 q), 0, 255) for a rational q."""
    v = (255 * q).__floor__()
    return 0 if v < 0 else 255 if v > 255 else v


class Renderer:
    def __init__(self, scene, width, height, depth_range, exact_only=False):
        self.scene = scene
        self.width, self.height = width, height
        self.exact_only = exact_only
        self.ctx = decimal.Context(prec=FAST_DIGITS, Emax=10**6, Emin=-10**6)

        # Camera basis, exactly: delta = D.D, U' = U - (U.D/delta) D,
        # lam = U'.U', H = D x U' (|H|^2 = delta*lam).
        D, U = scene.direction, scene.up
        self.delta = delta = dot(D, D)
        k = dot(U, D) / delta
        Up = tuple(U[n] - k * D[n] for n in range(3))
        self.lam = lam = dot(Up, Up)
        Hv = cross(D, Up)

        # The exact fields: Q(sqrt lam) and Q(sqrt lam)(sqrt delta).
        self.F0 = Field()
        self.F1 = self.F0.extend(lam)
        self.F2 = self.F1.extend(self.F1.rational(delta))

        # Screen offsets of pixel centres: sx_i = (x_i - 1/2) size with
        # x_i = (i + 1/2 + (S - W)/2) / S, likewise sy_j.
        S = max(width, height)
        size = scene.size
        self.sx = [((Fraction(2 * i + 1 + S - width, 2 * S)) - Fraction(1, 2)) * size
                   for i in range(width)]
        self.sy = [((Fraction(2 * j + 1 + S - height, 2 * S)) - Fraction(1, 2)) * size
                   for j in range(height)]

        # Per sphere: cx = p/sqrt(delta lam), cy = q/sqrt(lam), t0 = w/sqrt(delta)
        # with p = (C-E).H, q = (C-E).U', w = (C-E).D; and the exact elements of F2.
        F1, F2 = self.F1, self.F2
        self.spheres = []
        for s in scene.spheres:
            g = sub(s.center, scene.center)
            p, q, w = dot(g, Hv), dot(g, Up), dot(g, D)
            zero = Fraction(0)
            cx = (F1.zero, (zero, p / (delta * lam)))  # (p/(delta lam)) sqrt(lam) sqrt(delta)
            cy = ((zero, q / lam), F1.zero)            # (q/lam) sqrt(lam)
            t0 = (F1.zero, (w / delta, zero))          # (w/delta) sqrt(delta)
            self.spheres.append({"p": p, "q": q, "w": w, "r2": s.radius ** 2,
                                 "r": s.radius, "cx": cx, "cy": cy, "t0": t0})

        # Pairs of identical spheres (same centre and radius) tie exactly wherever
        # they are hit, so the fast path need not ask the tower about them.
        self.identical = [[a.center == b.center and a.radius == b.radius
                           for b in scene.spheres] for a in scene.spheres]

        # Depth mapping v = K (dmax - t).
        self.depth_range = depth_range
        if depth_range is not None:
            dmin, dmax = depth_range
            self.K = Fraction(255) / (dmax - dmin)
            self.dmax = dmax

        # Colour bytes of the background and of each material.
        self.background_bytes = tuple(floor_byte(c) for c in scene.background)
        self.material_bytes = [tuple(floor_byte(c) for c in m) for m in scene.materials]

        # Counters of decisions settled exactly (reported by -stats).
        self.exact_hits = self.exact_compares = self.exact_floors = 0

        if not exact_only:
            self._prepare_fast()

    # -- exact decisions ------------------------------------------------------

    def exact_delta(self, k, i, j):
        """Delta = r^2 - (sx - cx)^2 - (sy - cy)^2 as an element of F2."""
        F2 = self.F2
        s = self.spheres[k]
        X = F2.sub(F2.rational(self.sx[i]), s["cx"])
        Y = F2.sub(F2.rational(self.sy[j]), s["cy"])
        return F2.sub(F2.rational(s["r2"]), F2.add(F2.mul(X, X), F2.mul(Y, Y)))

    def exact_compare(self, k1, delta1, k2, delta2):
        """sign(t_k1 - t_k2), t = t0 - sqrt(Delta), exactly."""
        F2 = self.F2
        F3 = F2.extend(delta1)
        F4 = F3.extend(F3.lift(delta2, F2))
        dt0 = F2.sub(self.spheres[k1]["t0"], self.spheres[k2]["t0"])
        # (t0_1 - t0_2 - sqrt(Delta_1)) + 1 * sqrt(Delta_2)
        x = ((dt0, F2.rational(-1)), F3.one)
        return F4.sign(x)

    def exact_depth_sign(self, k, delta, n):
        """sign(K (dmax - t) - n), t = t0 - sqrt(Delta), exactly."""
        F2 = self.F2
        F3 = F2.extend(delta)
        a = F2.sub(F2.rational(self.K * self.dmax - n), F2.scale(self.spheres[k]["t0"], self.K))
        return F3.sign((a, F2.rational(self.K)))

    def exact_depth_byte(self, k, delta):
        """clamp(floor(K (dmax - t)), 0, 255) by exact bisection on the integer."""
        if self.exact_depth_sign(k, delta, 0) < 0:
            return 0
        if self.exact_depth_sign(k, delta, 256) >= 0:
            return 255
        lo, hi = 0, 256  # invariant: lo <= value < hi
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if self.exact_depth_sign(k, delta, mid) >= 0:
                lo = mid
            else:
                hi = mid
        return lo

    # -- the fast path --------------------------------------------------------

    def _prepare_fast(self):
        ctx = self.ctx
        D = decimal.Decimal

        def dec(q):
            return ctx.divide(D(q.numerator), D(q.denominator))

        root_dl = ctx.sqrt(dec(self.delta * self.lam))
        root_l = ctx.sqrt(dec(self.lam))
        root_d = ctx.sqrt(dec(self.delta))
        sx = [dec(v) for v in self.sx]
        sy = [dec(v) for v in self.sy]
        self.fast = []
        for s in self.spheres:
            cx = ctx.divide(dec(s["p"]), root_dl)
            cy = ctx.divide(dec(s["q"]), root_l)
            t0 = ctx.divide(dec(s["w"]), root_d)
            r = dec(s["r"])
            X2 = [ctx.multiply(ctx.subtract(v, cx), ctx.subtract(v, cx)) for v in sx]
            Y2 = [ctx.multiply(ctx.subtract(v, cy), ctx.subtract(v, cy)) for v in sy]
            # sigma = r + |sx| + |cx| + |sy| + |cy|, split into its column and row parts.
            sig_x = [ctx.add(ctx.abs(v), ctx.abs(cx)) for v in sx]
            sig_y = [ctx.add(ctx.add(ctx.abs(v), ctx.abs(cy)), r) for v in sy]
            self.fast.append({"r2": ctx.multiply(r, r), "t0": t0, "abs_t0": ctx.abs(t0),
                              "X2": X2, "Y2": Y2, "sig_x": sig_x, "sig_y": sig_y})
        if self.depth_range is not None:
            self.K_dec = dec(self.K)
            self.dmax_dec = dec(self.dmax)
            self.abs_K = ctx.abs(self.K_dec)
            self.abs_dmax = ctx.abs(self.dmax_dec)

    def pixel_fast(self, i, j):
        """(sphere index or None, depth byte) for pixel (i, j), j from the bottom."""
        ctx = self.ctx
        best = None  # (k, t', error scale of t', exact Delta or None, sigma)
        for k, f in enumerate(self.fast):
            dlt = ctx.subtract(ctx.subtract(f["r2"], f["X2"][i]), f["Y2"][j])
            sigma = ctx.add(f["sig_x"][i], f["sig_y"][j])
            band = ctx.multiply(MARGIN, ctx.multiply(sigma, sigma))
            exact = None
            if dlt < band.copy_negate():
                continue
            if dlt <= band:
                self.exact_hits += 1
                exact = self.exact_delta(k, i, j)
                if self.F2.sign(exact) < 0:
                    continue
            root = ctx.sqrt(dlt) if dlt > 0 else decimal.Decimal(0)
            t = ctx.subtract(f["t0"], root)
            scale = ctx.add(sigma, f["abs_t0"])
            if best is None:
                best = (k, t, scale, exact, sigma)
                continue
            diff = ctx.subtract(t, best[1])
            band = ctx.multiply(MARGIN, ctx.add(scale, best[2]))
            if diff < band.copy_negate():
                nearer = True
            elif diff > band:
                nearer = False
            elif self.identical[k][best[0]]:
                nearer = False
            else:
                self.exact_compares += 1
                if exact is None:
                    exact = self.exact_delta(k, i, j)
                kb, tb, sb, eb, gb = best
                if eb is None:
                    eb = self.exact_delta(kb, i, j)
                    best = (kb, tb, sb, eb, gb)
                nearer = self.exact_compare(k, exact, kb, eb) < 0
            if nearer:
                best = (k, t, scale, exact, sigma)
        if best is None:
            return None, 0
        if self.depth_range is None:
            return best[0], 0
        k, t, scale, exact, sigma = best
        v = ctx.multiply(self.K_dec, ctx.subtract(self.dmax_dec, t))
        band = ctx.multiply(MARGIN, ctx.multiply(
            self.abs_K, ctx.add(ctx.add(self.abs_dmax, self.fast[k]["abs_t0"]), sigma)))
        if band >= QUARTER:
            # Magnitudes near 1e29 and beyond: the decimal value cannot even
            # place v between integers, so bisect exactly.
            self.exact_floors += 1
            if exact is None:
                exact = self.exact_delta(k, i, j)
            return k, self.exact_depth_byte(k, exact)
        # The error of v is below band < 1/4, so these clamps are safe.
        if v < -1:
            return k, 0
        if v >= 257:
            return k, 255
        n = v.to_integral_value(rounding=decimal.ROUND_HALF_EVEN, context=ctx)
        if ctx.abs(ctx.subtract(v, n)) <= band:
            self.exact_floors += 1
            if exact is None:
                exact = self.exact_delta(k, i, j)
            fl = int(n) if self.exact_depth_sign(k, exact, int(n)) >= 0 else int(n) - 1
        else:
            fl = int(v.to_integral_value(rounding=decimal.ROUND_FLOOR, context=ctx))
        return k, 0 if fl < 0 else 255 if fl > 255 else fl

    def pixel_exact(self, i, j):
        """As pixel_fast, every decision in the exact tower."""
        best = None
        for k in range(len(self.spheres)):
            dlt = self.exact_delta(k, i, j)
            if self.F2.sign(dlt) < 0:
                continue
            if best is None or self.exact_compare(k, dlt, best[0], best[1]) < 0:
                best = (k, dlt)
        if best is None:
            return None, 0
        if self.depth_range is None:
            return best[0], 0
        return best[0], self.exact_depth_byte(best[0], best[1])

    def render(self):
        """Colour and depth images as rows from the TOP, each row a bytearray of B,G,R."""
        pixel = self.pixel_exact if self.exact_only else self.pixel_fast
        colour_rows, depth_rows = [], []
        for j in range(self.height - 1, -1, -1):
            crow, drow = bytearray(), bytearray()
            for i in range(self.width):
                k, depth = pixel(i, j)
                if k is None:
                    r, g, b = self.background_bytes
                else:
                    r, g, b = self.material_bytes[self.scene.spheres[k].material]
                crow += bytes((b, g, r))
                drow += bytes((depth, depth, depth))
            colour_rows.append(crow)
            depth_rows.append(drow)
        return colour_rows, depth_rows


# ---------------------------------------------------------------------------
# TGA output
# ---------------------------------------------------------------------------


def write_tga(path, width, height, rows):
    """Uncompressed 24-bit TGA, descriptor 32 (top-left origin); rows from the top, B,G,R."""
    header = bytes([0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                    width & 255, width >> 8, height & 255, height >> 8, 24, 32])
    try:
        with open(path, "wb") as f:
            f.write(header)
            for row in rows:
                f.write(row)
    except OSError as e:
        raise InputError("%s: error: cannot write image: %s" % (path, e.strerror))


# ---------------------------------------------------------------------------
# Command line
# ---------------------------------------------------------------------------

USAGE = ("usage: reference_renderer.py -input scene.txt -size W H [-output out.tga]\n"
         "                             [-depth dmin dmax depth.tga] [-exact] [-stats] [-binary]\n"
         "  -exact   decide everything in exact arithmetic (slow; checks the fast path)\n"
         "  -stats   report how many decisions needed exact arithmetic\n"
         "  -binary  first round every geometric number (camera, spheres, depth range)\n"
         "           to the nearest double, then render exactly: what an exact renderer\n"
         "           working on parsed doubles gives")


def parse_args(argv):
    opts = {"input": None, "size": None, "output": None, "depth": None,
            "exact": False, "stats": False, "binary": False}
    arity = {"-input": 1, "-size": 2, "-output": 1, "-depth": 3, "-exact": 0, "-stats": 0,
             "-binary": 0}
    i = 0
    while i < len(argv):
        name = argv[i]
        if name in ("-h", "-help", "--help"):
            print(USAGE)
            sys.exit(0)
        if name not in arity:
            raise UsageError("unknown option '%s'" % name)
        n = arity[name]
        args = argv[i + 1:i + 1 + n]
        if len(args) < n:
            raise UsageError("option '%s' needs %d argument%s" % (name, n, "s" if n > 1 else ""))
        i += 1 + n
        if name == "-input":
            opts["input"] = args[0]
        elif name == "-size":
            dims = []
            for a in args:
                if not _INTEGER_RE.match(a) or not 1 <= int(a) <= 65535:
                    raise UsageError("image size must be an integer in 1..65535, got '%s'" % a)
                dims.append(int(a))
            opts["size"] = tuple(dims)
        elif name == "-output":
            opts["output"] = args[0]
        elif name == "-depth":
            try:
                dmin, dmax = parse_decimal(args[0]), parse_decimal(args[1])
            except ValueError:
                raise UsageError("depth range out of range")
            if dmin is None or dmax is None:
                raise UsageError("depth range must be two decimal numbers, got '%s' '%s'"
                                 % (args[0], args[1]))
            if dmin == dmax:
                raise UsageError("depth range is empty (dmin == dmax)")
            opts["depth"] = (dmin, dmax, args[2])
        elif name == "-exact":
            opts["exact"] = True
        elif name == "-binary":
            opts["binary"] = True
        else:
            opts["stats"] = True
    if opts["input"] is None:
        raise UsageError("missing -input")
    if opts["size"] is None:
        raise UsageError("missing -size")
    return opts


def main(argv):
    try:
        opts = parse_args(argv)
    except UsageError as e:
        sys.stderr.write("%s: %s\n%s\n" % (PROGRAM, e, USAGE))
        return 2
    try:
        scene = load_scene(opts["input"], opts["binary"])
        width, height = opts["size"]
        depth_range = opts["depth"][:2] if opts["depth"] else None
        if depth_range and opts["binary"]:
            depth_range = tuple(to_binary(d) for d in depth_range)
        renderer = Renderer(scene, width, height, depth_range, exact_only=opts["exact"])
        colour_rows, depth_rows = renderer.render()
        if opts["output"]:
            write_tga(opts["output"], width, height, colour_rows)
        if opts["depth"]:
            write_tga(opts["depth"][2], width, height, depth_rows)
        if opts["stats"]:
            sys.stderr.write("%s: exact hit tests %d, exact depth comparisons %d, "
                             "exact depth floors %d\n"
                             % (PROGRAM, renderer.exact_hits, renderer.exact_compares,
                                renderer.exact_floors))
    except InputError as e:
        sys.stderr.write("%s: %s\n" % (PROGRAM, e))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
