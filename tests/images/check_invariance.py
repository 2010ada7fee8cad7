#!/usr/bin/env python3
"""Renders every scene of scenes/manifest.txt with 1, 2 and 7 threads: the TGA files must be
byte-identical. Then renders one scene to PNG through the OpenImageIO module: it must show
the same pixels as the TGA."""
import os
import subprocess
import sys
import tempfile


def render(raytracer, scene, w, h, dmin, dmax, color, depth, *extra):
    cmd = [raytracer, "-input", scene, "-size", w, h, "-output", color,
           "-depth", dmin, dmax, depth, *extra]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")


def main():
    raytracer, imgcompare, scenes = sys.argv[1:4]
    failures = 0
    with tempfile.TemporaryDirectory() as tmp, open(os.path.join(scenes, "manifest.txt")) as m:
        entries = [l.split() for l in m if l.strip() and not l.startswith("#")]
        for file, w, h, dmin, dmax in entries:
            outputs = []
            for threads in ("1", "2", "7"):
                c = os.path.join(tmp, f"c{threads}.tga")
                d = os.path.join(tmp, f"d{threads}.tga")
                render(raytracer, os.path.join(scenes, file), w, h, dmin, dmax, c, d,
                       "-threads", threads)
                outputs.append((open(c, "rb").read(), open(d, "rb").read()))
            same = all(o == outputs[0] for o in outputs)
            print(f"{file}: {'identical' if same else 'DIFFERENT'} with 1, 2 and 7 threads")
            failures += not same
        file, w, h, dmin, dmax = entries[0]
        png, tga = os.path.join(tmp, "c.png"), os.path.join(tmp, "c.tga")
        render(raytracer, os.path.join(scenes, file), w, h, dmin, dmax, png,
               os.path.join(tmp, "d.tga"))
        render(raytracer, os.path.join(scenes, file), w, h, dmin, dmax, tga,
               os.path.join(tmp, "d.tga"))
        cmp = subprocess.run([imgcompare, png, tga], capture_output=True, text=True)
        print(f"PNG through OpenImageIO against TGA: {cmp.stdout.strip()}{cmp.stderr.strip()}")
        failures += cmp.returncode != 0
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
