#!/usr/bin/env python3
"""Renders one line of tests/reference/scenes2/manifest.txt (colour, depth and normals) and
compares each image with the independent reference renderer's in reference_images/a2/,
expecting exactly the differing pixels reference2_expected.txt gives (0 unless stated, each
by one step at most unless a third column states another largest difference: the decisions
this renderer does not make exactly yet).

  check_reference2.py --raytracer R --imgcompare C --line N
"""
import argparse
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENES = os.path.join(ROOT, "tests", "reference", "scenes2")
REFS = os.path.join(ROOT, "reference_images", "a2")
EXPECTED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference2_expected.txt")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--raytracer", required=True)
    p.add_argument("--imgcompare", required=True)
    p.add_argument("--line", type=int, required=True, help="1-based, among the manifest's entries")
    a = p.parse_args()
    with open(os.path.join(SCENES, "manifest.txt")) as f:
        entries = [line.split() for line in f if line.strip() and not line.startswith("#")]
    scene, w, h, dmin, dmax, *flags = entries[a.line - 1]
    base = "%s_%sx%s%s" % (os.path.splitext(scene)[0], w, h,
                           "".join("_" + f[1:] for f in ("-shade_back", "-specular_fix") if f in flags))
    expected = {}
    with open(EXPECTED) as f:
        for line in f:
            fields = line.split("#", 1)[0].split()
            if fields:
                expected[fields[0]] = (int(fields[1]), int(fields[2]) if len(fields) > 2 else 1)
    with tempfile.TemporaryDirectory() as tmp:
        out = {k: os.path.join(tmp, base + k + ".tga") for k in ("", "_depth", "_normals")}
        cmd = [a.raytracer, "-input", os.path.join(SCENES, scene), "-size", w, h, "-output", out[""],
               "-depth", dmin, dmax, out["_depth"], "-normals", out["_normals"], *flags]
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        if run.returncode != 0:
            print("render failed:", " ".join(cmd), run.stderr, sep="\n")
            return 1
        ok = True
        for kind, path in out.items():
            name = base + kind + ".tga"
            expect, largest = expected.get(name, (0, 0))
            cmp = subprocess.run([a.imgcompare, "--expect", str(expect), path, os.path.join(REFS, name)],
                                 capture_output=True, text=True)
            print(f"{name}: {cmp.stdout.strip()} (expected {expect}) {cmp.stderr.strip()}")
            ok = ok and cmp.returncode == 0
            if expect and f"max_channel_error={largest} " not in cmp.stdout + " ":
                print(f"{name}: the largest difference is not {largest}")
                ok = False
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
