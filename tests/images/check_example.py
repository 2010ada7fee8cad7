#!/usr/bin/env python3
"""Renders an example scene (colour, depth and normals, 96x72) with 1 and with 3 threads and
checks that both runs succeed, write the same bytes, and draw more than the background.

  check_example.py RAYTRACER SCENE
"""
import os
import subprocess
import sys
import tempfile


def main():
    raytracer, scene = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        images = []
        for threads in ("1", "3"):
            names = [os.path.join(tmp, f"{kind}{threads}.tga") for kind in ("c", "d", "n")]
            run = subprocess.run([raytracer, "-input", scene, "-size", "96", "72", "-output", names[0],
                                  "-depth", "5", "30", names[1], "-normals", names[2], "-threads", threads],
                                 capture_output=True, text=True, timeout=300)
            if run.returncode != 0:
                print(f"render failed ({threads} threads): {run.stderr}")
                return 1
            images.append([open(n, "rb").read() for n in names])
        if images[0] != images[1]:
            print("the images differ between 1 and 3 threads")
            return 1
        colour = images[0][0][18:]
        pixels = {colour[k:k + 3] for k in range(0, len(colour), 3)}
        if len(pixels) < 10:
            print(f"the colour image has only {len(pixels)} distinct colours")
            return 1
        print(f"ok: {len(pixels)} distinct colours, the same with 1 and 3 threads")
        return 0


if __name__ == "__main__":
    sys.exit(main())
