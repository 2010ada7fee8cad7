#!/usr/bin/env python3
"""Renders one scene with the real raytracer and compares both images with their references
through imgcompare (OpenImageIO), expecting an exact number of differing pixels (0 unless
the reference is known to be wrong at some pixels, as the course's sample results are).

  check_render.py --raytracer R --imgcompare C --scene S --size W H --depth DMIN DMAX
                  --ref-color A.tga --ref-depth B.tga [--expect-color N] [--expect-depth M]
                  [--extra-args ...]
"""
import argparse
import os
import subprocess
import sys
import tempfile


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--raytracer", required=True)
    p.add_argument("--imgcompare", required=True)
    p.add_argument("--scene", required=True)
    p.add_argument("--size", nargs=2, required=True)
    p.add_argument("--depth", nargs=2, required=True)
    p.add_argument("--ref-color", required=True)
    p.add_argument("--ref-depth", required=True)
    p.add_argument("--expect-color", type=int, default=0)
    p.add_argument("--expect-depth", type=int, default=0)
    p.add_argument("--extra-args", nargs=argparse.REMAINDER, default=[])
    a = p.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        color = os.path.join(tmp, "color.tga")
        depth = os.path.join(tmp, "depth.tga")
        cmd = [a.raytracer, "-input", a.scene, "-size", *a.size, "-output", color,
               "-depth", *a.depth, depth, *a.extra_args]
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        if run.returncode != 0:
            print("render failed:", " ".join(cmd), run.stderr, sep="\n")
            return 1
        ok = True
        for name, got, ref, expect in (("colour", color, a.ref_color, a.expect_color),
                                       ("depth", depth, a.ref_depth, a.expect_depth)):
            keep = os.path.join(os.getcwd(), os.path.basename(ref) + ".diff.png")
            cmp = subprocess.run([a.imgcompare, "--expect", str(expect), "--diff", keep, got, ref],
                                 capture_output=True, text=True)
            print(f"{name}: {cmp.stdout.strip()} (expected {expect} differing) {cmp.stderr.strip()}")
            if cmp.returncode != 0:
                ok = False
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
