#!/usr/bin/env python3
"""Render every command of the course's assignment-2 commands.txt with the exact reference
renderer and compare each image with the official one.

    conformance2.py [--only NAME] [CONFORMANCE_DIR]

Prints one line per image: name, differing pixels, largest difference in one channel.
The commands name files relative to the conformance folder; they are run there as
written, with every output redirected to a temporary directory.
"""

import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import count_diff  # noqa: E402

DEFAULT_DIR = os.path.normpath(os.path.join(
    os.environ.get("RAYTRACER_SHARED_DIR", os.path.join(ROOT, "..", "shared")),
    "conformance", "assignment2"))
OUTPUT_FLAGS = {"-output": 1, "-normals": 1, "-depth": 3}


def max_channel_difference(a, b):
    worst = 0
    for ra, rb in zip(a[2], b[2]):
        if ra != rb:
            worst = max(worst, max(abs(x - y) for x, y in zip(ra, rb)))
    return worst


def commands(directory):
    """The folder's commands, and for each output with an official `<name>_fix.tga` beside
    it (assignment 3's specular lobe fix) the same command with -specular_fix."""
    with open(os.path.join(directory, "commands.txt")) as f:
        result = [line.split()[1:] for line in f if line.strip()]
    for args in list(result):
        k = args.index("-output") + 1
        fixed = os.path.splitext(args[k])[0] + "_fix.tga"
        if os.path.exists(os.path.join(directory, fixed)):
            result.append(args[:k] + [fixed] + args[k + 1:] + ["-specular_fix"])
    return result


def run(directory, only=None):
    """[(image name, differing pixels, largest channel difference, seconds)]."""
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for args in commands(directory):
            images = []
            args = list(args)
            for flag, n in OUTPUT_FLAGS.items():
                if flag in args:
                    k = args.index(flag) + n
                    images.append(args[k])
                    args[k] = os.path.join(tmp, args[k])
            if only and not any(only in name for name in images):
                continue
            start = time.time()
            subprocess.run([sys.executable, os.path.join(HERE, "reference_renderer2.py")]
                           + args, check=True, cwd=directory)
            seconds = time.time() - start
            for name in images:
                mine = count_diff.read_tga(os.path.join(tmp, name))
                official = count_diff.read_tga(os.path.join(directory, name))
                results.append((os.path.splitext(name)[0],
                                count_diff.count_differences(mine, official),
                                max_channel_difference(mine, official), seconds))
    return results


def main(argv):
    only = None
    if argv[:1] == ["--only"]:
        only, argv = argv[1], argv[2:]
    directory = argv[0] if argv else DEFAULT_DIR
    for name, count, worst, seconds in run(directory, only):
        print("%-22s %6d %3d   (%.1f s)" % (name, count, worst, seconds), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
