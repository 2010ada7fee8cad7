#!/usr/bin/env python3
"""Self-tests of the exact reference renderer (stdlib unittest; pytest runs them too).

    python3 -m unittest discover -s tests/reference -p 'test_*.py'

The conformance test renders the seven course scenes and checks that the
images differ from the course's single-precision sample results at exactly
the pixel counts the conformance README documents: the proof that the
reference is exact.  It is skipped when ../shared/conformance is absent.
"""

import os
import subprocess
import sys
import tempfile
import unittest
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import count_diff  # noqa: E402
import reference_renderer as rr  # noqa: E402

CONFORMANCE = os.path.normpath(os.path.join(ROOT, "..", "shared", "conformance", "assignment1"))
COLOUR_DIFFS = [0, 0, 0, 0, 0, 0, 0]
DEPTH_DIFFS = [8, 16, 0, 16, 14, 0, 0]


class ParseDecimalTest(unittest.TestCase):
    def test_literal_forms_are_exact(self):
        cases = {"0.1": Fraction(1, 10), "-0": 0, ".5": Fraction(1, 2), "5.": 5, "+3": 3,
                 "2.5E-1": Fraction(1, 4), "007e-1": Fraction(7, 10), "1e3": 1000}
        for text, value in cases.items():
            self.assertEqual(rr.parse_decimal(text), value, text)

    def test_non_numbers_are_rejected(self):
        for text in ("nan", "inf", "0x10", "1.2.3", "e5", "", "1e", "--1"):
            self.assertIsNone(rr.parse_decimal(text), text)

    def test_out_of_range_raises(self):
        for text in ("1e999", "1.8e308", "1e-500"):
            with self.assertRaises(ValueError):
                rr.parse_decimal(text)


class FieldSignTest(unittest.TestCase):
    def setUp(self):
        self.q = rr.Field()
        self.r2 = self.q.extend(Fraction(2))        # Q(sqrt 2)
        self.r23 = self.r2.extend(self.r2.rational(3))  # Q(sqrt 2)(sqrt 3)

    def test_sign_rule_cases(self):
        f, F = self.r2, Fraction
        self.assertEqual(f.sign((F(3), F(-2))), 1)    # 3 - 2 sqrt2 > 0
        self.assertEqual(f.sign((F(1), F(-1))), -1)   # 1 - sqrt2 < 0
        self.assertEqual(f.sign((F(0), F(-1))), -1)
        self.assertEqual(f.sign((F(0), F(0))), 0)
        self.assertEqual(f.sign((F(-1), F(-1))), -1)

    def test_zero_radicand(self):
        f = self.q.extend(Fraction(0))
        self.assertEqual(f.sign((Fraction(0), Fraction(5))), 0)
        self.assertEqual(f.sign((Fraction(-1), Fraction(5))), -1)

    def test_exact_zero_in_a_tower(self):
        # sqrt6 - sqrt2 sqrt3 == 0, with sqrt6 written as a square root of an element.
        f = self.r23
        r6 = f.extend(f.rational(6))
        minus_sqrt2_sqrt3 = (self.r2.zero, (Fraction(0), Fraction(-1)))
        x = (minus_sqrt2_sqrt3, f.one)
        self.assertEqual(r6.sign(x), 0)

    def test_negative_radicand_is_refused(self):
        with self.assertRaises(ArithmeticError):
            self.q.extend(Fraction(-1))


class RenderTest(unittest.TestCase):
    def render(self, text, width, height, depth=None, exact=False):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "s.txt")
            with open(path, "w") as f:
                f.write(text)
            scene = rr.load_scene(path)
        return rr.Renderer(scene, width, height, depth, exact_only=exact).render()

    SCENE = """OrthographicCamera { center 0 0 5 direction 0 0 -1 up 0 1 0 size 2 }
Background { color 0.1 0.2 0.3 }
Materials { numMaterials 2 PhongMaterial { diffuseColor 0.9 0.2 0.1 }
                           PhongMaterial { diffuseColor 0.1 0.2 0.9 } }
Group { numObjects 2 MaterialIndex 0 Sphere { center -0.7 -0.6 0 radius 0.5 }
        MaterialIndex 1 Sphere { center -1.3 -1.4 0 radius 0.5 } }
"""

    def test_tangent_centre_hits_and_earlier_sphere_wins_the_tie(self):
        # With the camera moved to (-1, -1), the 1x1 image's only sample, the pixel centre,
        # is (-1, -1): tangent to both spheres at t = 5.
        scene = self.SCENE.replace("center 0 0 5", "center -1 -1 5")
        for exact in (False, True):
            colour, depth = self.render(scene, 1, 1, (Fraction(4), Fraction(8)), exact)
            self.assertEqual(bytes(colour[0]), bytes((25, 51, 229)))  # B,G,R of 0.9 0.2 0.1
            self.assertEqual(depth[0][0], 191)                        # floor(255 * 3/4)

    def test_pixel_centres_are_sampled(self):
        # A 2x2 image of a size-2 screen samples (+-0.5, +-0.5). A sphere of radius 0.5
        # centred on (0.5, -0.5) is hit by the bottom-right pixel alone, at its apex (t = 4.5);
        # a corner sampler would see it at (0, -1) and (0, 0) only on its silhouette.
        scene = ("""OrthographicCamera { center 0 0 5 direction 0 0 -1 up 0 1 0 size 2 }
Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }
Group { numObjects 1 MaterialIndex 0 Sphere { center 0.5 -0.5 0 radius 0.5 } }
""")
        colour, depth = self.render(scene, 2, 2, (Fraction(4), Fraction(5)))
        grey, red = bytes((127, 127, 127)), bytes((0, 0, 255))  # no Background: grey
        self.assertEqual([bytes(colour[0][0:3]), bytes(colour[0][3:6]),
                          bytes(colour[1][0:3]), bytes(colour[1][3:6])], [grey, grey, grey, red])
        self.assertEqual(depth[1][3], 127)  # floor(255 (5 - 4.5) / (5 - 4))

    def test_background_and_depth_zero(self):
        colour, depth = self.render(self.SCENE, 2, 2, (Fraction(4), Fraction(8)))
        # Top-right pixel (i=1, j=1) samples its centre (0.5, 0.5): a miss.
        self.assertEqual(bytes(colour[0][3:6]), bytes((76, 51, 25)))
        self.assertEqual(bytes(depth[0][3:6]), bytes((0, 0, 0)))


@unittest.skipUnless(os.path.isdir(CONFORMANCE), "shared conformance scenes not present")
class ConformanceTest(unittest.TestCase):
    def test_differs_from_sample_results_exactly_where_documented(self):
        with open(os.path.join(CONFORMANCE, "commands.txt")) as f:
            commands = [line.split() for line in f if line.strip()]
        with tempfile.TemporaryDirectory() as tmp:
            for n, words in enumerate(commands):
                args = words[1:]
                inp = args.index("-input") + 1
                out = args.index("-output") + 1
                dep = args.index("-depth") + 3
                sample_colour = os.path.join(CONFORMANCE, args[out])
                sample_depth = os.path.join(CONFORMANCE, args[dep])
                args[inp] = os.path.join(CONFORMANCE, args[inp])
                args[out] = os.path.join(tmp, "c.tga")
                args[dep] = os.path.join(tmp, "d.tga")
                subprocess.run([sys.executable, os.path.join(HERE, "reference_renderer.py")]
                               + args, check=True)
                colour = count_diff.count_differences(count_diff.read_tga(args[out]),
                                                      count_diff.read_tga(sample_colour))
                depth = count_diff.count_differences(count_diff.read_tga(args[dep]),
                                                     count_diff.read_tga(sample_depth))
                self.assertEqual((colour, depth), (COLOUR_DIFFS[n], DEPTH_DIFFS[n]),
                                 "scene %d" % (n + 1))


if __name__ == "__main__":
    unittest.main()
