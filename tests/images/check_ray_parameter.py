#!/usr/bin/env python3
"""-t writes the exact t of each visible hit, rounded once to a 32-bit float, in a channel Z.

    check_ray_parameter.py RAYTRACER IMGDUMP

A sphere of radius r at the origin under an orthographic camera at z = 10 looking down -z
(size 4): a ray from (x, y, 10) hits it at t = 10 - sqrt(r^2 - x^2 - y^2). Radii near 1 put
the t on the axis on and just beside a midpoint between two floats. Renders 4x4, 5x5 and 9x7 with
-t t.exr (and .tif), reads the file back through OpenImageIO (imgdump) and checks: one
channel, named Z, of 32-bit floats; +inf exactly where the colour image shows the background;
every other value the float nearest to the exact t (checked in rationals, ties to even); the
depth byte (-depth 9 10) equal to int(255 (10 - t)) of the same exact t. Where a pixel
samples the screen (its corner or its centre) is read off the image itself: one of the two
must explain every pixel of it. With either, some image of each radius has a sample on the
axis, and its t is checked against the float worked out by hand.
"""
import struct
import subprocess
import sys
import tempfile
from fractions import Fraction
from math import isqrt
from pathlib import Path

SCENE = """OrthographicCamera {{ center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }}
Background {{ color 0 0 0 }}
Materials {{ numMaterials 1 PhongMaterial {{ diffuseColor 1 0 0 }} }}
Group {{ numObjects 1 MaterialIndex 0 Sphere {{ center 0 0 0 radius {radius} }} }}
"""

# The radius, and the t on the axis: 1 gives 9. 1 - 2^-21 puts the axis' t = 9 + 2^-21 exactly
# halfway between the floats 9 and 9 + 2^-20 (a tie: the even 9); 2^-21 + 10^-21 less puts
# it just above halfway, which the double nearest t cannot see: only the exact t rounds it up.
RADII = (("1", 9.0), ("0.999999523162841796875", 9.0), ("0.999999523162841796874", 9.0 + 2 ** -20))


def fail(message):
    print(f"FAILED: {message}")
    sys.exit(1)


def float_bits(f):
    return struct.unpack("<I", struct.pack("<f", f))[0]


def float_from_bits(b):
    return struct.unpack("<f", struct.pack("<I", b))[0]


def neighbours(f):
    """The floats just below and just above a positive finite float f."""
    b = float_bits(f)
    return float_from_bits(b - 1), float_from_bits(b + 1)


def compare_t(g, m):
    """sign(T - m) for T = 10 - sqrt(g), in exact rationals."""
    a = 10 - m  # T < m  <=>  a < sqrt(g)
    if a < 0:
        return -1
    return (a * a < g) * -1 + (a * a > g) * 1  # a^2 < g: T < m; a^2 > g: T > m


def is_nearest_float(f, g):
    """f is the float nearest T = 10 - sqrt(g), ties to even."""
    below, above = neighbours(f)
    low, high = (Fraction(below) + Fraction(f)) / 2, (Fraction(f) + Fraction(above)) / 2
    even = float_bits(f) % 2 == 0
    lo_side, hi_side = compare_t(g, low), compare_t(g, high)
    return (lo_side > 0 or (lo_side == 0 and even)) and (hi_side < 0 or (hi_side == 0 and even))


def read_tga(path):
    data = Path(path).read_bytes()
    w, h = data[12] | data[13] << 8, data[14] | data[15] << 8
    px = data[18:]
    return [[tuple(px[3 * (r * w + i):3 * (r * w + i) + 3]) for i in range(w)] for r in range(h)]


def dump(imgdump, path):
    out = subprocess.run([imgdump, path], capture_output=True, text=True, check=True).stdout.splitlines()
    header = dict(field.split("=", 1) for field in out[0].split())
    return header, [float.fromhex(line) for line in out[1:]]


def axis_pixels(w, h, offset):
    """Which pixels (rows from the top) sample the screen's centre, x = y = 1/2."""
    s = max(w, h)
    return [(i + offset + Fraction(s - w, 2)) / s == Fraction(1, 2) and
            (h - 1 - r + offset + Fraction(s - h, 2)) / s == Fraction(1, 2) for r in range(h) for i in range(w)]


def check_radius(raytracer, imgdump, tmp, radius, axis_t):
    on_axis = []
    (tmp / "s.txt").write_text(SCENE.format(radius=radius))
    r2 = Fraction(radius) ** 2
    for w, h, ext in ((4, 4, "exr"), (5, 5, "exr"), (9, 7, "tif")):
        name = f"t.{ext}"
        run = subprocess.run([raytracer, "-input", "s.txt", "-size", str(w), str(h), "-output", "c.tga",
                              "-depth", "9", "10", "d.tga", "-t", name], cwd=tmp, capture_output=True, text=True)
        if run.returncode != 0 or run.stdout or run.stderr:
            fail(f"{w}x{h} -t {name}: exit {run.returncode}, {run.stdout!r} {run.stderr!r}")
        header, values = dump(imgdump, str(tmp / name))
        expected = {"width": str(w), "height": str(h), "channels": "1", "format": "float"}
        if ext == "exr":
            expected["names"] = "Z"  # TIFF keeps no channel names
        if any(header.get(k) != v for k, v in expected.items()):
            fail(f"{name}: {header}, expected {expected}")
        colour, depth = read_tga(tmp / "c.tga"), read_tga(tmp / "d.tga")
        explained = None
        for offset in (Fraction(0), Fraction(1, 2)):  # the pixel's corner, or its centre
            problems = []
            for r in range(h):
                for i in range(w):
                    t = values[r * w + i]
                    s = max(w, h)
                    x = 4 * ((i + offset + Fraction(s - w, 2)) / s - Fraction(1, 2))
                    y = 4 * ((h - 1 - r + offset + Fraction(s - h, 2)) / s - Fraction(1, 2))
                    g = r2 - x * x - y * y
                    hit = colour[r][i] != (0, 0, 0)
                    if (t == float("inf")) == hit or (g >= 0) != hit:
                        problems.append(f"pixel ({i},{r}) t={t} colour {colour[r][i]}")
                    elif hit and not is_nearest_float(t, g):
                        problems.append(f"pixel ({i},{r}): t={t.hex()} is not the float nearest 10 - sqrt({g})")
                    elif hit and depth[r][i][0] != min(255, isqrt(int(255 * 255 * g))):
                        problems.append(f"pixel ({i},{r}): depth byte {depth[r][i][0]}, t={t}")
                    elif not hit and depth[r][i][0] != 0:
                        problems.append(f"pixel ({i},{r}): background depth byte {depth[r][i][0]}")
            if not problems:
                explained = offset
                break
            if offset:
                fail(f"{w}x{h}: no sampling explains the image; with pixel centres: {problems[:5]}")
        hits = [t for t in values if t != float("inf")]
        on_axis += [t for (t, axis) in zip(values, axis_pixels(w, h, explained)) if axis]
        print(f"radius {radius}, {w}x{h} {name}: channel {header.get('names')}, {header['format']}, {len(hits)} hits, "
              f"{len(values) - len(hits)} inf; every value the nearest float to the exact t "
              f"(samples at pixel {'corners' if explained == 0 else 'centres'}); depth bytes agree")
    if not on_axis:
        fail(f"radius {radius}: no sample on the axis in any of the images")
    if any(t != axis_t for t in on_axis):
        fail(f"radius {radius}: t on the axis {[t.hex() for t in on_axis]}, expected {axis_t.hex()}")


def main():
    raytracer, imgdump = (str(Path(p).resolve()) for p in sys.argv[1:3])
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for radius, axis_t in RADII:
            check_radius(raytracer, imgdump, tmp, radius, axis_t)
    print("PASSED")


if __name__ == "__main__":
    main()
