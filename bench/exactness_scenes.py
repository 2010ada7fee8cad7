"""Scenes whose image is ordinary but where double precision cannot decide ("Exactness must
cost little where doubles cannot decide"). Each pathological scene comes with its yardstick,
a scene of the same size that doubles decide; bench/run.py --exactness times the pairs side
by side. Small and seeded: the files are written at benchmark time, never committed.

  far_axis_<d>     300 random spheres, an axis-aligned orthographic camera d units back along
                   its axis (d = 10: the yardstick). The image does not depend on d; the depth
                   range is shifted with it, so the depth image does not either.
  far_oblique_<d>  the same with an oblique camera (direction (-1,-1,-1), irrational basis),
                   moved back along its axis by d / sqrt(3) per coordinate (rounded).
  shells_inseparable  400 concentric spheres with radii 1 + k 10^-20: every pixel of the disc
                   meets 400 spheres at depths no double tells apart.
  shells_separated    the same 400 spheres with radii 1 + k / 400 (the yardstick).
  equal_spelled_apart 150 random spheres, each written twice with the same value spelled
                   differently (2 and 2.0, 0 and -0 and 0e5, 1.5 and 15e-1).
  equal_duplicated    the same with the second copy written as the first (the yardstick).

write_exactness(outdir, seed) writes them and returns [(name, path, W, H, dmin, dmax,
yardstick)], dmin and dmax as exact decimal strings; yardstick is the name of the case it is
measured against (None for a yardstick).
"""

import math
import os
import random

SIZE = 200  # image size: the course's

MATERIALS = [(0.9, 0.1, 0.1), (0.1, 0.8, 0.2), (0.2, 0.3, 0.95), (0.95, 0.85, 0.1),
             (0.7, 0.2, 0.8), (0.1, 0.75, 0.8), (1.0, 1.0, 1.0), (0.55, 0.35, 0.15)]


def header(center, direction, up, size, materials=MATERIALS):
    out = ["OrthographicCamera {\n    center %s\n    direction %s\n    up %s\n    size %s\n}\n\n"
           % (center, direction, up, size),
           "Background { color 0.1 0.1 0.15 }\n\n",
           "Materials {\n    numMaterials %d\n" % len(materials)]
    for m in materials:
        out.append("    PhongMaterial { diffuseColor %g %g %g }\n" % m)
    out.append("}\n\n")
    return "".join(out)


def random_spheres(rng, n, half):
    """n spheres in [-half, half]^3 as decimal strings (x, y, z, r, material)."""
    out = []
    for _ in range(n):
        x, y, z = ("%.4f" % ((2 * rng.random() - 1) * half) for _ in range(3))
        r = "%.4f" % (half * (0.08 + 0.12 * rng.random()))
        out.append((x, y, z, r, rng.randrange(len(MATERIALS))))
    return out


def group_text(spheres):
    lines = ["Group {\n    numObjects %d\n" % len(spheres)]
    for x, y, z, r, m in spheres:
        lines.append("    MaterialIndex %d\n    Sphere { center %s %s %s radius %s }\n"
                     % (m, x, y, z, r))
    lines.append("}\n")
    return "".join(lines)


def write(path, text):
    with open(path, "w", newline="\n") as f:
        f.write(text)


def far_cases(outdir, seed):
    """The same 300 spheres from 10 and from far away, axis-aligned and oblique."""
    spheres = random_spheres(random.Random(seed), 300, 5.0)
    body = group_text(spheres)
    cases = []
    for d in (10, 10 ** 14, 10 ** 18, 10 ** 99):
        name = "far_axis_%s" % ("near" if d == 10 else "1e%d" % (len(str(d)) - 1))
        path = os.path.join(outdir, name + ".txt")
        write(path, header("0 0 %d" % d, "0 0 -1", "0 1 0", "12") + body)
        # t = d - z for z in [-6, 6]: the range moves with the camera.
        cases.append((name, path, SIZE, SIZE, str(d - 6), str(d + 6),
                      None if d == 10 else "far_axis_near"))
    for d in (10, 10 ** 18, 10 ** 99):
        name = "far_oblique_%s" % ("near" if d == 10 else "1e%d" % (len(str(d)) - 1))
        path = os.path.join(outdir, name + ".txt")
        k = (d * 577350269) // 1000000000  # about d / sqrt(3): the distance is k sqrt(3)
        write(path, header("%d %d %d" % (k, k, k), "-1 -1 -1", "0 1 0", "14") + body)
        # t = (k (1,1,1) - c) . (1,1,1) / sqrt(3) = k sqrt(3) - (cx + cy + cz) / sqrt(3),
        # within k sqrt(3) -+ 10 (sqrt(3) 6.2 < 10.8): a range of whole numbers around it.
        t0 = math.isqrt(3 * k * k)  # floor(k sqrt(3))
        cases.append((name, path, SIZE, SIZE, str(t0 - 12), str(t0 + 12),
                      None if d == 10 else "far_oblique_near"))
    return cases


def shell_cases(outdir):
    cases = []
    for name, radius in (("shells_inseparable", lambda k: "1.%s" % ("%020d" % k)),
                         ("shells_separated", lambda k: "%.4f" % (1 + k / 400.0))):
        spheres = [("0.25", "-0.125", "0.5", radius(k), k % len(MATERIALS))
                   for k in range(400, 0, -1)]  # largest first, as one would write them
        path = os.path.join(outdir, name + ".txt")
        write(path, header("0 0 10", "0 0 -1", "0 1 0", "4.5") + group_text(spheres))
        cases.append((name, path, SIZE, SIZE, "7", "10",
                      "shells_separated" if name == "shells_inseparable" else None))
    return cases


def respell(s, rng):
    """The same decimal value written another way."""
    negative = s.startswith("-")
    digits = s.lstrip("-")
    if float(digits) == 0:
        return rng.choice(["0.0", "-0", "0e5", "-0.000", "+0"])
    whole, _, frac = digits.partition(".")
    frac = frac.rstrip("0")
    mantissa = (whole + frac).lstrip("0") or "0"
    form = rng.randrange(3)
    if form == 0:
        text = digits + "000"  # trailing zeros
    elif form == 1:
        text = "%se-%d" % (mantissa, len(frac))  # 1.5 -> 15e-1
    else:
        text = "0%s%se0" % (digits, "0" if "." in digits else ".0")  # leading, trailing zeros
    return ("-" if negative else "") + text


def equal_cases(outdir, seed):
    rng = random.Random(seed)
    spheres = random_spheres(rng, 150, 5.0)
    # Some coordinates zero, as written: 0 in one copy, 0.0 or -0 in the other.
    spheres = [(x, "0" if i % 5 == 0 else y, z, r, m) for i, (x, y, z, r, m) in enumerate(spheres)]
    apart, duplicated = [], []
    for x, y, z, r, m in spheres:
        apart += [(x, y, z, r, m), (respell(x, rng), respell(y, rng), respell(z, rng),
                                    respell(r, rng), (m + 1) % len(MATERIALS))]
        duplicated += [(x, y, z, r, m), (x, y, z, r, (m + 1) % len(MATERIALS))]
    cases = []
    for name, body in (("equal_spelled_apart", apart), ("equal_duplicated", duplicated)):
        path = os.path.join(outdir, name + ".txt")
        write(path, header("0 0 10", "0 0 -1", "0 1 0", "12") + group_text(body))
        cases.append((name, path, SIZE, SIZE, "4", "16",
                      "equal_duplicated" if name == "equal_spelled_apart" else None))
    return cases


def write_exactness(outdir, seed):
    os.makedirs(outdir, exist_ok=True)
    return far_cases(outdir, seed) + shell_cases(outdir) + equal_cases(outdir, seed + 1)


if __name__ == "__main__":
    import sys
    for row in write_exactness(sys.argv[1] if len(sys.argv) > 1 else "bench/out/exactness", 6837):
        print(*row)
