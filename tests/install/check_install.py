#!/usr/bin/env python3
"""`cmake --install` into a temporary prefix, then use the installed copy as a user would.

    check_install.py --cmake CMAKE --build BUILD_DIR --imgcompare IMGCOMPARE --scene SCENE [--static-runtime 0|1]

Checks that the prefix holds bin/raytracer, the OpenImageIO module in lib/raytracer/ (with
--static-runtime 1 also raytracer-dynamic, which the static raytracer runs for the module's
formats) and the manual page in share/man/man1/; that the installed raytracer, run from elsewhere with no
RAYTRACER_OIIO_MODULE and nothing on any search path, finds its module and writes a PNG
equal to its TGA; and that the manual page formats without warnings and documents every
flag -help lists.
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

sys.dont_write_bytecode = True
sys.path.insert(0, str(Path(__file__).resolve().parent))
from installed_copy import check_renders, documented_flags, fail, listed_flags  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cmake", required=True)
    parser.add_argument("--build", type=Path, required=True)
    parser.add_argument("--imgcompare", type=Path, required=True)
    parser.add_argument("--scene", type=Path, required=True)
    parser.add_argument("--static-runtime", choices=("0", "1"), default="0",
                        help="1: raytracer is static, and raytracer-dynamic lies beside the module")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="raytracer-install-") as tmp:
        prefix = Path(tmp) / "prefix"
        done = subprocess.run([args.cmake, "--install", str(args.build), "--prefix", str(prefix)],
                              capture_output=True, text=True)
        if done.returncode != 0:
            fail(f"cmake --install failed:\n{done.stdout}{done.stderr}")
        installed = sorted(str(p.relative_to(prefix)) for p in prefix.rglob("*") if not p.is_dir())
        expected = ["bin/raytracer", "lib/raytracer/libraytracer_oiio.so"]
        if args.static_runtime == "1":
            expected.append("lib/raytracer/raytracer-dynamic")
        expected.append("share/man/man1/raytracer.1.gz")
        if installed != expected:
            fail(f"installed {installed}, expected {expected}")
        print("installed: " + ", ".join(installed))

        check_renders(prefix / "bin" / "raytracer", args.scene, args.imgcompare, Path(tmp) / "work")

        page = prefix / "share/man/man1/raytracer.1.gz"
        env = dict(os.environ, MANWIDTH="80", LC_ALL="C.UTF-8")
        shown = subprocess.run(["man", "--warnings=all", "-l", str(page)], capture_output=True, text=True, env=env)
        if shown.returncode != 0 or shown.stderr:
            fail(f"man -l {page}: exit {shown.returncode}, warnings:\n{shown.stderr}")
        for section in ("NAME", "SYNOPSIS", "OPTIONS", "SCENE FORMAT", "EXIT STATUS", "EXAMPLES"):
            if not re.search(rf"^{section}$", shown.stdout, re.M):
                fail(f"the manual page has no {section} section")
        flags = listed_flags(prefix / "bin" / "raytracer")
        missing = [f for f in flags if f not in documented_flags(shown.stdout)]
        if missing:
            fail(f"-help lists {missing}, which the manual page's OPTIONS do not describe")
        print(f"manual page: formats without warnings, describes all {len(flags)} flags: {' '.join(flags)}")
    print("PASSED")


if __name__ == "__main__":
    main()
