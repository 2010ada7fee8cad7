#!/usr/bin/env python3
"""-diff compares the rendered colour image with a reference and says where and how much.

    check_diff.py RAYTRACER IMGDUMP SCENE

Renders SCENE (24x16) as the reference, in TGA and in PNG (read through OpenImageIO), and
checks: against either, 0 pixels differ and the picture is all grey; against a copy with
known pixels changed (by 1, by 7 in one channel, by 200), exactly those are counted, the
largest difference is reported, and exactly those pixels of the picture are coloured, the
others dim greys. Exit 0 in every case, the line on stdout, nothing on stderr.
"""
import subprocess
import sys
import tempfile
from pathlib import Path

W, H = 24, 16


def fail(message):
    print(f"FAILED: {message}")
    sys.exit(1)


def diff(raytracer, imgdump, scene, reference, tmp):
    run = subprocess.run([raytracer, "-input", scene, "-size", str(W), str(H), "-diff", reference, "diff.png"],
                         cwd=tmp, capture_output=True, text=True)
    if run.returncode != 0 or run.stderr:
        fail(f"-diff {reference}: exit {run.returncode}, stderr {run.stderr!r}")
    out = subprocess.run([imgdump, str(tmp / "diff.png")], capture_output=True, text=True, check=True).stdout
    lines = out.splitlines()
    if not lines[0].startswith(f"width={W} height={H} channels=3"):
        fail(f"diff.png: {lines[0]}")
    picture = [tuple(round(float.fromhex(v) * 255) for v in line.split()) for line in lines[1:]]
    return run.stdout, picture


def check_picture(picture, changed):
    for p, (r, g, b) in enumerate(picture):
        grey = r == g == b and r < 100
        if (p in changed) == grey:
            fail(f"diff.png pixel {p} (x {p % W}, y {p // W}) is {(r, g, b)}, "
                 f"{'changed' if p in changed else 'unchanged'}")


def main():
    raytracer, imgdump, scene = (str(Path(p).resolve()) for p in sys.argv[1:4])
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for ref in ("ref.tga", "ref.png"):
            subprocess.run([raytracer, "-input", scene, "-size", str(W), str(H), "-output", ref], cwd=tmp, check=True)
            line, picture = diff(raytracer, imgdump, scene, ref, tmp)
            if line != f"diff: 0 of {W * H} pixels differ, largest difference 0 (of 255)\n":
                fail(f"against its own render ({ref}): {line!r}")
            check_picture(picture, set())
            print(f"{ref}: {line.strip()}; the picture is all grey")

        tga = bytearray((tmp / "ref.tga").read_bytes())
        # TGA pixels are B, G, R from the top row, after an 18-byte header.
        changes = {5: (0, 1), 3 * W + 7: (1, 7), 9 * W + 20: (2, 200), 15 * W + 23: (0, 200)}
        for pixel, (channel, delta) in changes.items():
            at = 18 + 3 * pixel + channel
            tga[at] = tga[at] + delta if tga[at] + delta <= 255 else tga[at] - delta
        (tmp / "changed.tga").write_bytes(bytes(tga))
        line, picture = diff(raytracer, imgdump, scene, "changed.tga", tmp)
        if line != f"diff: 4 of {W * H} pixels differ, largest difference 200 (of 255)\n":
            fail(f"against 4 changed pixels: {line!r}")
        check_picture(picture, set(changes))
        small, large = picture[5], picture[9 * W + 20]
        if not (small[2] > small[0] and large[0] > large[2]):
            fail(f"a difference of 1 shows as {small}, of 200 as {large}: expected blue, then red")
        print(f"changed.tga: {line.strip()}; exactly those pixels coloured (1 as {small}, 200 as {large})")
    print("PASSED")


if __name__ == "__main__":
    main()
