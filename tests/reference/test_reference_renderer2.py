#!/usr/bin/env python3
"""Self-tests of the exact assignment-2 reference renderer (stdlib unittest).

    python3 tests/reference/test_reference_renderer2.py            # short run, ~20 s
    RAYTRACER_REF2_FULL=1 python3 tests/reference/test_reference_renderer2.py
        # also: every command of the course's assignment-2 and assignment-3 commands.txt
        # against the official images at the counts recorded below, the -exact path
        # against the fast path on every scenes2/ entry, reference_images/a2/ up to date,
        # and the same bytes as reference_renderer.py on every assignment-1 project and
        # stress scene (~30 min)

The short run checks the number types, the parser, one exact rule per test on tiny
scenes (assignment 3 and the extra credit: hand-computed Phong, cylinder, cone and fog
bytes), and the fast path against the all-exact path on small renders of scenes2/ and of
random scenes full of exact coincidences.
"""

import decimal
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import conformance2  # noqa: E402
import count_diff  # noqa: E402
import ref2_numbers as num  # noqa: E402
import ref2_scene  # noqa: E402
import reference_renderer as rr  # noqa: E402
import reference_renderer2 as r2  # noqa: E402

SCENES2 = os.path.join(HERE, "scenes2")
FULL = os.environ.get("RAYTRACER_REF2_FULL") == "1"

# Pixels at which the exact renders of the course's assignment-2 commands differ from the
# official images, and the largest difference in one channel: COURSE.md section 8's
# float64 counts, every one.
CONFORMANCE_COUNTS = {
    "output2_01": (0, 0), "output2_02": (0, 0), "output2_03": (14, 1), "normals2_03": (28, 1),
    "output2_04": (8, 1), "normals2_04": (18, 1), "output2_05": (0, 0), "normals2_05": (8, 1),
    "depth2_05": (0, 0), "output2_05_no_back": (0, 0), "output2_06": (8, 1),
    "normals2_06": (18, 1), "depth2_06": (0, 0), "output2_07": (2, 1), "normals2_07": (12, 1),
    "depth2_07": (4, 1), "output2_07_no_back": (2, 1), "output2_08": (0, 0),
    "output2_09": (0, 0), "output2_10": (0, 0), "output2_11": (1, 1), "normals2_11": (0, 0),
    "output2_12": (14, 1), "normals2_12": (0, 0), "output2_13": (0, 0), "normals2_13": (0, 0),
    "output2_14": (0, 0), "output2_15": (0, 0), "output2_16": (0, 0), "depth2_16": (4, 1),
}


# The same for assignment 3's commands (Phong), with -specular_fix for the three _fix images.
CONFORMANCE3_DIR = os.path.join(os.path.dirname(conformance2.DEFAULT_DIR), "assignment3")
CONFORMANCE3_COUNTS = {
    "output3_01": (0, 0), "output3_02": (0, 0), "output3_03": (0, 0), "output3_04": (0, 0),
    "output3_05": (0, 0), "output3_06": (0, 0), "output3_07": (8, 1), "output3_08": (4, 1),
    "output3_09": (9, 1), "output3_09_fix": (11, 1), "output3_10": (3, 1),
    "output3_10_fix": (2, 1), "output3_11": (15, 1), "output3_12": (1, 1),
    "output3_12_fix": (4, 1),
}


def decimal_sqrt(q, digits=60):
    ctx = decimal.Context(prec=digits)
    return ctx.sqrt(ctx.divide(q.numerator, q.denominator))


def nearest_double(d):
    return Fraction(float(Fraction(d)))


def load_text(text, directory=None, name="s.txt"):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(directory or tmp, name)
        with open(path, "w") as f:
            f.write(text)
        try:
            return ref2_scene.load_scene(path)
        finally:
            if directory:
                os.remove(path)


def render(scene, w, h, depth=(Fraction(0), Fraction(20)), shade_back=False, exact=False):
    return r2.Renderer(scene, w, h, depth, shade_back, exact).render()


def rgb(rows, i, j, height):
    """(r, g, b) of pixel (i, j), j counted from the bottom."""
    row = rows[height - 1 - j]
    b, g, r = row[3 * i:3 * i + 3]
    return (r, g, b)


class BallTest(unittest.TestCase):
    def test_operations_enclose_the_exact_result(self):
        rng = random.Random(7)
        for _ in range(2000):
            a = Fraction(rng.randint(-10**6, 10**6), rng.randint(1, 10**4))
            b = Fraction(rng.randint(-10**6, 10**6), rng.randint(1, 10**4))
            A, B = num.ball(a), num.ball(b)
            for exact, got in ((a + b, A + B), (a - b, A - B), (a * b, A * B)):
                self.assertLessEqual(abs(Fraction(got.v) - exact), Fraction(got.e))
            if b != 0:
                got = A.div(B)
                if got.e < math.inf:
                    self.assertLessEqual(abs(Fraction(got.v) - a / b), Fraction(got.e))
            if a > 0:
                got = A.sqrt()
                root = Fraction(decimal_sqrt(a, 80))
                self.assertLessEqual(abs(Fraction(got.v) - root), Fraction(got.e) * (1 + Fraction(1, 10**20)))

    def test_sign_is_none_when_uncertain(self):
        x = num.ball(Fraction(1, 3)) - num.ball(Fraction(1, 3))
        self.assertEqual(x.v, 0.0)
        self.assertIsNone(x.sign())
        self.assertEqual(num.Ball(0.0, 0.0).sign(), 0)
        self.assertIsNone(num.ball(1).div(x).sign())


class TowerTest(unittest.TestCase):
    def test_signs_and_reuse_of_roots(self):
        ch = num.Chain()
        r2_ = ch.sqrt(2)
        r8 = ch.sqrt(Fraction(8))               # reuses sqrt 2: 2 sqrt 2
        self.assertEqual(ch.top.depth, 1)
        self.assertEqual((r8 - r2_ * 2).sign(), 0)
        r3 = ch.sqrt(3)
        self.assertEqual(ch.top.depth, 2)
        self.assertEqual((r2_ * r3 - ch.sqrt(6)).sign(), 0)   # sqrt 6 as a new level
        self.assertEqual((r2_ + r3 - Fraction(314626, 100000)).sign(), 1)   # 3.14626...
        self.assertEqual((r2_ + r3 - Fraction(314627, 100000)).sign(), -1)
        nested = ch.sqrt(r2_ + 1)               # sqrt(1 + sqrt 2) = 1.5537739...
        self.assertEqual((nested * nested - r2_ - 1).sign(), 0)
        self.assertEqual((nested - Fraction(15537739, 10**7)).sign(), 1)
        self.assertEqual((nested - Fraction(15537740, 10**7)).sign(), -1)
        self.assertEqual(ch.sqrt(Fraction(9, 4)).sign(), 1)
        self.assertEqual(ch.sqrt(Fraction(9, 4)).F, num.QQ)  # a rational square stays rational

    def test_ball_of_an_element_encloses_it(self):
        ch = num.Chain()
        x = ch.sqrt(2) * 3 + ch.sqrt(5) - 1
        b = x.ball()
        exact = 3 * decimal_sqrt(Fraction(2)) + decimal_sqrt(Fraction(5)) - 1
        self.assertLessEqual(abs(Fraction(b.v) - Fraction(exact)), Fraction(b.e))


class ConstantsTest(unittest.TestCase):
    """Against closed forms computed independently (square roots in decimal)."""

    def test_correctly_rounded_against_closed_forms(self):
        s3, s2, s5 = (decimal_sqrt(Fraction(n)) for n in (3, 2, 5))
        cases = [
            (num.tan_half_degrees(30), 2 - s3),             # tan 15
            (num.tan_half_degrees(60), s3 / 3),             # tan 30
            (num.tan_half_degrees(120), s3),                # tan 60
            (num.sin_cos_degrees(45)[0], s2 / 2),
            (num.sin_cos_degrees(30)[1], s3 / 2),
            (num.sin_cos_degrees(18)[0], (s5 - 1) / 4),
            (num.sin_cos_degrees(-150)[1], -s3 / 2),
            (num.sin_cos_degrees(225)[0], -s2 / 2),
            (num.sin_over_norm_degrees(30, 3), 1 / (2 * s3)),
            (num.sin_over_norm_degrees(90, 2), 1 / s2),
        ]
        for got, closed in cases:
            self.assertEqual(got, nearest_double(closed), float(closed))

    def test_multiples_of_90_are_exact(self):
        self.assertEqual(num.sin_cos_degrees(90), (1, 0))
        self.assertEqual(num.sin_cos_degrees(-270), (1, 0))
        self.assertEqual(num.sin_cos_degrees(180), (0, -1))
        self.assertEqual(num.tan_half_degrees(90), 1)
        self.assertEqual(num.sin_cos_degrees(30)[0], Fraction(1, 2))

    def test_differs_from_libm_where_libm_is_not_correctly_rounded(self):
        # cos 30 degrees: math.cos(math.radians(30)) is one ulp above the correctly rounded
        # double (COURSE.md section 9 rule 7's point).
        self.assertNotEqual(float(num.sin_cos_degrees(30)[1]), math.cos(math.radians(30)))


class ParserTest(unittest.TestCase):
    HEAD = """PerspectiveCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 angle 30 }
Materials { numMaterials 1 Material { } }
"""

    def test_transform_order_and_matrix_rows(self):
        scene = load_text(self.HEAD + """Group { numObjects 1 MaterialIndex 0
  Transform { Translate 1 2 3 Scale 2 2 2 Matrix { 1 0 0 5  0 1 0 0  0 0 1 0  0 0 0 1 }
              Sphere { center 0 0 0 radius 1 } } }""")
        m = scene.root.children[0][1].matrix
        # M = Matrix . (T . S): the Matrix (translate x by 5, rows) is pre-multiplied.
        self.assertEqual([row[3] for row in m[:3]], [6, 2, 3])
        self.assertEqual(m[0][0], 2)
        w = ref2_scene.flatten(scene)[0]
        # P_obj = A P + b with A = (1/2) I, b = -(6, 2, 3)/2
        self.assertEqual(w.A[0][0], Fraction(1, 2))
        self.assertEqual(w.b, (-3, -1, Fraction(-3, 2)))

    def test_defaults(self):
        scene = load_text(self.HEAD + "Group { numObjects 0 }")
        self.assertEqual(scene.background, (Fraction(1, 2),) * 3)
        self.assertEqual(scene.ambient, (0, 0, 0))
        self.assertEqual(scene.materials, [(1, 1, 1)])

    def test_rotate_with_unit_axis_equals_axis_rotation(self):
        # (a power-of-two length divides the rounded sine exactly)
        for axis, word in (("1 0 0", "XRotate"), ("0 1 0", "YRotate"), ("0 0 2", "ZRotate")):
            a = load_text(self.HEAD + "Group { numObjects 1 MaterialIndex 0 Transform { "
                          "Rotate { %s 37 } Sphere { center 0 0 0 radius 1 } } }" % axis)
            b = load_text(self.HEAD + "Group { numObjects 1 MaterialIndex 0 Transform { "
                          "%s 37 Sphere { center 0 0 0 radius 1 } } }" % word)
            self.assertEqual(a.root.children[0][1].matrix, b.root.children[0][1].matrix, word)

    def test_errors_name_file_line_and_column(self):
        bad = {
            "Group { numObjects 1 MaterialIndex 0 Transform { Scale 1 0 1 "
            "Sphere { center 0 0 0 radius 1 } } }": ":3:38: error: the transformation is not",
            "Group { numObjects 1 MaterialIndex 0 Plane { normal 0 0 0 offset 1 } }":
                ":3:53: error: plane normal is zero",
            "Lights { numLights 2 DirectionalLight { direction 0 0 1 color 1 1 1 } }\n"
            "Group { numObjects 0 }": ":3:20: error: numLights is 2 but 1 light(s) follow",
        }
        for text, message in bad.items():
            with self.assertRaises(rr.InputError) as cm:
                load_text(self.HEAD + text)
            self.assertIn(message, str(cm.exception))

    def test_obj_rules_and_errors(self):
        tris = ref2_scene.read_obj_text("# c\n\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/4/2 2//3 3\n",
                                        "m.obj")
        self.assertEqual(len(tris), 1)
        self.assertEqual(tris[0].v[1], (1, 0, 0))
        for text, message in (("v 0 0 0\nvn 0 0 1\n", "m.obj:2:1: error: expected 'v'"),
                              ("v 0 0 x\n", "m.obj:1:7: error: expected a number"),
                              ("v 0 0 0\nf 1 1 2\n", "m.obj:2:7: error: vertex index 2"),
                              ("v 0 0 0\nf 1 0 1\n", "m.obj:2:5: error: expected a vertex"),
                              ("v 0 0\n", "m.obj:1:1: error: 'v' needs exactly 3")):
            with self.assertRaises(rr.InputError) as cm:
                ref2_scene.read_obj_text(text, "m.obj")
            self.assertIn(message, str(cm.exception))

    def test_obj_resolved_against_the_scene_directory(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "tri.obj"), "w") as f:
                f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
            scene = load_text(self.HEAD + "Group { numObjects 1 MaterialIndex 0 "
                              "TriangleMesh { obj_file tri.obj } }", directory=tmp)
        self.assertEqual(len(ref2_scene.flatten(scene)), 1)


class RulesTest(unittest.TestCase):
    """One rule of COURSE.md sections 1-6 and 9 per test, on scenes with exact answers."""

    def test_no_lights_means_ambient_one(self):
        scene = load_text("""OrthographicCamera { center 0 0 5 direction 0 0 -1 up 0 1 0 size 2 }
Background { color 0.1 0.2 0.3 ambientLight 0.5 0.5 0.5 }
Materials { numMaterials 1 Material { diffuseColor 0.7 0.2 1 } }
Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 0.9 } }""")
        colour, _, _ = render(scene, 2, 2)
        self.assertEqual(rgb(colour, 0, 0, 2), (178, 51, 255))

    def test_parallel_rays_miss_a_plane_they_lie_in(self):
        scene = load_text("""OrthographicCamera { center 0 0 5 direction 0 0 -1 up 0 1 0 size 2 }
Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }
Group { numObjects 2 MaterialIndex 0 Plane { normal 0 1 0 offset 0 }
  Triangle { vertex0 -1 0 1 vertex1 1 0 1 vertex2 0 0 -1 } }""")
        colour, depth, normals = render(scene, 3, 3)
        grey = bytes((127, 127, 127)) * 3
        self.assertEqual([bytes(r) for r in colour], [grey] * 3)
        self.assertEqual(set(bytes(depth[1])), {0})

    def test_zero_area_triangle_is_never_hit(self):
        scene = load_text("""OrthographicCamera { center 0 0 5 direction 0 0 -1 up 0 1 0 size 2 }
Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }
Group { numObjects 1 MaterialIndex 0
  Triangle { vertex0 -1 -1 0 vertex1 0 0 0 vertex2 1 1 0 } }""")
        colour, _, _ = render(scene, 3, 3)
        self.assertEqual(rgb(colour, 1, 1, 3), (127, 127, 127))

    def test_hit_at_t_zero_counts(self):
        # The camera centre lies inside the triangle: every ray meets it at t = 0 >= tmin.
        scene = load_text("""PerspectiveCamera { center 0 0 0 direction 0 0 -1 up 0 1 0 angle 60 }
Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }
Group { numObjects 1 MaterialIndex 0
  Triangle { vertex0 -1 -1 -1 vertex1 1 -1 1 vertex2 0 1 0 } }""")
        colour, depth, _ = render(scene, 4, 4, depth=(Fraction(0), Fraction(1)))
        self.assertEqual({bytes(r) for r in colour}, {bytes((0, 0, 255)) * 4})
        self.assertEqual({bytes(r) for r in depth}, {bytes((255,)) * 12})

    def test_tangent_rays_hit_and_are_front_facing(self):
        scene = ref2_scene.load_scene(os.path.join(SCENES2, "tangent_perspective.txt"))
        colour, depth, normals = render(scene, 36, 36, depth=(Fraction(3), Fraction(8)))
        renderer = r2.Renderer(scene, 36, 36)
        ray = renderer.camera.ball_ray(31, 22)
        self.assertEqual(renderer.prims[0].ball_hit(ray), r2.UNSURE)   # Delta = 0 exactly
        for i in (31, 4):
            self.assertNotEqual(rgb(colour, i, 22, 36), (25, 25, 76), i)   # not background
            self.assertNotEqual(rgb(colour, i, 22, 36), (0, 0, 0), i)      # not a back face
        self.assertEqual(rgb(colour, 30, 22, 36)[2], 76)   # the neighbour misses...
        self.assertEqual(rgb(colour, 31, 23, 36)[2], 76)   # ...as does the one above

    def test_earlier_triangle_wins_on_a_shared_edge(self):
        scene = ref2_scene.load_scene(os.path.join(SCENES2, "shared_edges_perspective.txt"))
        colour, _, _ = render(scene, 32, 32)
        for k in (5, 8, 25, 27):             # diagonal pixels: red (first), never blue
            r, g, b = rgb(colour, k, k, 32)
            self.assertTrue(r > 0 and b == 0, (k, r, g, b))
        for j in (12, 16, 20):              # column a = 1/32: yellow (first), never green-only
            r, g, b = rgb(colour, 16, j, 32)
            self.assertTrue(r > 0 and g > 0 and b == 0, (j, r, g, b))
        r, g, b = rgb(colour, 17, 16, 32)   # right of the edge: green
        self.assertTrue(r == 0 and g > 0, (r, g, b))

    def test_bytes_exactly_on_integers(self):
        scene = ref2_scene.load_scene(os.path.join(SCENES2, "light_terminator.txt"))
        colour, depth, normals = render(scene, 33, 33, depth=(Fraction(8), Fraction(1055, 100)))
        # x = 0.5: N = (0.4, 0, z): 255 N.L = 102 exactly, 255 |N_x| = 102 exactly
        self.assertEqual(rgb(colour, 20, 16, 33), (102, 102, 102))
        self.assertEqual(rgb(normals, 20, 16, 33)[0], 102)
        self.assertEqual(rgb(colour, 18, 16, 33), (51, 51, 51))            # x = 0.25
        self.assertEqual(rgb(depth, 22, 16, 33), (155, 155, 155))           # t = 9
        # x = 0.5, y = -0.375: second light adds 255 (0.4)(0.3) = 30.6: 132.6 -> 132
        self.assertEqual(rgb(colour, 20, 13, 33), (132, 132, 132))

    def test_back_faces_black_unless_shade_back(self):
        scene = ref2_scene.load_scene(os.path.join(SCENES2, "back_faces.txt"))
        plain, _, n1 = render(scene, 8, 8)
        shaded, _, n2 = render(scene, 8, 8, shade_back=True)
        self.assertEqual(rgb(plain, 0, 7, 8), (0, 0, 0))       # inside of the big sphere
        self.assertNotEqual(rgb(shaded, 0, 7, 8), (0, 0, 0))
        self.assertEqual(n1, n2)                                # normals as they are

    def test_non_square_is_the_centre_crop(self):
        scene = ref2_scene.load_scene(os.path.join(SCENES2, "nested_transforms.txt"))
        square = render(scene, 24, 24)
        wide = render(scene, 24, 14)
        tall = render(scene, 14, 24)
        for a, b, c in zip(square, wide, tall):
            self.assertEqual(b, a[5:19])
            self.assertEqual(c, [row[15:57] for row in a])


CAMERA_DOWN_Z = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size %s }\n"


class Assignment3Test(unittest.TestCase):
    """Phong, cylinders, cones and fog on scenes whose bytes are worked out by hand."""

    def test_material_defaults_and_errors(self):
        scene = load_text(CAMERA_DOWN_Z % 2 + """Materials { numMaterials 2
  PhongMaterial { exponent 2.5 specularColor 0.5 0.25 0 } Material { } }
Group { numObjects 0 }""")
        self.assertEqual(scene.materials, [(1, 1, 1)] * 2)
        self.assertEqual(scene.specular, [((Fraction(1, 2), Fraction(1, 4), 0), Fraction(5, 2)),
                                          ((0, 0, 0), 1)])
        bad = {
            "Materials { numMaterials 1 Material { exponent -1 } }": "exponent must be",
            "Materials { numMaterials 1 Material { exponent 1 exponent 2 } }": "second 'exponent'",
            "Fog { color 0 0 0 near 2 far 2 }": "near must differ",
            "Fog { color 0 0 0 near 1 far 2 } Fog { color 0 0 0 near 1 far 2 }": "second 'Fog'",
            "Group { numObjects 1 MaterialIndex 0 Cylinder { base 0 0 0 top 0 0 0 radius 1 } }":
                "base and top must differ",
            "Group { numObjects 1 MaterialIndex 0 Cone { base 0 0 0 apex 0 1 0 radius 0 } }":
                "radius must be positive",
        }
        for text, message in bad.items():
            materials = "" if text.startswith("Materials") else \
                "Materials { numMaterials 1 Material { } }\n"
            body = text if "Group" in text else text + "\nGroup { numObjects 0 }"
            with self.assertRaises(rr.InputError) as ctx:
                load_text(CAMERA_DOWN_Z % 2 + materials + body)
            self.assertIn(message, str(ctx.exception), text)

    def flat(self, objects, size="4.125", n=33):
        scene = load_text(CAMERA_DOWN_Z % size + """Background { color 0 0 0 }
Materials { numMaterials 1 Material { diffuseColor 1 1 1 } }
Group { numObjects 1 MaterialIndex 0 %s }""" % objects)
        return render(scene, n, n, depth=(Fraction(0), Fraction(255, 10)))

    def test_cylinder_along_its_axis_is_a_disc(self):
        # Pixel centres k/8, radius 1.25 = 10/8: the rim passes through pixel centres, and
        # a closed rim hits exactly where the sphere's tangent rays do.
        disc = self.flat("Cylinder { base 0 0 -3 top 0 0 0.5 radius 1.25 }")
        sphere = self.flat("Sphere { center 0 0 0 radius 1.25 }")
        self.assertEqual(disc[0], sphere[0])
        self.assertEqual(rgb(disc[0], 26, 16, 33), (255, 255, 255))     # (1.25, 0): the rim
        self.assertEqual(rgb(disc[0], 27, 16, 33), (0, 0, 0))
        # the top cap at z = 0.5: t = 9.5, depth byte 255 (25.5 - 9.5)/25.5 = 160
        self.assertEqual({rgb(disc[1], i, 16, 33) for i in range(6, 27)}, {(160, 160, 160)})
        self.assertEqual({rgb(disc[2], i, 16, 33) for i in range(6, 27)}, {(0, 0, 255)})

    def test_cone_from_its_apex(self):
        cone = self.flat("Cone { base 0 0 -2 apex 0 0 1 radius 1.25 }")
        sphere = self.flat("Sphere { center 0 0 0 radius 1.25 }")
        self.assertEqual(cone[0], sphere[0])
        self.assertEqual(rgb(cone[1], 16, 16, 33), (165, 165, 165))    # t = 9 at the apex
        self.assertEqual(rgb(cone[2], 16, 16, 33), (0, 0, 255))        # the axis
        # on the rim of the base (x = 1.25) the cone is at z = -2: t = 12, byte 135
        self.assertEqual(rgb(cone[1], 26, 16, 33), (135, 135, 135))

    def test_side_view_of_a_cylinder_is_its_rectangle(self):
        colour, _, normals = self.flat("Cylinder { base 0 -1 0 top 0 1.5 0 radius 1.25 }")
        for i in range(33):
            for j in range(33):
                inside = abs(i - 16) <= 10 and -8 <= j - 16 <= 12
                self.assertEqual(rgb(colour, i, j, 33), (255,) * 3 if inside else (0,) * 3)
        self.assertEqual(rgb(normals, 26, 16, 33), (255, 0, 0))         # tangent: radial
        self.assertEqual(rgb(normals, 16, 28, 33), (0, 0, 255))         # the top rim: the side

    def phong(self, light, material, specular_fix=False, fog=""):
        # size 3.3: pixel centres (i - 16)/10; the unit sphere's normal at (0.6, 0) is
        # (0.6, 0, 0.8); V = (0, 0, 1).
        scene = load_text(CAMERA_DOWN_Z % "3.3" + """Lights { numLights 1
  DirectionalLight { direction %s color 1 1 1 } }
Background { color 0 0 0 ambientLight 0 0 0 }
%sMaterials { numMaterials 1 PhongMaterial { %s } }
Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }""" % (light, fog,
                                                                                material))
        return r2.Renderer(scene, 33, 33, None, False, False, specular_fix).render()[0]

    def test_phong_highlight_at_a_known_angle(self):
        m = "diffuseColor 0.5 0.5 0.5 specularColor 0.25 0.25 0.25 exponent %s"
        # light from the viewer: H = (0, 0, 1), N.L = N.H = 0.8 at (0.6, 0)
        self.assertEqual(rgb(self.phong("0 0 -1", m % 2), 22, 16, 33), (142,) * 3)   # 142.8
        self.assertEqual(rgb(self.phong("0 0 -1", m % 2, True), 22, 16, 33), (134,) * 3)
        # 255 (0.4 + 0.25 0.8^2.5) = 138.49...
        self.assertEqual(rgb(self.phong("0 0 -1", m % 2.5), 22, 16, 33), (138,) * 3)
        # 255 (0.4 + 0.25 0.8^7.3) = 255 (0.4 + 0.25 exp(7.3 ln 0.8)) = 114.50...
        self.assertEqual(rgb(self.phong("0 0 -1", m % 7.3), 22, 16, 33), (114,) * 3)
        # the centre: N = H, the highlight is ks whatever the exponent: 255 (0.5 + 0.25)
        for e in (2, 2.5, 7.3, 0):
            self.assertEqual(rgb(self.phong("0 0 -1", m % e), 16, 16, 33), (191,) * 3, e)
        # 255 (0.625 0.8^2) = 102 exactly: the intervals cannot settle it, the tower does
        self.assertEqual(rgb(self.phong("0 0 -1", "diffuseColor 0 0 0 specularColor 0.625 "
                                        "0.625 0.625 exponent 2"), 22, 16, 33), (102,) * 3)
        # 0.5 + 0.5 = 1 exactly at the centre: 255, a byte on the boundary
        self.assertEqual(rgb(self.phong("0 0 -1", "diffuseColor 0.5 0.5 0.5 specularColor "
                                        "0.5 0.5 0.5 exponent 7.3"), 16, 16, 33), (255,) * 3)

    def test_no_highlight_where_n_dot_l_is_zero(self):
        # light towards (1, 0, 0): on the middle column N.L = 0 exactly while N.H > 0
        m = "diffuseColor 0.5 0.5 0.5 specularColor 1 1 1 exponent 1"
        colour = self.phong("-1 0 0", m)
        for j in range(8, 25):
            self.assertEqual(rgb(colour, 16, j, 33), (0, 0, 0), j)
        # at (0.6, 0): N.L = 0.6, H = (1, 0, 1)/sqrt 2, N.H = 1.4/sqrt 2:
        # 255 (0.3 + 0.98995) = 328.9 -> 255; at (0.1, 0): 0.05 + N.H 0.7036 -> 192.2
        self.assertEqual(rgb(colour, 22, 16, 33), (255,) * 3)
        x, z = 0.1, math.sqrt(0.99)
        self.assertEqual(rgb(colour, 17, 16, 33),
                         (math.floor(255 * (0.5 * x + (x + z) / math.sqrt(2))),) * 3)

    def test_fog_blend_at_a_known_distance(self):
        fog = "Fog { color 0.6 0.2 1 near 8 far 12 }\n"
        scene = load_text(CAMERA_DOWN_Z % 2 + fog + """Materials { numMaterials 1
  Material { diffuseColor 0.2 0.6 0.2 } }
Group { numObjects 1 MaterialIndex 0 Plane { normal 0 0 1 offset 0 } }""")
        colour = render(scene, 3, 3)[0]
        # t = 10: f = 1/2, (0.2 + 0.6)/2 = 0.4 -> 102 exactly; (0.6 + 0.2)/2; (0.2 + 1)/2
        self.assertEqual({bytes(r) for r in colour}, {bytes((153, 102, 102)) * 3})
        # perspective: z = t cos = 10 at every pixel, however oblique the ray
        persp = scene.camera
        scene.camera = ("persp", persp[1], persp[2], persp[3], Fraction(90))
        self.assertEqual({bytes(r) for r in render(scene, 5, 5)[0]}, {bytes((153, 102, 102)) * 5})
        # beyond far: the fog colour; the background untouched
        scene = load_text(CAMERA_DOWN_Z % 4 + "Background { color 0 0 0 }\n" + fog +
                          """Materials { numMaterials 1 Material { diffuseColor 0.2 0.6 0.2 } }
Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 -3 radius 1 } }""")
        colour = render(scene, 4, 4)[0]
        self.assertEqual(rgb(colour, 1, 1, 4), (153, 51, 255))          # t = 12.29 > far
        self.assertEqual(rgb(colour, 0, 0, 4), (0, 0, 0))


class FastPathTest(unittest.TestCase):
    """The Ball decisions agree with the all-exact path (-exact)."""

    def check(self, name, w, h, shade_back=False, specular_fix=False):
        scene = ref2_scene.load_scene(os.path.join(SCENES2, name))
        depth = (Fraction(1), Fraction(12))
        self.assertEqual(r2.Renderer(scene, w, h, depth, shade_back, False, specular_fix).render(),
                         r2.Renderer(scene, w, h, depth, shade_back, True, specular_fix).render(),
                         name)

    def test_small_renders(self):
        for name in ("tangent_perspective.txt", "pyramid_mesh.txt", "planes_grazing.txt",
                     "light_terminator.txt", "shared_edges_perspective.txt"):
            self.check(name, 9, 9)
        self.check("back_faces.txt", 8, 6, shade_back=True)
        self.check("nested_transforms.txt", 10, 7)
        for name in ("a3_phong_integer.txt", "a3_phong_fraction.txt", "cyl_rim_ties_ortho.txt",
                     "cone_apex_ortho.txt", "cyl_oblique_persp.txt", "fog_persp.txt"):
            self.check(name, 9, 9)
        self.check("a3_phong_integer.txt", 9, 9, shade_back=True)
        self.check("fog_ortho.txt", 11, 11, specular_fix=True)


def random_scene(rng):
    """A scene on coarse grids (quarters, small integers, right angles) under an
    axis-aligned camera, so that tangents, edges, vertices, ties, parallel rays and bytes on
    integers fall on pixel-centre rays often."""
    def q():
        return "%g" % (rng.randint(-8, 8) / 4)

    def v3():
        return " ".join(q() for _ in range(3))

    direction = "0 0 -1"
    if rng.random() < 0.25:  # oblique: the camera's square roots are irrational
        direction = "%d %d -4" % (rng.randint(-1, 1), rng.randint(-1, 1))
    if rng.random() < 0.5:
        camera = ("OrthographicCamera { center %s %s 6 direction %s up 0 1 0 size %d }"
                  % (q(), q(), direction, rng.choice((2, 4, 8))))
    else:
        camera = ("PerspectiveCamera { center %s %s 6 direction %s up 0 1 0 angle %d }"
                  % (q(), q(), direction, rng.choice((90, 60, 45))))
    lights = ["DirectionalLight { direction %d %d %d color 0.5 0.75 1 }"
              % (tuple(rng.choice((-1, 0, 1)) for _ in range(2)) + (-1,))
              for _ in range(rng.randint(0, 2))]
    objects = []
    for _ in range(rng.randint(2, 5)):
        kind = rng.choice(("sphere", "triangle", "pair", "plane", "transform"))
        if kind == "sphere":
            obj = "Sphere { center %s radius %g }" % (v3(), rng.randint(1, 6) / 4)
        elif kind == "triangle":
            obj = "Triangle { vertex0 %s vertex1 %s vertex2 %s }" % (v3(), v3(), v3())
        elif kind == "pair":
            a, b, c, d = v3(), v3(), v3(), v3()
            obj = ("Group { numObjects 2 Triangle { vertex0 %s vertex1 %s vertex2 %s } "
                   "MaterialIndex %d Triangle { vertex0 %s vertex1 %s vertex2 %s } }"
                   % (a, b, c, rng.randint(0, 2), c, b, d))
        elif kind == "plane":
            n = tuple(rng.choice((-1, 0, 1)) for _ in range(3))
            if n == (0, 0, 0):
                n = (0, 1, 0)
            obj = "Plane { normal %d %d %d offset %s }" % (n + (q(),))
        else:
            ops = rng.sample(["Scale 1 %g 2" % (rng.randint(1, 4) / 2), "Translate %s" % v3(),
                              "ZRotate 90", "XRotate 30", "UniformScale 0.5", "YRotate -90",
                              "Scale -1 1 1", "Matrix { 1 0.5 0 0 0 1 0 0 0 0 1 0 0 0 0 1 }"],
                             2)
            child = rng.choice(("Sphere { center 0 0 0 radius 1 }",
                                "Triangle { vertex0 -1 -1 0 vertex1 1 -1 0 vertex2 0 1 0 }",
                                "Plane { normal 0 1 1 offset -1 }"))
            obj = "Transform { %s %s %s }" % (tuple(ops) + (child,))
        objects.append("MaterialIndex %d %s" % (rng.randint(0, 2), obj))
    return "\n".join([
        camera,
        "Lights { numLights %d %s }" % (len(lights), " ".join(lights)),
        "Background { color 0.25 0.5 0.75 ambientLight 0.25 0.5 0 }",
        "Materials { numMaterials 3 Material { diffuseColor 1 0.5 0.25 } "
        "Material { diffuseColor 0.2 1 0.6 } Material { } }",
        "Group { numObjects %d %s }" % (len(objects), "\n".join(objects))])


def random_scene3(rng):
    """random_scene's grids with assignment 3 and the extra credit: cylinders and cones
    (axes along and across the camera, rims and apexes on pixel-centre rays), Phong
    materials with integer, dyadic and decimal exponents, and sometimes fog."""
    def q():
        return "%g" % (rng.randint(-8, 8) / 4)

    def v3():
        return " ".join(q() for _ in range(3))

    def axis_end(base):
        b = [float(x) for x in base.split()]
        k = rng.randrange(4)
        step = rng.randint(1, 6) / 4 * rng.choice((-1, 1))
        if k < 3:
            b[k] += step
        else:
            b = [x + rng.randint(-4, 4) / 4 for x in b]
            if b == [float(x) for x in base.split()]:
                b[0] += 1
        return " ".join("%g" % x for x in b)

    direction = "0 0 -1"
    if rng.random() < 0.25:
        direction = "%d %d -4" % (rng.randint(-1, 1), rng.randint(-1, 1))
    if rng.random() < 0.5:
        camera = ("OrthographicCamera { center %s %s 6 direction %s up 0 1 0 size %d }"
                  % (q(), q(), direction, rng.choice((2, 4, 8))))
    else:
        camera = ("PerspectiveCamera { center %s %s 6 direction %s up 0 1 0 angle %d }"
                  % (q(), q(), direction, rng.choice((90, 60, 45))))
    lights = ["DirectionalLight { direction %d %d %d color 0.5 0.75 1 }"
              % (tuple(rng.choice((-1, 0, 1)) for _ in range(2)) + (rng.choice((-1, 0)),))
              for _ in range(rng.randint(0, 2))]
    lights = [l for l in lights if "direction 0 0 0 " not in l]
    objects = []
    for _ in range(rng.randint(2, 4)):
        kind = rng.choice(("cylinder", "cone", "sphere", "transform"))
        base = v3()
        radius = "%g" % (rng.randint(1, 6) / 4)
        if kind == "cylinder":
            obj = "Cylinder { base %s top %s radius %s }" % (base, axis_end(base), radius)
        elif kind == "cone":
            obj = "Cone { base %s apex %s radius %s }" % (base, axis_end(base), radius)
        elif kind == "sphere":
            obj = "Sphere { center %s radius %s }" % (base, radius)
        else:
            ops = rng.sample(["Scale 1 %g 2" % (rng.randint(1, 4) / 2), "Translate %s" % v3(),
                              "ZRotate 90", "XRotate 30", "Scale -1 1 1"], 2)
            child = rng.choice(("Cylinder { base 0 -1 0 top 0 1 0 radius 1 }",
                                "Cone { base 0 0 -1 apex 0 0 1 radius 1 }"))
            obj = "Transform { %s %s %s }" % (tuple(ops) + (child,))
        objects.append("MaterialIndex %d %s" % (rng.randint(0, 2), obj))
    exponents = [rng.choice(("1", "2", "8", "2.5", "0.5", "7.3")) for _ in range(3)]
    fog = ""
    if rng.random() < 0.4:
        near = rng.randint(3, 6)
        fog = "Fog { color 0.5 0.25 1 near %d far %d }" % (near, near + rng.choice((-2, 2, 4)))
    return "\n".join([
        camera,
        "Lights { numLights %d %s }" % (len(lights), " ".join(lights)),
        "Background { color 0.25 0.5 0.75 ambientLight 0.25 0.5 0 }",
        fog,
        "Materials { numMaterials 3 "
        "PhongMaterial { diffuseColor 1 0.5 0.25 specularColor 0.5 0.5 0.5 exponent %s } "
        "PhongMaterial { diffuseColor 0.2 0.6 0.4 specularColor 0.75 0.25 1 exponent %s } "
        "PhongMaterial { specularColor 0.25 0.25 0.25 exponent %s } }" % tuple(exponents),
        "Group { numObjects %d %s }" % (len(objects), "\n".join(objects))])


class RandomScenesTest(unittest.TestCase):
    """Fast path against the all-exact path on random scenes full of exact coincidences."""

    def run_seeds(self, seeds, size):
        for seed in seeds:
            rng = random.Random(seed)
            text = random_scene(rng)
            scene = load_text(text)
            depth = (Fraction(2), Fraction(9))
            shade_back = seed % 2 == 1
            self.assertEqual(render(scene, size, size - 1, depth, shade_back),
                             render(scene, size, size - 1, depth, shade_back, exact=True),
                             "seed %d:\n%s" % (seed, text))

    def test_random_scenes(self):
        self.run_seeds(range(6), 6)

    def run_seeds3(self, seeds, size):
        for seed in seeds:
            rng = random.Random(seed)
            text = random_scene3(rng)
            scene = load_text(text)
            depth = (Fraction(2), Fraction(9))
            flags = (seed % 2 == 1, seed % 4 >= 2)   # shade_back, specular_fix
            fast = r2.Renderer(scene, size, size - 1, depth, flags[0], False, flags[1])
            exact = r2.Renderer(scene, size, size - 1, depth, flags[0], True, flags[1])
            self.assertEqual(fast.render(), exact.render(), "seed %d:\n%s" % (seed, text))

    def test_random_scenes_assignment3(self):
        self.run_seeds3(range(6), 6)

    @unittest.skipUnless(FULL, "set RAYTRACER_REF2_FULL=1 for the full checks")
    def test_more_random_scenes(self):
        self.run_seeds(range(6, 200), 8)
        self.run_seeds3(range(6, 100), 8)


@unittest.skipUnless(FULL, "set RAYTRACER_REF2_FULL=1 for the full checks")
class FullTest(unittest.TestCase):
    @unittest.skipUnless(os.path.isdir(conformance2.DEFAULT_DIR), "no shared conformance data")
    def test_course_images_differ_where_float64_does(self):
        results = conformance2.run(conformance2.DEFAULT_DIR)
        got = {name: (count, worst) for name, count, worst, _ in results}
        self.assertEqual(got, CONFORMANCE_COUNTS)

    @unittest.skipUnless(os.path.isdir(CONFORMANCE3_DIR), "no assignment-3 conformance data")
    def test_course_assignment3_images_differ_where_float64_does(self):
        results = conformance2.run(CONFORMANCE3_DIR)
        got = {name: (count, worst) for name, count, worst, _ in results}
        self.assertEqual(got, CONFORMANCE3_COUNTS)

    def test_agrees_with_the_assignment_1_reference(self):
        # Without lights the ambient is 1: assignment-1 scenes render flat, and the two
        # independent exact renderers must give the same bytes on every project and stress
        # scene (far cameras, huge spheres, exact ties, depth bytes on integers).
        with tempfile.TemporaryDirectory() as tmp:
            for directory in ("scenes", os.path.join("tests", "stress", "scenes")):
                with open(os.path.join(ROOT, directory, "manifest.txt")) as f:
                    entries = [line.split() for line in f
                               if line.strip() and not line.startswith("#")]
                for scene, w, h, dmin, dmax in entries:
                    images = []
                    for n, program in enumerate(("reference_renderer.py",
                                                 "reference_renderer2.py")):
                        out = os.path.join(tmp, str(n))
                        subprocess.run([sys.executable, os.path.join(HERE, program),
                                        "-input", os.path.join(ROOT, directory, scene),
                                        "-size", w, h, "-output", out + ".tga",
                                        "-depth", dmin, dmax, out + "_depth.tga"], check=True)
                        images.append([count_diff.read_tga(out + s + ".tga")
                                       for s in ("", "_depth")])
                    self.assertEqual(images[0], images[1], scene)

    def test_exact_path_and_reference_images(self):
        script = os.path.join(ROOT, "tools", "regenerate-references-a2")
        ns = {"__name__": "regenerate", "__file__": script}
        with open(script) as f:
            exec(f.read(), ns)
        with tempfile.TemporaryDirectory() as tmp:
            for job in ns["jobs"]():
                base = job[6]
                out = os.path.join(tmp, "x")
                for extra in ([], ["-exact"]):
                    cmd = [c.replace(base, out) for c in ns["command"](job)] + extra
                    subprocess.run(cmd, cwd=ROOT, check=True)
                    for suffix in ("", "_depth", "_normals"):
                        ref = count_diff.read_tga(os.path.join(ROOT, base + suffix + ".tga"))
                        mine = count_diff.read_tga(out + suffix + ".tga")
                        self.assertEqual(count_diff.count_differences(ref, mine), 0,
                                         base + suffix + " " + " ".join(extra))


if __name__ == "__main__":
    unittest.main()
