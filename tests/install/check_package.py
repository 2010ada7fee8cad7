#!/usr/bin/env python3
"""`cpack -G DEB` into a temporary folder, then inspect the package with dpkg-deb.

    check_package.py --cpack CPACK --build BUILD_DIR --imgcompare IMGCOMPARE --scene SCENE [--static-runtime 0|1]

Checks the package's name and Depends (the Debian runtime packages dpkg-shlibdeps finds:
libc6, and for the module OpenImageIO's library package and libstdc++; with
--static-runtime, not GMP, which is then linked into the renderer), that it holds exactly the renderer, the module and the manual
page under /usr, and that the renderer unpacked from it finds its module and writes a PNG.
(Installing it with apt-get is left to a person: a test must not change the machine.)
"""

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

sys.dont_write_bytecode = True
sys.path.insert(0, str(Path(__file__).resolve().parent))
from installed_copy import check_renders, fail  # noqa: E402


def dpkg_deb(*args):
    done = subprocess.run(["dpkg-deb", *args], capture_output=True, text=True)
    if done.returncode != 0:
        fail(f"dpkg-deb {' '.join(args)}: {done.stderr}")
    return done.stdout


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cpack", required=True)
    parser.add_argument("--build", type=Path, required=True)
    parser.add_argument("--imgcompare", type=Path, required=True)
    parser.add_argument("--scene", type=Path, required=True)
    parser.add_argument("--static-runtime", choices=("0", "1"), default="0",
                        help="1: GMP is linked into the renderer, so Depends must not name it")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="raytracer-deb-") as tmp:
        out = Path(tmp)
        done = subprocess.run([args.cpack, "-G", "DEB", "--config", str(args.build / "CPackConfig.cmake"),
                               "-B", str(out)], capture_output=True, text=True)
        debs = sorted(out.glob("raytracer_*.deb"))
        if done.returncode != 0 or len(debs) != 1:
            fail(f"cpack -G DEB: exit {done.returncode}, made {debs}:\n{done.stdout}{done.stderr}")
        deb = debs[0]
        print(f"built {deb.name}")

        fields = {f: dpkg_deb("-f", str(deb), f).strip() for f in ("Package", "Version", "Architecture", "Depends")}
        if fields["Package"] != "raytracer":
            fail(f"Package: {fields['Package']}")
        depends = [d.strip().split(" ")[0] for d in fields["Depends"].split(",")]
        for needed in ("libc6", "libstdc++6"):
            if needed not in depends:
                fail(f"Depends: {fields['Depends']} lacks {needed}")
        if not any(re.fullmatch(r"libopenimageio\d+(\.\d+)*", d) for d in depends):
            fail(f"Depends: {fields['Depends']} lacks OpenImageIO's runtime package")
        if args.static_runtime == "1" and any(d.startswith("libgmp") for d in depends):
            fail(f"Depends: {fields['Depends']} names GMP, which the renderer links statically")
        print("control: " + ", ".join(f"{k}: {v}" for k, v in fields.items()))

        listing = dpkg_deb("-c", str(deb))
        files = sorted(line.split()[-1] for line in listing.splitlines() if not line.startswith("d"))
        expected = ["./usr/bin/raytracer", "./usr/lib/raytracer/libraytracer_oiio.so"]
        if args.static_runtime == "1":  # the static renderer's dynamic twin, for the module's formats
            expected.append("./usr/lib/raytracer/raytracer-dynamic")
        expected.append("./usr/share/man/man1/raytracer.1.gz")
        if files != expected:
            fail(f"the package holds {files}, expected {expected}")
        modes = {line.split()[-1]: line.split()[0] for line in listing.splitlines()}
        if modes["./usr/bin/raytracer"] != "-rwxr-xr-x" or modes["./usr/share/man/man1/raytracer.1.gz"] != "-rw-r--r--":
            fail(f"modes: {modes}")
        print("files: " + ", ".join(files))

        root = out / "root"
        dpkg_deb("-x", str(deb), str(root))
        check_renders(root / "usr/bin/raytracer", args.scene, args.imgcompare, out / "work")
    print("PASSED")


if __name__ == "__main__":
    main()
