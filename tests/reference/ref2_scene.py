"""Scene reader of the assignment-2 reference renderer (reference_renderer2.py).

Reads the assignment-2 grammar (../shared/conformance/COURSE.md section 2.2, with the rules of
section 9 where the course is silent) into exact rationals, and flattens the object tree into
a list of world-space primitives in depth-first file order:

* a Sphere keeps its object-space centre and radius and the affine map
  P_obj = A P_world + b of its transforms (A, b: the top three rows of the inverse of the
  composed 4x4 matrix, as the course's Transform applies it to points with w = 1 and to
  directions with w = 0);
* a Plane becomes the world-space plane P . N = offset' with N = A^T n (exact) and
  offset' = offset |n| - b . n, whose |n| may be irrational (kept as n.n, rooted later);
* a Triangle becomes its world-space vertices A^-1 (v - b) (exact), with the orientation
  sign of det A, so that the course's normal A^T n_obj is sign(det A) times the world
  cross product.

Transforms compose as the course's parser does: each listed transform right-multiplies the
current matrix, `Matrix { 16 numbers }` (rows) pre-multiplies it, nested Transforms compose
parent times child.  Sines and cosines are rounded once, correctly, to doubles
(ref2_numbers); `Rotate { axis angle }` uses R = c I + (1 - c) a a^T / (a.a) + (s/|a|) [a]x,
with c = cos and s/|a| each rounded once, correctly, to the nearest double, and a a^T/(a.a)
exact: so a unit axis gives exactly the XRotate/YRotate/ZRotate matrices.
"""

import os
import re
from fractions import Fraction

import reference_renderer as rr
import ref2_numbers as num

InputError = rr.InputError
ZERO, ONE = Fraction(0), Fraction(1)


# ---------------------------------------------------------------------------
# 4x4 and 3x3 rational matrices (lists of rows)
# ---------------------------------------------------------------------------


def identity4():
    return [[ONE if i == j else ZERO for j in range(4)] for i in range(4)]


def matmul4(a, b):
    return [[sum((a[i][k] * b[k][j] for k in range(4)), ZERO) for j in range(4)]
            for i in range(4)]


def inverse4(m):
    """Exact inverse by Gauss-Jordan elimination, or None if singular."""
    n = 4
    a = [list(m[i]) + [ONE if i == j else ZERO for j in range(n)] for i in range(n)]
    for col in range(n):
        piv = next((r for r in range(col, n) if a[r][col] != 0), None)
        if piv is None:
            return None
        a[col], a[piv] = a[piv], a[col]
        p = a[col][col]
        a[col] = [x / p for x in a[col]]
        for r in range(n):
            if r != col and a[r][col] != 0:
                f = a[r][col]
                a[r] = [x - f * y for x, y in zip(a[r], a[col])]
    return [row[n:] for row in a]


def det3(m):
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def inverse3(m):
    d = det3(m)
    c = [[m[(j + 1) % 3][(i + 1) % 3] * m[(j + 2) % 3][(i + 2) % 3]
          - m[(j + 1) % 3][(i + 2) % 3] * m[(j + 2) % 3][(i + 1) % 3]
          for j in range(3)] for i in range(3)]
    return [[c[i][j] / d for j in range(3)] for i in range(3)]


def apply3(m, v):
    return tuple(m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] for i in range(3))


def apply3T(m, v):
    return tuple(m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2] for i in range(3))


def linear4(rows3):
    m = identity4()
    for i in range(3):
        for j in range(3):
            m[i][j] = rows3[i][j]
    return m


def rotation_about(axis, c, s):
    """Rows of the rotation about the coordinate axis 0, 1 or 2 (right-handed)."""
    if axis == 0:
        return [[ONE, ZERO, ZERO], [ZERO, c, -s], [ZERO, s, c]]
    if axis == 1:
        return [[c, ZERO, s], [ZERO, ONE, ZERO], [-s, ZERO, c]]
    return [[c, -s, ZERO], [s, c, ZERO], [ZERO, ZERO, ONE]]


def rotation_axis_angle(a, deg):
    """c I + (1 - c) a a^T/(a.a) + (sin/|a|) [a]x, with c and sin/|a| rounded once."""
    n2 = rr.dot(a, a)
    c = num.sin_cos_degrees(deg)[1]
    sig = num.sin_over_norm_degrees(deg, n2)
    x, y, z = a
    cross = [[ZERO, -z, y], [z, ZERO, -x], [-y, x, ZERO]]
    return [[(c if i == j else ZERO) + (1 - c) * a[i] * a[j] / n2 + sig * cross[i][j]
             for j in range(3)] for i in range(3)]


# ---------------------------------------------------------------------------
# Scene objects
# ---------------------------------------------------------------------------


class Sphere:
    kind = "sphere"

    def __init__(self, center, radius):
        self.center, self.radius = center, radius


class Plane:
    kind = "plane"

    def __init__(self, normal, offset):
        self.normal, self.offset = normal, offset


class Triangle:
    kind = "triangle"

    def __init__(self, v0, v1, v2):
        self.v = (v0, v1, v2)


class CappedQuadric:
    """A closed Cylinder (kind "cylinder": base, top) or Cone (kind "cone": base, apex)."""

    def __init__(self, kind, base, end, radius):
        self.kind, self.base, self.end, self.radius = kind, base, end, radius


class Group:
    kind = "group"

    def __init__(self, children):
        self.children = children  # list of (material index, object) in file order


class Transform:
    kind = "transform"

    def __init__(self, matrix, child, token):
        self.matrix, self.child, self.token = matrix, child, token


class Light:
    def __init__(self, direction, colour):
        self.direction, self.colour = direction, colour


class Scene:
    def __init__(self):
        self.camera = None       # ("ortho", E, D, U, size) or ("persp", E, D, U, angle)
        self.background = (Fraction(1, 2),) * 3
        self.ambient = (ZERO,) * 3
        self.lights = []
        self.materials = None    # diffuse colours, one per material
        self.specular = None     # (specularColor, exponent) per material
        self.fog = None          # (colour, near, far)
        self.root = None


# ---------------------------------------------------------------------------
# Parser
# ---------------------------------------------------------------------------


class Parser(rr.Parser):
    """The assignment-2 grammar; token helpers (error, number, vec3, count) from rr.Parser."""

    def __init__(self, source, filename):
        super().__init__(source, filename, binary=False)
        self.directory = os.path.dirname(filename)

    def here(self):
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def parse(self):
        scene = Scene()
        seen = set()
        while self.pos < len(self.tokens):
            tok = self.tokens[self.pos]
            word = tok.text
            section = "camera" if word in ("OrthographicCamera", "PerspectiveCamera") else word
            if section not in ("camera", "Background", "Lights", "Materials", "Group", "Fog"):
                self.error("unknown keyword '%s'" % word, tok)
            if section in seen:
                self.error("second %s section" % ("camera" if section == "camera"
                                                   else "'%s'" % word), tok)
            if section == "Group" and "Materials" not in seen:
                self.error("'Group' before 'Materials'", tok)
            seen.add(section)
            self.pos += 1
            if word == "OrthographicCamera":
                scene.camera = self.camera("size")
            elif word == "PerspectiveCamera":
                scene.camera = self.camera("angle")
            elif word == "Background":
                self.background(scene)
            elif word == "Lights":
                self.lights(scene)
            elif word == "Materials":
                self.materials(scene)
            elif word == "Fog":
                self.fog(scene)
            else:
                scene.root = self.group(scene)
        if "camera" not in seen:
            self.error("missing camera section")
        for section in ("Materials", "Group"):
            if section not in seen:
                self.error("missing '%s' section" % section)
        return scene

    def camera(self, last):
        self.expect("{")
        self.expect("center")
        E = self.vec3("center")
        self.expect("direction")
        tok = self.here()
        D = self.vec3("direction")
        if all(c == 0 for c in D):
            self.error("camera direction is zero", tok)
        self.expect("up")
        tok = self.here()
        U = self.vec3("up")
        if rr.cross(D, U) == (0, 0, 0):
            self.error("camera up is parallel to the direction", tok)
        self.expect(last)
        tok = self.here()
        v = self.number(last)
        if last == "size" and v <= 0:
            self.error("camera size must be positive", tok)
        if last == "angle" and not 0 < v < 180:
            self.error("camera angle must be between 0 and 180 degrees", tok)
        self.expect("}")
        return ("ortho" if last == "size" else "persp", E, D, U, v)

    def background(self, scene):
        self.expect("{")
        given = set()
        while self.peek() in ("color", "ambientLight"):
            key = self.next("a key")
            if key.text in given:
                self.error("second '%s' in 'Background'" % key.text, key)
            given.add(key.text)
            value = self.vec3(key.text)
            if key.text == "color":
                scene.background = value
            else:
                scene.ambient = value
        self.expect("}")

    def lights(self, scene):
        self.expect("{")
        self.expect("numLights")
        n, count_tok = self.count("numLights")
        while self.peek() == "DirectionalLight":
            self.pos += 1
            self.expect("{")
            self.expect("direction")
            tok = self.here()
            d = self.vec3("direction")
            if all(c == 0 for c in d):
                self.error("light direction is zero", tok)
            self.expect("color")
            c = self.vec3("color")
            self.expect("}")
            scene.lights.append(Light(d, c))
        if self.peek() != "}":
            self.error("expected 'DirectionalLight' or '}', got %s" % self.describe())
        if len(scene.lights) != n:
            self.error("numLights is %d but %d light(s) follow" % (n, len(scene.lights)),
                       count_tok)
        self.pos += 1

    def materials(self, scene):
        self.expect("{")
        self.expect("numMaterials")
        n, count_tok = self.count("numMaterials")
        scene.materials, scene.specular = [], []
        while self.peek() in ("PhongMaterial", "Material"):
            self.pos += 1
            self.expect("{")
            # COURSE.md 2.3: keys optional, in any order; diffuse white, specular black,
            # exponent 1.
            values = {"diffuseColor": (ONE, ONE, ONE), "specularColor": (ZERO, ZERO, ZERO),
                      "exponent": ONE}
            given = set()
            while self.peek() in values:
                key = self.next("a key")
                if key.text in given:
                    self.error("second '%s' in a material" % key.text, key)
                given.add(key.text)
                if key.text == "exponent":
                    tok = self.here()
                    e = self.number("exponent")
                    if not 0 <= e <= 10 ** 6:
                        self.error("exponent must be from 0 to 1000000", tok)
                    values["exponent"] = e
                else:
                    values[key.text] = self.vec3(key.text)
            self.expect("}")
            scene.materials.append(values["diffuseColor"])
            scene.specular.append((values["specularColor"], values["exponent"]))
        if self.peek() != "}":
            self.error("expected 'PhongMaterial', 'Material' or '}', got %s" % self.describe())
        if len(scene.materials) != n:
            self.error("numMaterials is %d but %d material(s) follow"
                       % (n, len(scene.materials)), count_tok)
        self.pos += 1

    def fog(self, scene):
        self.expect("{")
        self.expect("color")
        colour = self.vec3("color")
        self.expect("near")
        near = self.number("near")
        self.expect("far")
        tok = self.here()
        far = self.number("far")
        if near == far:
            self.error("fog near must differ from far", tok)
        self.expect("}")
        scene.fog = (colour, near, far)

    # -- objects --------------------------------------------------------------

    OBJECTS = ("Sphere", "Plane", "Triangle", "TriangleMesh", "Transform", "Group",
               "Cylinder", "Cone")

    def group(self, scene):
        self.expect("{")
        self.expect("numObjects")
        n, count_tok = self.count("numObjects")
        children = []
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
            elif word in self.OBJECTS:
                children.append(self.object(scene, tok))
            else:
                self.error("expected 'MaterialIndex', an object or '}', got '%s'" % word, tok)
        if len(children) != n:
            self.error("numObjects is %d but %d object(s) follow" % (n, len(children)),
                       count_tok)
        self.pos += 1
        return Group(children)

    def object(self, scene, tok):
        """The object whose keyword `tok` was just read, as (material, object)."""
        word = tok.text
        if word == "Group":
            return (None, self.group(scene))
        if word == "Transform":
            return (None, self.transform(scene, tok))
        if self.current_material is None:
            self.error("%s before any 'MaterialIndex'" % word.lower(), tok)
        material = self.current_material
        self.expect("{")
        if word == "Sphere":
            self.expect("center")
            c = self.vec3("center")
            self.expect("radius")
            rtok = self.here()
            r = self.number("radius")
            if r <= 0:
                self.error("sphere radius must be positive", rtok)
            obj = Sphere(c, r)
        elif word == "Plane":
            self.expect("normal")
            ntok = self.here()
            n = self.vec3("normal")
            if all(x == 0 for x in n):
                self.error("plane normal is zero", ntok)
            self.expect("offset")
            obj = Plane(n, self.number("offset"))
        elif word in ("Cylinder", "Cone"):
            end_name = "top" if word == "Cylinder" else "apex"
            self.expect("base")
            base = self.vec3("base")
            self.expect(end_name)
            etok = self.here()
            end = self.vec3(end_name)
            if end == base:
                self.error("%s base and %s must differ" % (word.lower(), end_name), etok)
            self.expect("radius")
            rtok = self.here()
            r = self.number("radius")
            if r <= 0:
                self.error("%s radius must be positive" % word.lower(), rtok)
            obj = CappedQuadric(word.lower(), base, end, r)
        elif word == "Triangle":
            vs = []
            for k in range(3):
                self.expect("vertex%d" % k)
                vs.append(self.vec3("vertex%d" % k))
            obj = Triangle(*vs)
        else:
            self.expect("obj_file")
            name_tok = self.next("a file name")
            if name_tok.text in ("{", "}"):
                self.error("expected a file name after 'obj_file', got '%s'" % name_tok.text,
                           name_tok)
            obj = Group([(material, t) for t in self.read_obj(name_tok)])
        self.expect("}")
        return (material, obj)

    def transform(self, scene, tok):
        self.expect("{")
        m = identity4()
        while True:
            word = self.peek()
            t = self.here()
            if word in ("Scale", "Translate"):
                self.pos += 1
                v = self.vec3(word)
                if word == "Scale":
                    x = linear4([[v[0], ZERO, ZERO], [ZERO, v[1], ZERO], [ZERO, ZERO, v[2]]])
                else:
                    x = identity4()
                    for i in range(3):
                        x[i][3] = v[i]
                m = matmul4(m, x)
            elif word == "UniformScale":
                self.pos += 1
                s = self.number(word)
                m = matmul4(m, linear4([[s, ZERO, ZERO], [ZERO, s, ZERO], [ZERO, ZERO, s]]))
            elif word in ("XRotate", "YRotate", "ZRotate"):
                self.pos += 1
                deg = self.number(word)
                s, c = num.sin_cos_degrees(deg)
                m = matmul4(m, linear4(rotation_about("XYZ".index(word[0]), c, s)))
            elif word == "Rotate":
                self.pos += 1
                self.expect("{")
                atok = self.here()
                axis = self.vec3("Rotate")
                if all(x == 0 for x in axis):
                    self.error("rotation axis is zero", atok)
                deg = self.number("Rotate")
                self.expect("}")
                m = matmul4(m, linear4(rotation_axis_angle(axis, deg)))
            elif word == "Matrix":
                self.pos += 1
                self.expect("{")
                vals = [self.number("Matrix") for _ in range(16)]
                self.expect("}")
                x = [vals[4 * r:4 * r + 4] for r in range(4)]
                m = matmul4(x, m)
            elif word in self.OBJECTS:
                otok = self.next("an object")
                child = self.object(scene, otok)
                self.expect("}")
                inv = inverse4(m)
                if inv is None or det3([row[:3] for row in inv[:3]]) == 0:
                    self.error("the transformation is not invertible", tok)
                return Transform(m, child, tok)
            else:
                self.error("expected a transformation or an object, got %s" % self.describe(),
                           t)

    def read_obj(self, name_tok):
        name = name_tok.text
        candidates = [os.path.join(self.directory, name), name]
        path = next((p for p in candidates if os.path.isfile(p)), None)
        if path is None:
            self.error("cannot open mesh '%s'" % name, name_tok)
        try:
            with open(path, "r", encoding="utf-8") as f:
                text = f.read()
        except (OSError, UnicodeDecodeError) as e:
            self.error("cannot read mesh '%s': %s" % (name, getattr(e, "strerror", e)), name_tok)
        return read_obj_text(text, path)


_INDEX_RE = re.compile(r"([1-9]\d*)(?:/\d*){0,2}\Z")


def read_obj_text(text, path):
    """Triangles of an .obj text (COURSE.md section 9 rule 10)."""
    vertices, faces = [], []
    for line_no, line in enumerate(text.split("\n"), start=1):
        line = line.rstrip("\r")
        words = [(m.group(0), m.start() + 1) for m in re.finditer(r"\S+", line)]
        if not words or words[0][0].startswith("#"):
            continue

        def fail(msg, col):
            raise InputError("%s:%d:%d: error: %s" % (path, line_no, col, msg))

        key, col = words[0]
        if key not in ("v", "f"):
            fail("expected 'v', 'f' or a comment, got '%s'" % key, col)
        if len(words) != 4:
            fail("'%s' needs exactly 3 %s" % (key, "coordinates" if key == "v" else "indices"),
                 words[min(len(words), 4) - 1][1] if len(words) > 4 else col)
        if key == "v":
            coords = []
            for w, c in words[1:]:
                try:
                    value = rr.parse_decimal(w)
                except ValueError:
                    fail("number '%s' is out of range" % w, c)
                if value is None:
                    fail("expected a number, got '%s'" % w, c)
                coords.append(value)
            vertices.append(tuple(coords))
        else:
            idx = []
            for w, c in words[1:]:
                m = _INDEX_RE.match(w)
                if not m:
                    fail("expected a vertex index, got '%s'" % w, c)
                idx.append((int(m.group(1)), c))
            faces.append((idx, line_no))
    triangles = []
    for idx, line_no in faces:
        for i, c in idx:
            if i > len(vertices):
                raise InputError("%s:%d:%d: error: vertex index %d out of range (%d vertices)"
                                 % (path, line_no, c, i, len(vertices)))
        triangles.append(Triangle(*(vertices[i - 1] for i, _ in idx)))
    return triangles


def load_scene(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            source = f.read()
    except OSError as e:
        raise InputError("%s: error: cannot read scene: %s" % (path, e.strerror))
    except UnicodeDecodeError:
        raise InputError("%s: error: scene is not UTF-8 text" % path)
    return Parser(source, path).parse()


# ---------------------------------------------------------------------------
# Flattening into world-space primitives
# ---------------------------------------------------------------------------


class WorldSphere:
    kind = "sphere"

    def __init__(self, center, radius, A, b, material, order):
        self.center, self.radius = center, radius
        self.A, self.b = A, b          # None, None: identity
        self.material, self.order = material, order


class WorldPlane:
    kind = "plane"

    def __init__(self, N, nn, offset, bn, material, order):
        # plane P . N = offset sqrt(nn) - bn, N = A^T n, nn = n . n
        self.N, self.nn, self.offset, self.bn = N, nn, offset, bn
        self.material, self.order = material, order


class WorldCapped:
    """A cylinder or cone in object space (base, end, radius) with the affine map
    P_obj = A P_world + b of its transforms (None, None: identity)."""

    def __init__(self, obj, A, b, material, order):
        self.kind, self.base, self.end, self.radius = obj.kind, obj.base, obj.end, obj.radius
        self.A, self.b = A, b
        self.material, self.order = material, order


class WorldTriangle:
    kind = "triangle"

    def __init__(self, W, orient, material, order):
        self.W, self.orient = W, orient
        self.material, self.order = material, order


def flatten(scene):
    """World-space primitives in depth-first file order (zero-area triangles dropped)."""
    out = []
    counter = [0]

    def visit(material, obj, M):
        if obj.kind == "group":
            for mat, child in obj.children:
                visit(mat, child, M)
            return
        if obj.kind == "transform":
            visit(obj.child[0], obj.child[1], matmul4(M, obj.matrix) if M else obj.matrix)
            return
        order = counter[0]
        counter[0] += 1
        A = b = None
        if M is not None:
            inv = inverse4(M)
            A3 = None if inv is None else [row[:3] for row in inv[:3]]
            if inv is None or det3(A3) == 0:
                raise InputError("error: a Transform's matrix is not invertible")
            A, b = A3, tuple(inv[i][3] for i in range(3))
        if obj.kind == "sphere":
            out.append(WorldSphere(obj.center, obj.radius, A, b, material, order))
        elif obj.kind in ("cylinder", "cone"):
            out.append(WorldCapped(obj, A, b, material, order))
        elif obj.kind == "plane":
            n = obj.normal
            N = n if A is None else apply3T(A, n)
            bn = ZERO if b is None else rr.dot(b, n)
            out.append(WorldPlane(N, rr.dot(n, n), obj.offset, bn, material, order))
        else:
            if A is None:
                W, orient = obj.v, 1
            else:
                Ainv = inverse3(A)
                W = tuple(apply3(Ainv, rr.sub(v, b)) for v in obj.v)
                orient = 1 if det3(A) > 0 else -1
            if rr.cross(rr.sub(W[1], W[0]), rr.sub(W[2], W[0])) != (0, 0, 0):
                out.append(WorldTriangle(W, orient, material, order))

    visit(None, scene.root, None)
    return out
