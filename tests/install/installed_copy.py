"""What the install and package tests check of an installed copy of raytracer."""

import os
import re
import subprocess
import sys
from pathlib import Path


def fail(message):
    print(f"FAILED: {message}")
    sys.exit(1)


def run(exe, args, cwd):
    # Nothing of the build on any path: the copy must find its module by itself. (The
    # sanitizers' settings pass, for a sanitized build: tools/ci-sanitize.)
    env = {"PATH": "/usr/bin:/bin", "LC_ALL": "C"}
    env.update({k: v for k, v in os.environ.items() if k.split("_")[0] in ("ASAN", "LSAN", "UBSAN")})
    return subprocess.run([str(exe)] + args, cwd=cwd, env=env, capture_output=True, text=True, timeout=60)


def check_renders(exe, scene, imgcompare, work):
    """The copy renders a TGA and, through its OpenImageIO module, the same image as a PNG."""
    work.mkdir(parents=True, exist_ok=True)
    for name in ("out.tga", "out.png"):
        done = run(exe, ["-input", str(scene), "-size", "40", "30", "-output", name], work)
        if done.returncode != 0 or not (work / name).is_file():
            fail(f"{exe} -output {name}: exit {done.returncode}: {done.stderr.strip()}")
    same = subprocess.run([str(imgcompare), str(work / "out.tga"), str(work / "out.png")],
                          capture_output=True, text=True)
    if same.returncode != 0:
        fail(f"the installed copy's PNG differs from its TGA: {same.stdout}{same.stderr}")
    version = run(exe, ["-version"], work)
    if version.returncode != 0 or not version.stdout.startswith("raytracer "):
        fail(f"{exe} -version: exit {version.returncode}: {version.stdout!r} {version.stderr!r}")
    print(f"{exe}: out.tga and out.png equal ({same.stdout.strip()}); {version.stdout.splitlines()[0]}")


def listed_flags(exe):
    """The flags -help lists, one per line that starts with two spaces and a dash."""
    done = run(exe, ["-help"], "/")
    if done.returncode != 0:
        fail(f"{exe} -help: exit {done.returncode}")
    flags = re.findall(r"^  (-[a-z_]+)", done.stdout, re.M)
    if len(flags) < 10:
        fail(f"-help lists only {flags}")
    return flags


def documented_flags(page_text):
    """The flags the formatted manual page's OPTIONS section describes (its tagged paragraphs)."""
    options = page_text.split("\nOPTIONS\n", 1)[-1].split("\nSCENE FORMAT\n", 1)[0]
    return set(re.findall(r"^ {7}(-[a-z_]+)", options, re.M)) | set(re.findall(r"^ {7}-[a-z_]+, (-[a-z_]+)", options, re.M))
