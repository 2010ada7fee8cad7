#!/usr/bin/env python3
"""Runs one sample command line of a course assignment page exactly as printed (in a scratch
directory, with the scene and mesh names resolved in the assignment's folder) and compares
every image it names with the course's official one through imgcompare (OpenImageIO),
expecting exactly the number of differing pixels that expected.txt gives for it, each by at
most --max-error steps per channel.

  check_command.py --raytracer R --imgcompare C --folder DIR --line N --expected FILE
                   [--extra FLAG] [--suffix S]

--extra adds a flag to the command (-specular_fix), --suffix renames the images it writes
and compares (output3_09.tga becomes output3_09_fix.tga).
"""
import argparse
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

IMAGE_FLAGS = {"-output": 1, "-normals": 1, "-depth": 3}  # the image name is the last value


def expected_counts(path):
    counts = {}
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            if line:
                counts[line[0]] = int(line[1])
    return counts


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--raytracer", required=True)
    p.add_argument("--imgcompare", required=True)
    p.add_argument("--folder", required=True)
    p.add_argument("--line", type=int, required=True, help="1-based line of commands.txt")
    p.add_argument("--expected", required=True)
    p.add_argument("--max-error", type=int, default=1)
    p.add_argument("--extra", action="append", default=[])
    p.add_argument("--suffix", default="")
    a = p.parse_args()

    with open(os.path.join(a.folder, "commands.txt")) as f:
        commands = [line.strip() for line in f if line.strip()]
    words = shlex.split(commands[a.line - 1])
    counts = expected_counts(a.expected)
    images = []
    for i, w in enumerate(words):
        if w in IMAGE_FLAGS:
            j = i + IMAGE_FLAGS[w]
            stem, ext = os.path.splitext(words[j])
            words[j] = stem + a.suffix + ext
            images.append(words[j])
    words += a.extra
    with tempfile.TemporaryDirectory() as tmp:
        # The page's commands name the scene and its meshes by bare names: run them where
        # those resolve (copies in the scratch directory), and write the images there.
        for name in os.listdir(a.folder):
            if name.endswith((".txt", ".obj")):
                shutil.copy(os.path.join(a.folder, name), tmp)
        cmd = [a.raytracer] + words[1:]
        run = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=600)
        print("$ " + " ".join(words))
        if run.returncode != 0:
            print("render failed:", run.stderr, sep="\n")
            return 1
        ok = True
        for image in images:
            expect = counts.get(image)
            if expect is None:
                print(f"{image}: no expected count in {a.expected}")
                ok = False
                continue
            cmp = subprocess.run([a.imgcompare, "--expect", str(expect), os.path.join(tmp, image),
                                  os.path.join(a.folder, image)], capture_output=True, text=True)
            out = cmp.stdout.strip()
            print(f"{image}: {out} (expected {expect} differing) {cmp.stderr.strip()}")
            if cmp.returncode != 0:
                ok = False
            for field in out.split():
                if field.startswith("max_channel_error=") and int(field.split("=")[1]) > a.max_error:
                    print(f"{image}: a pixel differs by more than {a.max_error}")
                    ok = False
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
