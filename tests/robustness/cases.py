"""The robustness cases: one row per bad input (plus a few controls that must succeed).

Each case runs the real raytracer in a directory of its own with `args`, after writing the
scene (`scene`, as scene.txt) and any `extra` files there. See run_case.py for what is
checked. `bug` marks a case whose expected answer the program does not give yet: it says
what happens instead and where.
"""

import os
import pwd
import shutil
import signal
import stat
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional, Union

Content = Union[str, bytes, Callable[[], Union[str, bytes]]]


@dataclass
class Case:
    name: str                          # robustness.<name>
    klass: str                         # the section of ERRORS.md
    example: str                       # the bad input, briefly, for ERRORS.md
    args: list
    exit: int
    message: Optional[str] = None      # the exact stderr line (without the newline)
    regex: Optional[str] = None        # or a regex it must match entirely
    scene: Optional[Content] = None    # written as scene.txt
    extra: dict = field(default_factory=dict)  # more files: relative path -> content
    setup: Optional[Callable] = None   # setup(ctx) after the files are written
    runner: Optional[Callable] = None  # runner(case, ctx) instead of the standard run
    timeout: float = 10.0
    memory_limit_mb: Optional[int] = None  # ulimit -v (or ASan's allocator limit)
    stack_limit_kb: Optional[int] = None   # ulimit -s
    file_size_limit_kb: Optional[int] = None  # ulimit -f
    serial: bool = False
    bug: Optional[str] = None          # an open bug: what happens instead, and where
    found: Optional[str] = None        # a bug this case found that has since been fixed
    check: Optional[Callable] = None   # check(ctx) after a successful run: raises on a wrong image
    sanitized_skip: Optional[str] = None  # why the case cannot run under the sanitizers

    def files(self):
        files = {}
        if self.scene is not None:
            files["scene.txt"] = self.scene() if callable(self.scene) else self.scene
        for rel, content in self.extra.items():
            files[rel] = content() if callable(content) else content
        return files


def render(*extra_args, scene="scene.txt", size=("4", "4")):
    return ["-input", scene, "-size", *size, "-output", "out.tga", *extra_args]


def render_as(output, size=("4", "4")):
    return ["-input", "scene.txt", "-size", *size, "-output", output]


def render_both(*extra_args, scene="scene.txt", size=("4", "4")):
    return render("-depth", "9", "11", "depth.tga", *extra_args, scene=scene, size=size)


P = "raytracer: error: "
U = " (see 'raytracer -help')"

# ---- Scene building blocks (line 1: camera, line 2: materials, line 3: group) ----------------
CAM = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n"
MAT = "Materials { numMaterials 1 PhongMaterial { diffuseColor 1 0 0 } }\n"
GOOD = CAM + MAT + "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n"


def sphere_with(center="0 0 0", radius="1"):
    """Line 3 with one sphere; the radius token starts at column 67 when center is '0 0 0'."""
    return CAM + MAT + f"Group {{ numObjects 1 MaterialIndex 0 Sphere {{ center {center} radius {radius} }} }}\n"


def camera_with(center="0 0 10", direction="0 0 -1", up="0 1 0", size="5"):
    return (f"OrthographicCamera {{ center {center} direction {direction} up {up} size {size} }}\n"
            + MAT + "Group { numObjects 0 }\n")


def E(line, col, message, file="scene.txt"):
    return f"raytracer: {file}:{line}:{col}: error: {message}"


def deep_groups(depth):
    """depth groups, each on its own line from line 3, each holding the next."""
    return CAM + MAT + "Group { numObjects 1\n" * (depth - 1) + "Group { numObjects 0\n" + "}\n" * depth


def xorshift_bytes(seed, n):
    """Deterministic pseudo-random bytes (xorshift64*), the same on every Python."""
    x = seed
    out = bytearray(n)
    for i in range(0, n, 8):
        x ^= (x >> 12)
        x ^= (x << 25) & 0xFFFFFFFFFFFFFFFF
        x ^= (x >> 27)
        v = (x * 0x2545F4914F6CDD1D) & 0xFFFFFFFFFFFFFFFF
        out[i:i + 8] = v.to_bytes(8, "little")[: n - i]
    return bytes(out)


def noisy_scene(count=3000, seed=7):
    """Many small spheres of random colours: an image that does not compress."""
    state = [seed]

    def rnd():
        state[0] = (state[0] * 6364136223846793005 + 1442695040888963407) & 0xFFFFFFFFFFFFFFFF
        return (state[0] >> 11) / float(1 << 53)

    lines = ["OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 10 }",
             "Background { color 0 0 0 }", f"Materials {{ numMaterials {count}"]
    lines += [f"PhongMaterial {{ diffuseColor {rnd():.3f} {rnd():.3f} {rnd():.3f} }}" for _ in range(count)]
    lines += ["}", f"Group {{ numObjects {count}"]
    lines += [f"MaterialIndex {i} Sphere {{ center {rnd() * 10 - 5:.4f} {rnd() * 10 - 5:.4f} "
              f"{rnd() * 10 - 5:.4f} radius {0.02 + rnd() * 0.08:.4f} }}" for i in range(count)]
    lines += ["}"]
    return "\n".join(lines) + "\n"


def axis_spheres(count, size, radius=lambda k: "1", center=lambda k: f"0 0 {-k}"):
    """count spheres under a camera on the z axis of the given size (the issue-10 shapes)."""
    lines = [f"OrthographicCamera {{ center 0 0 10 direction 0 0 -1 up 0 1 0 size {size} }}", MAT.strip(),
             f"Group {{ numObjects {count} MaterialIndex 0"]
    lines += [f"Sphere {{ center {center(k)} radius {radius(k)} }}" for k in range(count)]
    return "\n".join(lines) + "\n}\n"


def shells(count):
    """count nearly concentric spheres: centres within 10^-3 of the origin, radii 1 to 2."""
    state = [12345]

    def rnd():
        state[0] = (state[0] * 6364136223846793005 + 1442695040888963407) & 0xFFFFFFFFFFFFFFFF
        return (state[0] >> 11) / float(1 << 53)

    return axis_spheres(count, "1", radius=lambda k: f"{1 + k / count:.9f}",
                        center=lambda k: " ".join(f"{(2 * rnd() - 1) * 1e-3:.6f}" for _ in range(3)))


# ---- Special runners -------------------------------------------------------------------------

def _fail(msg):
    from run_case import Failure
    raise Failure(msg)


def _skip(msg):
    from run_case import Skip
    raise Skip(msg)


def _fresh(ctx):
    if ctx.work.exists():
        _unmount_all(ctx.work)
        shutil.rmtree(ctx.work)
    ctx.work.mkdir(parents=True)


def _unmount_all(root):
    with open("/proc/mounts") as f:
        mounts = [line.split()[1] for line in f]
    for m in sorted(mounts, reverse=True):
        if m.startswith(str(root) + "/"):
            subprocess.run(["umount", m], check=False)


def _open_outputs(pid, directory):
    """The files under directory that process pid has open, named or not ('#123 (deleted)'
    for an unnamed O_TMPFILE file), apart from the scene."""
    found = []
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if target.startswith(str(directory) + "/") and not target.endswith("/scene.txt"):
                found.append(target[len(str(directory)) + 1:])
    except OSError:
        pass
    return sorted(found)


def _no_core_files():
    """preexec: no core file in the work directory from SIGQUIT or SIGXCPU."""
    import resource
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def _without_tmpfile(ctx):
    """The command prefix that runs the program as on a file system without O_TMPFILE and
    RENAME_EXCHANGE (without_tmpfile.cpp): it then falls back to named temporaries."""
    if not ctx.without_tmpfile:
        _skip("run_case.py was not given --without-tmpfile")
    probe = subprocess.run([str(ctx.without_tmpfile), "/bin/true"], capture_output=True, text=True)
    if probe.returncode != 0:
        _skip(f"cannot install a seccomp filter here: {probe.stderr.strip()}")
    return [str(ctx.without_tmpfile)]


def run_signal(sig, named=False):
    """A long render over existing good images, interrupted once both outputs are open.

    Where the file system has O_TMPFILE (the work directory's) the outputs are unnamed, so
    nothing can be left, whatever the signal, SIGKILL included. With named, the program runs
    as on a file system without it (without_tmpfile.cpp), and a catchable signal must remove
    its named temporaries."""

    def runner(case, ctx):
        from run_case import GOOD_IMAGE, snapshot, describe_changes
        _fresh(ctx)
        prefix = _without_tmpfile(ctx) if named else []
        ctx.write("scene.txt", noisy_scene())
        ctx.write("out.tga", GOOD_IMAGE)
        ctx.write("depth.tga", GOOD_IMAGE)
        before = snapshot(ctx.work)
        args = ["-input", "scene.txt", "-size", "6000", "6000", "-output", "out.tga",
                "-depth", "5", "15", "depth.tga", "-threads", "1"]
        proc = subprocess.Popen(prefix + [str(ctx.raytracer)] + args, cwd=ctx.work, env=ctx.env(),
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=_no_core_files)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and len(_open_outputs(proc.pid, ctx.work)) < 2 and proc.poll() is None:
            time.sleep(0.02)
        seen = _open_outputs(proc.pid, ctx.work)
        if proc.poll() is not None:
            _fail(f"the render ended (exit {proc.returncode}) before it could be interrupted: "
                  f"{proc.stderr.read()[:500]!r}")
        if len(seen) < 2:
            proc.kill()
            proc.wait()
            _fail(f"the outputs were not open within 10 s (found {seen})")
        if named and not all(name.startswith(".") and "deleted" not in name for name in seen):
            proc.kill()
            proc.wait()
            _fail(f"expected named temporaries, found {seen}")
        time.sleep(0.3)  # well inside the render
        proc.send_signal(sig)
        try:
            _, err = proc.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            _fail(f"still running 10 s after {sig.name}")
        if proc.returncode != -sig:
            _fail(f"expected death by {sig.name} (exit {-sig}), got exit {proc.returncode}; stderr {err[:500]!r}")
        changes = describe_changes(before, snapshot(ctx.work))
        if changes:
            _fail(f"the interrupted run changed its directory:\n{changes}")
        print(f"ok: outputs {seen} were open during the render; after {sig.name} nothing is left, "
              f"out.tga and depth.tga unchanged")

    return runner


def run_ignored_hangup(case, ctx):
    """Under nohup (SIGHUP ignored), a hangup during the render must not stop it."""
    from run_case import temporaries
    _fresh(ctx)
    ctx.write("scene.txt", noisy_scene())

    def ignore_hangup():
        signal.signal(signal.SIGHUP, signal.SIG_IGN)

    args = ["-input", "scene.txt", "-size", "6000", "6000", "-output", "out.tga",
            "-depth", "5", "15", "depth.tga", "-threads", "1"]
    proc = subprocess.Popen([str(ctx.raytracer)] + args, cwd=ctx.work, env=ctx.env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=ignore_hangup)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and len(_open_outputs(proc.pid, ctx.work)) < 2 and proc.poll() is None:
        time.sleep(0.02)
    if proc.poll() is not None:
        _fail(f"the render ended (exit {proc.returncode}) before the hangup: {proc.stderr.read()[:500]!r}")
    proc.send_signal(signal.SIGHUP)
    try:
        out, err = proc.communicate(timeout=case.timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        _fail(f"no answer within {case.timeout} s")
    if proc.returncode != 0:
        _fail(f"a hangup with SIGHUP ignored ended the render: exit {proc.returncode}, stderr {err[:500]!r}")
    for name in ("out.tga", "depth.tga"):
        width, height, _ = read_tga(ctx.work / name)
        if (width, height) != (6000, 6000):
            _fail(f"{name} is {width}x{height}, expected 6000x6000")
    if temporaries(ctx.work):
        _fail(f"temporaries left: {temporaries(ctx.work)}")
    print("ok: the hangup was ignored, as nohup asked; both images written")


def _nobody_copy(ctx):
    """As root: the user 'nobody' and a copy of the program it can run (see run_as_unprivileged)."""
    try:
        pw = pwd.getpwnam("nobody")
        user = (pw.pw_uid, pw.pw_gid)
    except KeyError:
        user = (65534, 65534)
    bindir = ctx.work.parent / (ctx.work.name + ".bin")
    if bindir.exists():
        shutil.rmtree(bindir)
    bindir.mkdir()
    exe = bindir / ctx.raytracer.name
    shutil.copy2(ctx.raytracer, exe)
    for mod in ctx.raytracer.parent.glob("libraytracer_oiio*"):
        shutil.copy2(mod, bindir / mod.name)
    for d in (ctx.work, bindir):
        p = d
        while p != p.parent:
            st = p.stat()
            if not (st.st_mode & 0o001):
                _skip(f"running as root, and {p} is not searchable by 'nobody' "
                      f"(mode {oct(st.st_mode & 0o777)}): cannot drop privileges for this test")
            p = p.parent
    probe = subprocess.run(["true"], preexec_fn=ctx.preexec(user=user), capture_output=True)
    if probe.returncode != 0:
        _skip("running as root and cannot switch to user 'nobody' (setuid refused)")
    return user, exe


def run_sticky_pair(named=False):
    """Both images or neither: in a sticky directory (like /tmp), 'nobody' may replace its own
    out.tga but not root's depth.tga. The depth image fails; the colour image must stay old.
    With named, as on a file system without O_TMPFILE and RENAME_EXCHANGE."""

    def runner(case, ctx):
        from run_case import GOOD_IMAGE, check_message, snapshot, describe_changes
        _fresh(ctx)
        if os.geteuid() != 0:
            _skip("not root: needs files of two owners")
        user, exe = _nobody_copy(ctx)
        args = list(case.args)
        if named:
            wrapper = exe.parent / "without_tmpfile"
            shutil.copy2(_without_tmpfile(ctx)[0], wrapper)
            args = [str(exe)] + args
            exe = wrapper
        ctx.write("scene.txt", GOOD)
        sticky = ctx.work / "sticky"
        sticky.mkdir()
        os.chmod(sticky, 0o1777)
        colour = sticky / "out.tga"
        colour.write_bytes(GOOD_IMAGE)
        os.chown(colour, user[0], user[1])
        depth = sticky / "depth.tga"
        depth.write_bytes(GOOD_IMAGE)
        os.chmod(depth, 0o666)  # writable, but in a sticky directory only its owner may rename it
        before = snapshot(ctx.work)
        proc, seconds = ctx.run(args, case.timeout, user=user, exe=exe)
        if proc.returncode != case.exit:
            _fail(f"exit {proc.returncode}, expected {case.exit}; stderr {proc.stderr[:500]!r}; changes:\n"
                  f"{describe_changes(before, snapshot(ctx.work)) or '  none'}")
        check_message(case, proc.stderr)
        changes = describe_changes(before, snapshot(ctx.work))
        if changes:
            _fail(f"a failed run changed its directory (one image replaced without the other?):\n{changes}")
        print(f"ok: exit {proc.returncode} in {seconds:.2f} s as 'nobody'; both images kept")

    return runner


def make_symlink_to(link, target, make_target=True):
    def setup(ctx):
        from run_case import GOOD_IMAGE
        path = ctx.work / target
        path.parent.mkdir(parents=True, exist_ok=True)
        if make_target:
            path.write_bytes(GOOD_IMAGE)
        os.symlink(target, ctx.work / link)
    return setup


def expect_symlink_to_image(link, target, width, height):
    def check(ctx):
        if not os.path.islink(ctx.work / link):
            _fail(f"{link} is no longer a symlink: it was replaced by a regular file")
        if os.readlink(ctx.work / link) != target:
            _fail(f"{link} now points to {os.readlink(ctx.work / link)}, not {target}")
        got = read_tga(ctx.work / target)[:2]
        if got != (width, height):
            _fail(f"{target} is {got[0]}x{got[1]}, expected the new {width}x{height} image")
    return check


def make_device(rel):
    def setup(ctx):
        try:
            os.mknod(ctx.work / rel, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # like /dev/null
        except PermissionError as e:
            _skip(f"cannot create a device node here: {e}")
    return setup


def run_as_unprivileged(make_unreadable):
    """Permission cases. chmod does not stop root, so as root the program runs as 'nobody'
    from a private copy (the build tree may not be reachable for that user)."""

    def runner(case, ctx):
        from run_case import GOOD_IMAGE, check_message, snapshot, describe_changes
        _fresh(ctx)
        user = None
        exe = ctx.raytracer
        if os.geteuid() == 0:
            user, exe = _nobody_copy(ctx)
        ctx.write("scene.txt", GOOD)
        make_unreadable(ctx)
        for variant in ("fresh", "existing"):
            out = ctx.work / case.args[case.args.index("-output") + 1]
            if variant == "existing":
                if not out.parent.exists():
                    continue
                os.chmod(out.parent, 0o755)
                out.write_bytes(GOOD_IMAGE)
                make_unreadable(ctx)
            before = snapshot(ctx.work)
            proc, seconds = ctx.run(case.args, case.timeout, user=user, exe=exe)
            if proc.returncode != case.exit:
                _fail(f"[{variant}] exit {proc.returncode}, expected {case.exit}; stderr {proc.stderr[:500]!r}")
            check_message(case, proc.stderr)
            changes = describe_changes(before, snapshot(ctx.work))
            if changes:
                _fail(f"[{variant}] a failed run changed its directory:\n{changes}")
            print(f"ok [{variant}] exit {proc.returncode} in {seconds:.2f} s"
                  + (" as user 'nobody'" if user else ""))
        os.chmod(ctx.work, 0o755)
        for p in ctx.work.rglob("*"):
            os.chmod(p, 0o755)

    return runner


def unreadable_input(ctx):
    os.chmod(ctx.work / "scene.txt", 0)
    os.chmod(ctx.work, 0o777)


def unwritable_directory(ctx):
    (ctx.work / "ro").mkdir(exist_ok=True)
    os.chmod(ctx.work / "ro", 0o555)
    os.chmod(ctx.work, 0o777)


def run_full_disk(out_name, size, scene_text, existing):
    """Renders into a 64 KiB tmpfs. With existing, a good file already sits at the target."""

    def runner(case, ctx):
        from run_case import GOOD_IMAGE, check_message, snapshot, describe_changes
        _fresh(ctx)
        if os.geteuid() != 0:
            _skip("not root: cannot mount a small tmpfs to fill")
        disk = ctx.work / "full"
        disk.mkdir()
        mount = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k,mode=0755", "tmpfs", str(disk)],
                               capture_output=True, text=True)
        if mount.returncode != 0:
            _skip(f"mount -t tmpfs is not permitted here: {mount.stderr.strip()}")
        try:
            ctx.write("scene.txt", scene_text())
            if existing:
                (disk / out_name).write_bytes(GOOD_IMAGE)
            (disk / "other.tga").write_bytes(GOOD_IMAGE)  # a bystander
            before = snapshot(ctx.work)
            proc, seconds = ctx.run(case.args, case.timeout)
            if proc.returncode != case.exit:
                _fail(f"exit {proc.returncode}, expected {case.exit}; stderr "
                      f"{proc.stderr.decode(errors='backslashreplace')[:1000]!r}; changes:\n"
                      f"{describe_changes(before, snapshot(ctx.work)) or '  none'}")
            check_message(case, proc.stderr)
            changes = describe_changes(before, snapshot(ctx.work))
            if changes:
                _fail(f"a failed run changed its directory:\n{changes}")
            print(f"ok: exit {proc.returncode} in {seconds:.2f} s: "
                  f"{proc.stderr.decode(errors='backslashreplace').strip()}")
        finally:
            subprocess.run(["umount", str(disk)], check=False)

    return runner


def image_too_large(outputs):
    """Skips where the machine has so much memory that the program rightly renders it."""

    def runner(case, ctx):
        from run_case import run_standard
        memory = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        need = 65535 * 65535 * 3 * outputs
        if need <= memory // 2:
            _skip(f"this machine has {memory >> 20} MiB: a {need >> 20} MiB render is allowed here")
        run_standard(case, ctx)

    return runner


def read_tga(path):
    data = Path(path).read_bytes()
    width, height = data[12] | data[13] << 8, data[14] | data[15] << 8
    return width, height, data[18:]


def expect_lit(ctx, name, pattern):
    """pattern: one character per pixel, rows from the top, '#' not background (black)."""
    width, height, pixels = read_tga(ctx.work / name)
    got = "".join("#" if any(pixels[3 * k:3 * k + 3]) else "." for k in range(width * height))
    if got != pattern:
        _fail(f"{name}: lit pixels {got}, expected {pattern} (rows from the top, {width} wide)")


def make_sparse(rel, size):
    def setup(ctx):
        with open(ctx.work / rel, "wb") as f:
            f.truncate(size)
    return setup


def make_fifo(ctx):
    os.mkfifo(ctx.work / "fifo.txt")


def make_dir(rel):
    def setup(ctx):
        (ctx.work / rel).mkdir(parents=True, exist_ok=True)
    return setup


def run_with_stdout(kind, args):
    """args with stdout on a full device ("full") or closed ("closed"): what it prints would be
    lost, which must be said (one line on stderr), must not exit 0, and leaves no file."""

    def runner(case, ctx):
        from run_case import check_message, describe_changes, snapshot
        _fresh(ctx)
        for rel, content in case.files().items():
            ctx.write(rel, content)
        before = snapshot(ctx.work)
        if kind == "full":
            stdout, preexec = open("/dev/full", "wb"), None
        else:
            stdout, preexec = None, (lambda: os.close(1))
        try:
            proc = subprocess.run([str(ctx.raytracer)] + args, cwd=ctx.work, env=ctx.env(), stdout=stdout,
                                  stderr=subprocess.PIPE, preexec_fn=preexec, timeout=case.timeout)
        finally:
            if stdout:
                stdout.close()
        if proc.returncode != case.exit:
            _fail(f"exit {proc.returncode}, expected {case.exit}; stderr {proc.stderr[:500]!r}")
        check_message(case, proc.stderr)
        changes = describe_changes(before, snapshot(ctx.work))
        if changes:
            _fail(f"the failed run changed its directory:\n{changes}")
        print(f"ok: exit {proc.returncode}, {proc.stderr.decode().strip()}; directory unchanged")

    return runner


def run_version(case, ctx):
    """-version prints the program's version and each library's, and exits 0."""
    _fresh(ctx)
    proc = subprocess.run([str(ctx.raytracer), "-version"], cwd=ctx.work, env=ctx.env(),
                          capture_output=True, timeout=case.timeout)
    lines = proc.stdout.decode().splitlines()
    if proc.returncode != 0 or proc.stderr:
        _fail(f"exit {proc.returncode}, stderr {proc.stderr[:500]!r}")
    import re
    expected = [r"raytracer \d+\.\d+(\.\d+)*", r"GMP \d+\.\d+\.\d+ .*", r"GLM \d+(\.\d+)+ .*",
                r"OpenImageIO \d+(\.\d+)+ .*"]
    if len(lines) != len(expected) or not all(re.fullmatch(e, l) for e, l in zip(expected, lines)):
        _fail(f"-version printed {lines!r}, expected lines matching {expected!r}")
    print("ok: " + " | ".join(lines))


def tga(width, height, colour=(10, 20, 30)):
    """A width x height TGA of one colour (B, G, R bytes)."""
    header = bytes([0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, width & 255, width >> 8, height & 255, height >> 8, 24, 0x20])
    return header + bytes(colour) * (width * height)


def make_symlink_loop(ctx):
    os.symlink("loop.txt", ctx.work / "loop.txt")



# Every extension OpenImageIO 2.4 writes here (oiiotool --list-formats, the "Output formats"),
# each run into a full tmpfs over a good file. png, bmp, jpg, tif and exr have cases of their
# own above. Noisy 600x600 images take more than 64 KiB in every format; RLA gets a plain
# scene (its writer loses pixels of noisy ones: format.rla_writer_loses_pixels).
FULL_DISK_EXTENSIONS = ("dpx fits gif hdr rgbe heic heif heics avif iff z jpe jpeg jif jfif jfi jp2 j2k "
                        "sxr mxr ppm pgm pbm pnm rla sgi rgb rgba bw int inta tpic tiff tx env sm vsm "
                        "webp").split()
FULL_DISK_OWN_CASES = ["png", "bmp", "jpg", "tif", "exr"]
# Refused before rendering (src/image_format_limits.cpp), written by our own writer, or not
# taken by any of OpenImageIO's writers although its readers know them.
REFUSED_EXTENSIONS = ["ico", "term", "null", "nul", "zfile"]
NOT_WRITABLE_EXTENSIONS = ["dib", "j2c", "pfm"]


_NOW_IN_MEMORY = (" Now every format is encoded in memory (an IOProxy, or a memfd for the writers that "
                  "only write named files), decoded and checked, and written by OutputFile::write, "
                  "which checks every write and the final size (src/oiio_module.cpp).")
FULL_DISK_FINDINGS = {
    **{ext: "exit 0, no message, and the good file replaced by a sparse image with many pixels wrong: "
            "OpenImageIO's writer ignores the failed writes, and the read-back check passed since "
            "holes read back as zeros." + _NOW_IN_MEMORY
       for ext in ("sgi", "rgb", "rgba", "bw", "int", "inta", "fits")},
    "avif": "exit 0, no message, and the good file replaced by a truncated 44 KB AVIF." + _NOW_IN_MEMORY,
    **{ext: "the message was \"cannot write 'full/out.heic': write error\", without the system's reason."
            + _NOW_IN_MEMORY for ext in ("heic", "heif", "heics")},
    "rla": "the message was \"Write error: wrote 0 records of 34\", without the system's reason."
           + _NOW_IN_MEMORY,
}


def full_disk_case(ext):
    scene, size = (lambda: GOOD, 2000) if ext == "rla" else (noisy_scene, 600)
    what = "a plain" if ext == "rla" else "a noisy"
    return Case(f"fs.full_disk.{ext}", "file system: full disk",
                f"{what} {size}x{size} `.{ext}` into a 64 KiB tmpfs, over a good file",
                ["-input", "scene.txt", "-size", str(size), str(size), "-output", f"full/out.{ext}"], 1,
                P + f"cannot write 'full/out.{ext}': No space left on device",
                runner=run_full_disk(f"out.{ext}", size, scene, existing=True), serial=True,
                found=FULL_DISK_FINDINGS.get(ext),
                sanitized_skip=HEIF_UNDER_SANITIZERS if ext in ("heic", "heif", "heics", "avif") else None)


# The HEIF writer's encoders keep memory past their close: LeakSanitizer reports a block that
# x265 (libheif's HEVC encoder) allocates on its own threads, with no frame of ours, and an
# lsan.supp entry for libx265 does not match its two-frame stack. (Before the module padded
# the pixels, the writer also read 8 bytes past the last row: that one was ours to fix.)
HEIF_UNDER_SANITIZERS = ("x265, libheif's encoder, leaks a block on its own threads, which LeakSanitizer "
                         "reports (no frame of ours); run in the Release suite")


def run_every_format_covered(case, ctx):
    """The formats above are all OpenImageIO offers here: fails when a new one appears."""
    _fresh(ctx)
    if not shutil.which("oiiotool"):
        _skip("oiiotool (openimageio-tools) is not installed: cannot ask OpenImageIO for its formats")
    help_text = subprocess.run(["oiiotool", "--help"], capture_output=True, text=True).stdout
    formats_text = subprocess.run(["oiiotool", "--list-formats"], capture_output=True, text=True).stdout
    writers = next((line.split(":", 1)[1] for line in help_text.splitlines()
                    if line.startswith("Output formats supported:")), None)
    if writers is None:
        _fail(f"no 'Output formats supported:' line in oiiotool --help:\n{help_text[:1000]}")
    writers = {w.strip() for w in writers.split(",")}
    extensions = set()
    for line in formats_text.splitlines():
        if ":" in line and line.split(":")[0].strip() in writers:
            extensions |= {e.strip() for e in line.split(":", 1)[1].split(",")}
    covered = set(FULL_DISK_EXTENSIONS) | set(FULL_DISK_OWN_CASES) | set(REFUSED_EXTENSIONS) | \
        set(NOT_WRITABLE_EXTENSIONS) | {"tga"}
    missing = sorted(extensions - covered)
    if missing:
        _fail(f"OpenImageIO writes extensions no full-disk case covers: {missing}")
    ctx.write("scene.txt", GOOD)
    for ext in NOT_WRITABLE_EXTENSIONS:
        proc, _ = ctx.run(["-input", "scene.txt", "-size", "4", "4", "-output", f"out.{ext}"], case.timeout)
        expected = P + f"cannot write 'out.{ext}': unknown image format '.{ext}'\n"
        if proc.returncode != 1 or proc.stderr.decode() != expected:
            _fail(f".{ext}: exit {proc.returncode}, stderr {proc.stderr!r}; expected exit 1, {expected!r}")
    print(f"ok: {len(extensions)} extensions, each covered: {sorted(extensions)}")


def run_proc_link_control(case, ctx):
    """Where linkat(AT_EMPTY_PATH) is refused (a user without CAP_DAC_READ_SEARCH before
    Linux 6.10: without_tmpfile --no-flink), the unnamed files are linked through
    /proc/self/fd instead: both images in place, nothing else left."""
    from run_case import GOOD_IMAGE
    _fresh(ctx)
    prefix = _without_tmpfile(ctx)
    ctx.write("scene.txt", GOOD)
    ctx.write("out.tga", GOOD_IMAGE)
    proc, seconds = ctx.run(["--no-flink", str(ctx.raytracer)] + case.args, case.timeout, exe=prefix[0])
    if proc.returncode != 0 or proc.stderr:
        _fail(f"exit {proc.returncode}, stderr {proc.stderr[:500]!r}")
    for name in ("out.tga", "depth.tga"):
        if read_tga(ctx.work / name)[:2] != (4, 4):
            _fail(f"{name} was not replaced by the 4x4 image")
    if sorted(p.name for p in ctx.work.iterdir()) != ["depth.tga", "out.tga", "scene.txt"]:
        _fail(f"left behind: {sorted(p.name for p in ctx.work.iterdir())}")
    print(f"ok: both images in place in {seconds:.2f} s, nothing else left")


def run_named_control(case, ctx):
    """Without O_TMPFILE and RENAME_EXCHANGE (without_tmpfile.cpp), named temporaries and
    rename() still replace both images and leave nothing behind."""
    from run_case import GOOD_IMAGE, temporaries
    _fresh(ctx)
    prefix = _without_tmpfile(ctx)
    ctx.write("scene.txt", GOOD)
    ctx.write("out.tga", GOOD_IMAGE)
    proc, seconds = ctx.run([str(ctx.raytracer)] + case.args, case.timeout, exe=prefix[0])
    if proc.returncode != 0 or proc.stderr:
        _fail(f"exit {proc.returncode}, stderr {proc.stderr[:500]!r}")
    for name in ("out.tga", "depth.tga"):
        if read_tga(ctx.work / name)[:2] != (4, 4):
            _fail(f"{name} was not replaced by the 4x4 image")
    if sorted(p.name for p in ctx.work.iterdir()) != ["depth.tga", "out.tga", "scene.txt"]:
        _fail(f"left behind: {sorted(p.name for p in ctx.work.iterdir())}")
    print(f"ok: both images in place in {seconds:.2f} s, nothing else left")


def make_fifo_at(rel):
    def setup(ctx):
        os.mkfifo(ctx.work / rel)
    return setup


# ---- The table -------------------------------------------------------------------------------

CASES = [
    # ---- command line: exit 2 ----
    Case("usage.no_arguments", "command line", "`raytracer`", [], 2,
         P + "missing -input <scene.txt>" + U),
    Case("usage.unknown_flag", "command line", "`-bogus`", render("-bogus"), 2,
         P + "unknown option '-bogus'" + U, scene=GOOD),
    Case("usage.single_dash_typo", "command line", "`-ouput out.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-ouput", "out.tga"], 2,
         P + "unknown option '-ouput'" + U, scene=GOOD),
    Case("usage.unexpected_argument", "command line", "a stray `scene.txt` before the options",
         ["scene.txt"] + render(), 2, P + "unexpected argument 'scene.txt'" + U, scene=GOOD),
    Case("usage.missing_input_value", "command line", "`-size 4 4 -output out.tga -input`",
         ["-size", "4", "4", "-output", "out.tga", "-input"], 2, P + "-input needs 1 value" + U),
    Case("usage.missing_size_values", "command line", "`-size 4` at the end",
         ["-input", "scene.txt", "-output", "out.tga", "-size", "4"], 2, P + "-size needs 2 values" + U,
         scene=GOOD),
    Case("usage.missing_depth_values", "command line", "`-depth 9 11` at the end",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "9", "11"], 2,
         P + "-depth needs 3 values" + U, scene=GOOD),
    Case("usage.missing_input", "command line", "no `-input`", ["-size", "4", "4", "-output", "out.tga"], 2,
         P + "missing -input <scene.txt>" + U),
    Case("usage.empty_input_name", "command line", "`-input ''`",
         ["-input", "", "-size", "4", "4", "-output", "out.tga"], 2,
         P + "-input expects a scene file name, got ''" + U,
         found="`-input ''` is reported as \"missing -input <scene.txt>\" although -input was given "
             "(src/command_line.cpp, parseCommandLine: `options.input.empty()` stands for both "
             "\"not given\" and \"given empty\"); the message should say the name is empty."),
    Case("usage.missing_size", "command line", "no `-size`", ["-input", "scene.txt", "-output", "out.tga"], 2,
         P + "missing -size <width> <height>" + U, scene=GOOD),
    Case("usage.no_outputs", "command line", "none of `-output`, `-depth`, `-t`, `-diff`",
         ["-input", "scene.txt", "-size", "4", "4"], 2,
         P + "nothing to write: give -output <image.tga>, -depth <dmin> <dmax> <depth.tga>, "
             "-normals <normals.tga>, -t <depth.exr> or -diff <reference> <diff.png>" + U,
         scene=GOOD),
    Case("usage.option_twice", "command line", "`-output a.tga -output b.tga`",
         render("-output", "b.tga"), 2, P + "-output given twice" + U, scene=GOOD),
    Case("usage.size_zero", "command line", "`-size 0 4`", render(size=("0", "4")), 2,
         P + "-size expects a width from 1 to 65535, got '0'" + U, scene=GOOD),
    Case("usage.size_too_large", "command line", "`-size 4 65536`", render(size=("4", "65536")), 2,
         P + "-size expects a height from 1 to 65535, got '65536'" + U, scene=GOOD),
    Case("usage.size_negative", "command line", "`-size -4 4`", render(size=("-4", "4")), 2,
         P + "-size expects a width from 1 to 65535, got '-4'" + U, scene=GOOD),
    Case("usage.size_not_a_number", "command line", "`-size four 4`", render(size=("four", "4")), 2,
         P + "-size expects a width from 1 to 65535, got 'four'" + U, scene=GOOD),
    Case("usage.size_fraction", "command line", "`-size 4.5 4`", render(size=("4.5", "4")), 2,
         P + "-size expects a width from 1 to 65535, got '4.5'" + U, scene=GOOD),
    Case("usage.size_exponent", "command line", "`-size 1e3 4`", render(size=("1e3", "4")), 2,
         P + "-size expects a width from 1 to 65535, got '1e3'" + U, scene=GOOD),
    Case("usage.size_overflow", "command line", "`-size 99999999999999999999 4`",
         render(size=("99999999999999999999", "4")), 2,
         P + "-size expects a width from 1 to 65535, got '99999999999999999999'" + U, scene=GOOD),
    Case("usage.size_trailing_garbage", "command line", "`-size 4px 4`", render(size=("4px", "4")), 2,
         P + "-size expects a width from 1 to 65535, got '4px'" + U, scene=GOOD),
    Case("usage.depth_not_a_number", "command line", "`-depth near 11 depth.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "near", "11", "depth.tga"], 2,
         P + "-depth expects decimal numbers of magnitude 1e-100 to 1e100 (or 0), got 'near'" + U, scene=GOOD),
    Case("usage.depth_nan", "command line", "`-depth nan 11 depth.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "nan", "11", "depth.tga"], 2,
         P + "-depth expects decimal numbers of magnitude 1e-100 to 1e100 (or 0), got 'nan'" + U, scene=GOOD),
    Case("usage.depth_inf", "command line", "`-depth 9 inf depth.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "9", "inf", "depth.tga"], 2,
         P + "-depth expects decimal numbers of magnitude 1e-100 to 1e100 (or 0), got 'inf'" + U, scene=GOOD),
    Case("usage.depth_overflow", "command line", "`-depth 9 1e400 depth.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "9", "1e400", "depth.tga"], 2,
         P + "-depth expects decimal numbers of magnitude 1e-100 to 1e100 (or 0), got '1e400'" + U, scene=GOOD),
    Case("usage.depth_beyond_geometry_range", "command line", "`-depth 0 1e-101 depth.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "0", "1e-101", "depth.tga"], 2,
         P + "-depth expects decimal numbers of magnitude 1e-100 to 1e100 (or 0), got '1e-101'" + U, scene=GOOD),
    Case("usage.depth_equal", "command line", "`-depth 9 9 depth.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "9", "9", "depth.tga"], 2,
         P + "-depth needs dmin different from dmax, got 9 and 9" + U, scene=GOOD),
    Case("usage.depth_equal_spelled_differently", "command line", "`-depth 0.1 0.10 depth.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "0.1", "0.10", "depth.tga"], 2,
         P + "-depth needs dmin different from dmax, got 0.1 and 0.10" + U, scene=GOOD),
    Case("control.preview_flags", "command line",
         "`-gui -tessellation 10 5 -gouraud` (the course's OpenGL preview): one note, then the render",
         render("-gui", "-tessellation", "10", "5", "-gouraud"), 0,
         "raytracer: note: -gui, -tessellation and -gouraud drive the course's OpenGL preview, which is not "
         "part of this program; rendering as usual", scene=GOOD),
    Case("usage.tessellation_needs_counts", "command line", "`-tessellation 10 x`",
         render("-tessellation", "10", "x"), 2,
         P + "-tessellation expects a count from 1 to 1000000, got 'x'" + U, scene=GOOD),
    Case("control.depth_window_below_double_spacing", "command line",
         "`-depth 1 1.00000000000000001 depth.tga`: one double, two decimals, accepted",
         ["-input", "scene.txt", "-size", "4", "4", "-depth", "1", "1.00000000000000001", "depth.tga"], 0,
         scene=GOOD,
         found="refused as 'dmin different from dmax' because the two decimals round to one "
               "double; fixed by comparing the decimals exactly (src/command_line.cpp)"),
    Case("usage.threads_zero", "command line", "`-threads 0`", render("-threads", "0"), 2,
         P + "-threads expects a count from 1 to 1024, got '0'" + U, scene=GOOD),
    Case("usage.threads_too_many", "command line", "`-threads 1025`", render("-threads", "1025"), 2,
         P + "-threads expects a count from 1 to 1024, got '1025'" + U, scene=GOOD),
    Case("usage.unknown_method", "command line", "`-intersect fast`", render("-intersect", "fast"), 2,
         P + "-intersect: unknown method 'fast'" + U, scene=GOOD),
    Case("usage.same_file_for_both_outputs", "command line", "`-output out.tga -depth 9 11 out.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "out.tga", "-depth", "9", "11", "out.tga"], 2,
         P + "-output and -depth name the same file 'out.tga'" + U, scene=GOOD,
         found="accepted with exit 0: both images are written to temporaries and renamed onto "
             "out.tga one after the other, so the colour image is silently lost (src/main.cpp "
             "run() commits both; nothing compares the two paths). It should be a usage error."),
    Case("usage.same_file_spelled_with_dot_slash", "command line",
         "`-output a.tga -depth 9 11 ./a.tga`, a.tga not there yet",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "a.tga", "-depth", "9", "11", "./a.tga"], 2,
         P + "-output 'a.tga' and -depth './a.tga' are the same file" + U, scene=GOOD,
         found="exit 0 and the colour image silently lost when a.tga did not exist yet: the check "
             "compared the strings, then the inodes of existing files (src/main.cpp). Now the "
             "directory (device and inode) and the name are compared (src/output_target.cpp)."),
    Case("usage.same_file_spelled_with_dot_dot", "command line", "`-output a.tga -depth 9 11 sub/../a.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "a.tga", "-depth", "9", "11", "sub/../a.tga"], 2,
         P + "-output 'a.tga' and -depth 'sub/../a.tga' are the same file" + U, scene=GOOD,
         setup=make_dir("sub"), found="as usage.same_file_spelled_with_dot_slash."),
    Case("usage.same_file_spelled_absolute", "command line", "`-output a.tga -depth 9 11 /proc/self/cwd/a.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "a.tga", "-depth", "9", "11", "/proc/self/cwd/a.tga"], 2,
         P + "-output 'a.tga' and -depth '/proc/self/cwd/a.tga' are the same file" + U, scene=GOOD,
         found="as usage.same_file_spelled_with_dot_slash."),
    Case("usage.same_file_through_a_symlink", "command line", "`-output a.tga -depth 9 11 link.tga`, link.tga -> a.tga",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "a.tga", "-depth", "9", "11", "link.tga"], 2,
         P + "-output 'a.tga' and -depth 'link.tga' are the same file" + U, scene=GOOD,
         setup=make_symlink_to("link.tga", "a.tga", make_target=False)),
    Case("usage.newline_in_an_argument", "command line", "an option with a newline in it",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "out.tga", "-bo\ngus"], 2,
         P + "unknown option '-bo\\x0agus'" + U, scene=GOOD,
         found="the message was split over two lines: arguments and file names were printed raw "
             "(src/main.cpp). Control characters are now shown as \\xNN, as in scene tokens."),
    Case("usage.escape_sequence_in_a_file_name", "command line", "`-output` a name with ESC [2J (clear screen)",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "out\x1b[2J.xyz"], 1,
         P + "cannot write 'out\\x1b[2J.xyz': unknown image format '.xyz'", scene=GOOD),
    Case("fs.newline_in_the_input_name", "file system: input", "`-input` a name with a newline",
         render(scene="no\nsuch.txt"), 1, P + "cannot open scene 'no\\x0asuch.txt': No such file or directory"),
    Case("usage.output_is_the_input", "command line", "`-input scene.tga -output scene.tga`",
         ["-input", "scene.tga", "-size", "4", "4", "-output", "scene.tga"], 1,
         P + "cannot write 'scene.tga': it is the input scene 'scene.tga'", extra={"scene.tga": GOOD},
         found="accepted with exit 0: the rendered image replaces the scene file it was rendered "
             "from, so the user's scene is lost (src/main.cpp run(); compare the output's "
             "device and inode with the input's before rendering, as cp and gcc do)."),

    # ---- scene syntax: exit 1 ----
    Case("usage.ray_parameter_tga", "command line", "`-t t.tga`: 8-bit channels cannot hold t",
         render("-t", "t.tga"), 2,
         P + "-t writes 32-bit floats, which a .tga cannot hold: use .exr, got 't.tga'" + U, scene=GOOD),
    Case("usage.ray_parameter_same_file_as_diff", "command line", "`-t x.exr -diff ref.tga x.exr`",
         render("-t", "x.exr", "-diff", "ref.tga", "x.exr"), 2,
         P + "-t and -diff name the same file 'x.exr'" + U, scene=GOOD),

    # ---- standard output ----
    Case("stdout.help_to_full_device", "standard output", "`raytracer -help > /dev/full`", ["-help"], 1,
         P + "cannot write to standard output: No space left on device", runner=run_with_stdout("full", ["-help"]),
         found="exit 1 with no message at all: main() (src/main.cpp) returned 1 when fwrite or fflush "
             "of the usage text failed, without saying why."),
    Case("stdout.help_to_closed_stdout", "standard output", "`raytracer -help >&-`", ["-help"], 1,
         P + "cannot write to standard output: Bad file descriptor",
         runner=run_with_stdout("closed", ["-help"])),
    Case("stdout.version_to_full_device", "standard output", "`raytracer -version > /dev/full`", ["-version"], 1,
         P + "cannot write to standard output: No space left on device",
         runner=run_with_stdout("full", ["-version"])),

    Case("syntax.unknown_top_level_keyword", "scene: unknown or misplaced tokens", "`Foo { }`",
         render(), 1, E(1, 1, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found 'Foo'"),
         scene="Foo { }\n"),
    Case("syntax.misspelt_camera_field", "scene: unknown or misplaced tokens", "`centre` for `center`",
         render(), 1, E(1, 22, "expected 'center', found 'centre'"),
         scene=CAM.replace("center", "centre") + MAT + "Group { numObjects 0 }\n"),
    Case("syntax.fields_out_of_order", "scene: unknown or misplaced tokens", "`Sphere { radius 1 center 0 0 0 }`",
         render(), 1, E(3, 47, "expected 'center', found 'radius'"),
         scene=CAM + MAT + "Group { numObjects 1 MaterialIndex 0 Sphere { radius 1 center 0 0 0 } }\n"),
    Case("syntax.extra_camera_field", "scene: unknown or misplaced tokens", "`radius 2` inside the camera",
         render(), 1, E(1, 69, "expected '}' to close 'OrthographicCamera' (line 1), found 'radius'"),
         scene=CAM.replace("size 5 }", "size 5 radius 2 }") + MAT + "Group { numObjects 0 }\n"),
    Case("syntax.unknown_material_field", "scene: unknown or misplaced tokens", "`reflectiveColor` (assignment 4)",
         render(), 1, E(2, 63, "expected 'diffuseColor', 'specularColor', 'exponent' or '}', found 'reflectiveColor'"),
         scene=CAM + "Materials { numMaterials 1 PhongMaterial { diffuseColor 1 0 0 reflectiveColor 1 1 1 } }\n"
               + "Group { numObjects 0 }\n"),
    Case("syntax.unknown_object", "scene: unknown or misplaced tokens", "`Torus { ... }` in a group",
         render(), 1, E(3, 38, "expected 'Sphere', 'Plane', 'Triangle', 'TriangleMesh', 'Cylinder', 'Cone', 'Group', 'Transform', 'MaterialIndex' or '}', found 'Torus'"),
         scene=CAM + MAT + "Group { numObjects 1 MaterialIndex 0 Torus { normal 0 1 0 offset 0 } }\n"),
    Case("syntax.sphere_at_top_level", "scene: unknown or misplaced tokens", "`Sphere` outside any group",
         render(), 1, E(3, 1, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found 'Sphere'"),
         scene=CAM + MAT + "Sphere { center 0 0 0 radius 1 }\n"),
    Case("syntax.material_outside_materials", "scene: unknown or misplaced tokens",
         "`PhongMaterial` inside a group", render(), 1,
         E(3, 22, "expected 'Sphere', 'Plane', 'Triangle', 'TriangleMesh', 'Cylinder', 'Cone', 'Group', 'Transform', 'MaterialIndex' or '}', found 'PhongMaterial'"),
         scene=CAM + MAT + "Group { numObjects 0 PhongMaterial { } }\n"),
    Case("syntax.missing_open_brace", "scene: unknown or misplaced tokens", "`Group numObjects 0 }`",
         render(), 1, E(3, 7, "expected '{' after 'Group', found 'numObjects'"),
         scene=CAM + MAT + "Group numObjects 0 }\n"),
    Case("syntax.stray_close_brace", "scene: unknown or misplaced tokens", "one `}` too many at the end",
         render(), 1, E(3, 24, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found '}'"),
         scene=CAM + MAT + "Group { numObjects 0 } }\n"),
    Case("syntax.trailing_tokens", "scene: unknown or misplaced tokens", "a word after the last block",
         render(), 1, E(4, 1, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found 'trailing'"),
         scene=GOOD + "trailing\n"),
    Case("syntax.second_camera", "scene: unknown or misplaced tokens", "two cameras", render(), 1,
         E(2, 1, "a second camera 'OrthographicCamera': a scene has one camera"), scene=CAM + GOOD),
    Case("syntax.second_group", "scene: unknown or misplaced tokens", "two top-level groups", render(), 1,
         E(4, 1, "a second top-level 'Group': a scene has one"), scene=GOOD + "Group { numObjects 0 }\n"),
    Case("syntax.second_background", "scene: unknown or misplaced tokens", "two backgrounds", render(), 1,
         E(3, 1, "a second 'Background'"),
         scene="Background { color 0 0 0 }\n" + CAM + "Background { color 1 1 1 }\n" + MAT + "Group { numObjects 0 }\n"),
    Case("syntax.second_materials", "scene: unknown or misplaced tokens", "two `Materials` blocks", render(), 1,
         E(3, 1, "a second 'Materials' block"), scene=CAM + MAT + MAT + "Group { numObjects 0 }\n"),
    Case("syntax.utf8_byte_order_mark", "scene: unknown or misplaced tokens", "a UTF-8 BOM before the camera",
         render(), 1,
         E(1, 1, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found "
                 "'\\xef\\xbb\\xbfOrthographicCamera'"),
         scene=b"\xef\xbb\xbf" + GOOD.encode()),
    Case("syntax.nul_bytes", "scene: unknown or misplaced tokens", "a NUL byte inside a keyword",
         render(), 1, E(3, 1, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found "
                              "'Gr\\x00oup'"),
         scene=(CAM + MAT).encode() + b"Gr\x00oup { numObjects 0 }\n"),

    # ---- truncated files ----
    Case("truncated.after_keyword", "scene: truncated files", "`OrthographicCamera` and nothing else",
         render(), 1, E(1, 19, "expected '{' after 'OrthographicCamera', found end of file"),
         scene="OrthographicCamera"),
    Case("truncated.mid_vector", "scene: truncated files", "`center 0 0` then end of file", render(), 1,
         E(3, 57, "expected a number after 'center', found end of file"),
         scene=CAM + MAT + "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0"),
    Case("truncated.mid_number", "scene: truncated files", "`radius 1.` then end of file, no `}`", render(), 1,
         E(3, 69, "expected '}' to close 'Sphere' (line 3), found end of file"),
         scene=CAM + MAT + "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1."),
    Case("truncated.unclosed_group", "scene: truncated files", "the group's `}` missing", render(), 1,
         E(4, 1, "expected '}' to close 'Group' (line 3), found end of file"),
         scene=CAM + MAT + "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 }\n"),
    Case("truncated.half_a_file", "scene: truncated files", "scene1-like file cut in the middle of a word",
         render(), 1, E(2, 13, "expected 'numMaterials', found 'numMat'"),
         scene=CAM + "Materials { numMat"),

    # ---- counts ----
    Case("counts.fewer_objects", "scene: count mismatches", "`numObjects 2` with one sphere", render(), 1,
         E(3, 71, "numObjects is 2 but 1 objects are given"),
         scene=CAM + MAT + "Group { numObjects 2 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n"),
    Case("counts.more_objects", "scene: count mismatches", "`numObjects 0` with a sphere", render(), 1,
         E(3, 38, "more objects than numObjects 0"),
         scene=CAM + MAT + "Group { numObjects 0 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n"),
    Case("counts.fewer_materials", "scene: count mismatches", "`numMaterials 2` with one", render(), 1,
         E(2, 65, "numMaterials is 2 but 1 materials are given"),
         scene=CAM + MAT.replace("numMaterials 1", "numMaterials 2") + "Group { numObjects 0 }\n"),
    Case("counts.more_materials", "scene: count mismatches", "`numMaterials 0` with one", render(), 1,
         E(2, 28, "more materials than numMaterials 0"),
         scene=CAM + MAT.replace("numMaterials 1", "numMaterials 0") + "Group { numObjects 0 }\n"),
    Case("counts.negative", "scene: count mismatches", "`numMaterials -1`", render(), 1,
         E(2, 26, "expected a non-negative whole number after 'numMaterials', found '-1'"),
         scene=CAM + MAT.replace("numMaterials 1", "numMaterials -1")),
    Case("counts.fraction", "scene: count mismatches", "`numObjects 1.5`", render(), 1,
         E(3, 20, "expected a non-negative whole number after 'numObjects', found '1.5'"),
         scene=CAM + MAT + "Group { numObjects 1.5 }\n"),
    Case("counts.plus_sign", "scene: count mismatches", "`numObjects +1`", render(), 1,
         E(3, 20, "expected a non-negative whole number after 'numObjects', found '+1'"),
         scene=CAM + MAT + "Group { numObjects +1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n"),
    Case("counts.missing", "scene: count mismatches", "`numObjects }`", render(), 1,
         E(3, 20, "expected a count after 'numObjects', found '}'"),
         scene=CAM + MAT + "Group { numObjects }\n"),
    Case("counts.too_large", "scene: count mismatches", "`numMaterials 2000000001`", render(), 1,
         E(2, 26, "count '2000000001' is too large (at most 2000000000)"),
         scene=CAM + MAT.replace("numMaterials 1", "numMaterials 2000000001")),
    Case("counts.huge_count_overflowing_int64", "scene: count mismatches", "`numObjects` with 40 digits",
         render(), 1, E(3, 20, "count '" + "9" * 40 + "' is too large (at most 2000000000)"),
         scene=CAM + MAT + "Group { numObjects " + "9" * 40 + " }\n"),
    Case("counts.num_objects_2e9", "scene: count mismatches",
         "`numObjects 2000000000` with one sphere, under `ulimit -v` 1 GiB", render(), 1,
         E(3, 80, "numObjects is 2000000000 but 1 objects are given"),
         scene=CAM + MAT + "Group { numObjects 2000000000 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n",
         memory_limit_mb=1024, timeout=5),
    Case("counts.num_materials_2e9", "scene: count mismatches",
         "`numMaterials 2000000000` with one material, under `ulimit -v` 1 GiB", render(), 1,
         E(2, 74, "numMaterials is 2000000000 but 1 materials are given"),
         scene=CAM + MAT.replace("numMaterials 1", "numMaterials 2000000000") + "Group { numObjects 0 }\n",
         memory_limit_mb=1024, timeout=5),
    Case("counts.nested_2e9_groups_each", "scene: count mismatches",
         "1000 nested groups each claiming 2000000000 objects, under `ulimit -v` 1 GiB", render(), 1,
         E(1003, 1, "numObjects is 2000000000 but 0 objects are given"),
         scene=CAM + MAT + "Group { numObjects 2000000000\n" * 1000 + "}\n" * 1000,
         memory_limit_mb=1024, timeout=5),

    # ---- materials ----
    Case("material.index_out_of_range", "scene: material index", "`MaterialIndex 1` with one material",
         render(), 1, E(3, 36, "material index 1 is out of range: there are 1 materials (0 to 0)"),
         scene=CAM + MAT + "Group { numObjects 1 MaterialIndex 1 Sphere { center 0 0 0 radius 1 } }\n"),
    Case("material.index_without_materials", "scene: material index", "`MaterialIndex 0`, no `Materials`",
         render(), 1, E(2, 36, "material index 0 is out of range: no materials are defined before it"),
         scene=CAM + "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n"),
    Case("material.materials_after_group", "scene: material index", "`Materials` after the group that uses them",
         render(), 1, E(2, 36, "material index 0 is out of range: no materials are defined before it"),
         scene=CAM + "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n" + MAT),
    Case("material.index_negative", "scene: material index", "`MaterialIndex -1`", render(), 1,
         E(3, 36, "expected a non-negative whole number after 'MaterialIndex', found '-1'"),
         scene=CAM + MAT + "Group { numObjects 1 MaterialIndex -1 Sphere { center 0 0 0 radius 1 } }\n"),
    Case("material.object_before_material", "scene: material index", "a `Sphere` before any `MaterialIndex`",
         render(), 1, E(3, 22, "a 'Sphere' before any 'MaterialIndex'"),
         scene=CAM + MAT + "Group { numObjects 1 Sphere { center 0 0 0 radius 1 } }\n"),

    # ---- numbers ----
    Case("numbers.word", "scene: numbers", "`center 0 x 0`", render(), 1,
         E(3, 56, "expected a number after 'center', found 'x'"), scene=sphere_with(center="0 x 0")),
    Case("numbers.inf", "scene: numbers", "`center 0 inf 0`", render(), 1,
         E(3, 56, "expected a number after 'center', found 'inf'"), scene=sphere_with(center="0 inf 0")),
    Case("numbers.nan", "scene: numbers", "`radius nan`", render(), 1,
         E(3, 67, "expected a number after 'radius', found 'nan'"), scene=sphere_with(radius="nan")),
    Case("numbers.hex", "scene: numbers", "`radius 0x10`", render(), 1,
         E(3, 67, "expected a number after 'radius', found '0x10'"), scene=sphere_with(radius="0x10")),
    Case("numbers.suffix", "scene: numbers", "`radius 1.0f`", render(), 1,
         E(3, 67, "expected a number after 'radius', found '1.0f'"), scene=sphere_with(radius="1.0f")),
    Case("numbers.dangling_exponent", "scene: numbers", "`radius 1e`", render(), 1,
         E(3, 67, "expected a number after 'radius', found '1e'"), scene=sphere_with(radius="1e")),
    Case("numbers.lone_dot", "scene: numbers", "`radius .`", render(), 1,
         E(3, 67, "expected a number after 'radius', found '.'"), scene=sphere_with(radius=".")),
    Case("numbers.double_sign", "scene: numbers", "`radius --1`", render(), 1,
         E(3, 67, "expected a number after 'radius', found '--1'"), scene=sphere_with(radius="--1")),
    Case("numbers.comma_decimal", "scene: numbers", "`radius 1,5`", render(), 1,
         E(3, 67, "expected a number after 'radius', found '1,5'"), scene=sphere_with(radius="1,5")),
    Case("numbers.overflow", "scene: numbers", "`center 0 1e309 0`", render(), 1,
         E(3, 56, "number '1e309' is out of range (beyond what a double holds)"),
         scene=sphere_with(center="0 1e309 0")),
    Case("numbers.negative_overflow", "scene: numbers", "`radius -1e400`", render(), 1,
         E(3, 67, "number '-1e400' is out of range (beyond what a double holds)"), scene=sphere_with(radius="-1e400")),
    Case("numbers.huge_exponent", "scene: numbers", "`radius 1e99999999999999999999`", render(), 1,
         E(3, 67, "number '1e99999999999999999999' is out of range (beyond what a double holds)"),
         scene=sphere_with(radius="1e99999999999999999999")),
    Case("numbers.subnormal", "scene: numbers", "`center 0 1e-320 0`", render(), 1,
         E(3, 56, "number '1e-320' is out of range (beyond what a double holds)"),
         scene=sphere_with(center="0 1e-320 0")),
    Case("numbers.smallest_normal_double", "scene: numbers", "`center 2.2250738585072014e-308 0 0` (DBL_MIN)",
         render(), 1,
         E(3, 54, "number '2.2250738585072014e-308' is out of range: geometry is limited to magnitudes "
                  "from 1e-100 to 1e100 (or 0)"),
         scene=sphere_with(center="2.2250738585072014e-308 0 0"),
         found="refused as \"beyond what a double holds\" although it is a normal double: "
               "parseSceneNumber (src/decimal.cpp) rejected every number below 1e-307 by its "
               "coarse magnitude test (fixed in 802c39c; geometry is now limited to 1e-100..1e100)."),
    Case("numbers.geometry_above_1e100", "scene: numbers", "`center 0 1.0000000001e100 0`", render(), 1,
         E(3, 56, "number '1.0000000001e100' is out of range: geometry is limited to magnitudes from "
                  "1e-100 to 1e100 (or 0)"), scene=sphere_with(center="0 1.0000000001e100 0")),
    Case("numbers.geometry_below_1e-100", "scene: numbers", "`radius 9.9e-101`", render(), 1,
         E(3, 67, "number '9.9e-101' is out of range: geometry is limited to magnitudes from 1e-100 to "
                  "1e100 (or 0)"), scene=sphere_with(radius="9.9e-101")),
    Case("numbers.too_many_digits", "scene: numbers", "`radius 0.111...1` with 1001 digits", render(), 1,
         E(3, 67, "number '0." + "1" * 38 + "' (1003 bytes, shown in part) has more than 1000 significant digits"),
         scene=sphere_with(radius="0." + "1" * 1001)),
    Case("numbers.too_many_digits_long_fraction", "scene: numbers", "`radius 0.111...1` with 1400 digits",
         render(), 1,
         E(3, 67, "number '0." + "1" * 38 + "' (1402 bytes, shown in part) has more than 1000 significant digits"),
         scene=sphere_with(radius="0." + "1" * 1400),
         found="(introduced and fixed the same day) wrong message: \"number '0.1111...' (1402 bytes, shown in part) is out of range (beyond "
             "what a double holds)\" for a number near 0.11. parseSceneNumber (src/decimal.cpp) stops "
             "counting significant digits at kMaxSignificantDigits + 1 but keeps decrementing the "
             "exponent for every fraction digit, so `magnitude = exponent + digits` drops below -310 "
             "and OutOfRange is returned before the TooManyDigits test. Test the digit count first "
             "(or count digits without saturating). Likewise 1 written as `1` + 2000 zeros + `e-2000`."),
    Case("numbers.below_smallest_normal", "scene: numbers", "`center 2.2250738585072011e-308 0 0` (just below DBL_MIN)",
         render(), 1, E(3, 54, "number '2.2250738585072011e-308' is out of range (beyond what a double holds)"),
         scene=sphere_with(center="2.2250738585072011e-308 0 0")),
    Case("numbers.huge_camera_overflows_bounds", "scene: numbers",
         "`center 0 0 1e308 ... size 1e308`, a unit sphere at the origin", render(), 1,
         E(1, 33, "number '1e308' is out of range: geometry is limited to magnitudes from 1e-100 to 1e100 (or 0)"),
         scene=camera_with(center="0 0 1e308", size="1e308").replace(
             "Group { numObjects 0 }", "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }"),
         found="was accepted and rendered all background although the centre ray starts exactly at "
               "(0, 0, 1e308) along -z and hits the sphere: the camera's originError overflowed "
               "((cMax + reach) = inf, src/orthographic_camera.cpp) and the plane grid computed with "
               "inf/NaN (UBSan: src/group.cpp:365 \"-nan is outside the range of representable values "
               "of type 'int'\" in buildPlaneGrid). Fixed in a255430 by limiting geometry to "
               "1e-100..1e100; regression file fuzz/regressions/scene_parser/ubsan_plane_grid_nan_to_int.txt."),
    Case("control.far_camera_at_the_limit", "scene: numbers",
         "`center 0 0 1e100 ... size 1e100`, a unit sphere, 5x5: exactly the centre pixel is lit",
         render(size=("5", "5")), 0,
         scene=camera_with(center="0 0 1e100", size="1e100").replace(
             "Group { numObjects 0 }", "Background { color 0 0 0 }\n"
             "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }"),
         check=lambda ctx: expect_lit(ctx, "out.tga", "............#............")),
    Case("numbers.in_a_count", "scene: numbers", "`numObjects 1e3`", render(), 1,
         E(3, 20, "expected a non-negative whole number after 'numObjects', found '1e3'"),
         scene=CAM + MAT + "Group { numObjects 1e3 }\n"),

    # ---- camera ----
    Case("camera.zero_direction", "scene: camera", "`direction 0 0 0`", render(), 1,
         E(1, 36, "camera direction must not be zero"), scene=camera_with(direction="0 0 0")),
    Case("camera.zero_direction_spelled_small", "scene: camera", "`direction 0e5 -0.000 +0`", render(), 1,
         E(1, 36, "camera direction must not be zero"), scene=camera_with(direction="0e5 -0.000 +0")),
    Case("camera.up_parallel", "scene: camera", "`direction 0 0 -1 up 0 0 3`", render(), 1,
         E(1, 53, "camera up must not be zero or parallel to direction"), scene=camera_with(up="0 0 3")),
    Case("camera.up_antiparallel_oblique", "scene: camera", "`direction 1 2 3 up -2 -4 -6`", render(), 1,
         E(1, 52, "camera up must not be zero or parallel to direction"),
         scene=camera_with(direction="1 2 3", up="-2 -4 -6")),
    Case("camera.up_zero", "scene: camera", "`up 0 0 0`", render(), 1,
         E(1, 53, "camera up must not be zero or parallel to direction"), scene=camera_with(up="0 0 0")),
    Case("camera.size_zero", "scene: camera", "`size 0`", render(), 1,
         E(1, 67, "camera size must be positive, found '0'"), scene=camera_with(size="0")),
    Case("camera.size_negative", "scene: camera", "`size -2`", render(), 1,
         E(1, 67, "camera size must be positive, found '-2'"), scene=camera_with(size="-2")),
    Case("camera.size_negative_zero", "scene: camera", "`size -0.0`", render(), 1,
         E(1, 67, "camera size must be positive, found '-0.0'"), scene=camera_with(size="-0.0")),

    # ---- spheres ----
    Case("sphere.radius_zero", "scene: spheres", "`radius 0`", render(), 1,
         E(3, 67, "sphere radius must be positive, found '0'"), scene=sphere_with(radius="0")),
    Case("sphere.radius_negative", "scene: spheres", "`radius -1`", render(), 1,
         E(3, 67, "sphere radius must be positive, found '-1'"), scene=sphere_with(radius="-1")),
    Case("sphere.radius_zero_with_huge_exponent", "scene: spheres", "`radius 0e99999999999999999999`", render(), 1,
         E(3, 67, "sphere radius must be positive, found '0e99999999999999999999'"),
         scene=sphere_with(radius="0e99999999999999999999")),

    # ---- missing parts ----
    Case("missing.camera", "scene: missing camera or group", "no `OrthographicCamera`", render(), 1,
         E(3, 1, "the scene has no camera ('OrthographicCamera' or 'PerspectiveCamera')"), scene=MAT + "Group { numObjects 0 }\n"),
    Case("missing.group", "scene: missing camera or group", "no `Group`", render(), 1,
         E(3, 1, "the scene has no 'Group'"), scene=CAM + MAT),
    Case("missing.empty_file", "scene: missing camera or group", "an empty file", render(), 1,
         E(1, 1, "the scene has no camera ('OrthographicCamera' or 'PerspectiveCamera')"), scene=""),
    Case("missing.whitespace_only", "scene: missing camera or group", "only spaces, tabs, CR and LF",
         render(), 1, E(4, 1, "the scene has no camera ('OrthographicCamera' or 'PerspectiveCamera')"), scene=" \t\r\n\n\t \r"),
    Case("syntax.cr_line_endings", "scene: unknown or misplaced tokens", "CR-only line ends (old Mac), an error on line 3",
         render(), 1, E(3, 24, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found 'Foo'"),
         scene=(CAM + MAT).replace("\n", "\r") + "Group { numObjects 0 } Foo\r",
         found="reported at 1:184: only LF counted as a line end (src/tokenizer.cpp locOf). A lone "
             "CR now ends a line too, and CRLF counts once."),

    # ---- nesting ----
    Case("nesting.groups_100000_deep", "scene: nesting", "100,000 nested groups (generated)", render(), 1,
         E(1003, 1, "groups nested more than 1000 deep"), scene=lambda: deep_groups(100000)),
    Case("nesting.groups_1001_deep", "scene: nesting", "1001 nested groups: one too many", render(), 1,
         E(1003, 1, "groups nested more than 1000 deep"), scene=lambda: deep_groups(1001)),
    Case("nesting.groups_100000_deep_small_stack", "scene: nesting",
         "100,000 nested groups with a 1 MiB stack (`ulimit -s 1024`)", render(), 1,
         E(1003, 1, "groups nested more than 1000 deep"), scene=lambda: deep_groups(100000),
         stack_limit_kb=1024),
    Case("control.groups_1000_deep_small_stack", "scene: nesting",
         "1000 nested groups (the limit) with a 1 MiB stack: must render", render(), 0,
         scene=lambda: deep_groups(1000), stack_limit_kb=1024),

    # ---- size ----
    Case("size.token_16mb", "scene: size", "a 16 MB word where a number belongs", render(), 1,
         E(3, 54, "expected a number after 'center', found '" + "x" * 40 + "' (16777216 bytes, shown in part)"),
         scene=lambda: CAM + MAT + "Group { numObjects 1 MaterialIndex 0 Sphere { center "
               + "x" * (16 << 20) + " 0 0 radius 1 } }\n", serial=True),
    Case("size.keyword_16mb", "scene: size", "a 16 MB unknown keyword at the top", render(), 1,
         E(1, 1, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found '"
               + "G" * 40 + "' (16777216 bytes, shown in part)"),
         scene=lambda: "G" * (16 << 20) + "\n", serial=True),
    Case("size.number_16mb_digits", "scene: size", "a radius of 16 MB of digits (1.000...0001)", render(), 1,
         E(3, 67, "number '1." + "0" * 38 + "' (16777216 bytes, shown in part) has more than 1000 significant digits"),
         scene=lambda: sphere_with(radius="1." + "0" * ((16 << 20) - 3) + "1"), serial=True,
         found="wrong message: \"... is out of range (beyond what a double holds)\" for a number "
             "just above 1 (the same cause as numbers.too_many_digits_long_fraction). Before a255430 "
             "it was accepted and took 29 s to render at 16x16 (minutes at 200x200): every pixel "
             "the float filter could not decide rebuilt exact rationals of millions of digits."),
    Case("size.binary_garbage_1mb", "scene: size", "1 MiB of seeded random bytes", render(), 1,
         regex=r"raytracer: scene\.txt:1:1: error: expected 'OrthographicCamera', 'PerspectiveCamera', "
               r"'Background', 'Lights', 'Materials', 'Fog' or 'Group', found '[ -~]*'( \(\d+ bytes, shown in part\))?",
         scene=lambda: xorshift_bytes(0x9E3779B97F4A7C15, 1 << 20), serial=True),
    Case("size.binary_garbage_after_camera", "scene: size", "a valid camera, then 64 KiB of random bytes",
         render(), 1, regex=r"raytracer: scene\.txt:2:\d+: error: .*",
         scene=lambda: CAM.encode() + xorshift_bytes(12345, 1 << 16)),

    # ---- degenerate but valid scenes: must not take pathologically long ----
    Case("perf.duplicate_spheres_400x400", "degenerate scenes: time", "two identical spheres, 400x400, within 10 s",
         render_both(size=("400", "400")), 0,
         scene=CAM + "Materials { numMaterials 2 PhongMaterial { diffuseColor 1 0 0 } "
                     "PhongMaterial { diffuseColor 0 1 0 } }\n"
                     "Group { numObjects 2 MaterialIndex 0 Sphere { center 0 0 0 radius 2 } "
                     "MaterialIndex 1 Sphere { center 0 0 0 radius 2 } }\n",
         serial=True, timeout=10,
         found="right image, but about 2000 times slower than any other scene: every pixel the spheres "
             "cover is an exact tie, which the error bounds can never separate, so each one builds "
             "GMP towers in exact::compare (src/sphere.cpp compareDepths, called from "
             "Group::intersect): 200x200 takes 8.7 s on one thread (217 us a pixel) against 4 ms when "
             "one sphere is moved by 0.5; 1000x1000 would take minutes. A duplicated sphere is an "
             "easy mistake to make (fixed since: it now takes well under a second). Spheres with identical exact centre and radius have identical "
             "depths everywhere: compare their exact inputs before building towers (or drop the "
             "later duplicate, which can never win a tie)."),

    # ---- degenerate but valid scenes: their shape must not cost quadratic time or memory ----
    Case("perf.stacked_spheres_46341", "degenerate scenes: shape",
         "46,341 unit spheres one behind the other on the view axis, camera `size 1`, 200x200, "
         "under `ulimit -v` 400 MiB, within 10 s", render_both(size=("200", "200")), 0,
         scene=lambda: axis_spheres(46341, "1"), memory_limit_mb=400, timeout=10, serial=True,
         found="SIGSEGV after 4.8 s with a temporary left behind: every disc covers every cell of "
               "the image-plane grid, which copied each disc into every cell it touches, 46,341 x "
               "92,682 entries with 32-bit counts and offsets: they wrapped past 2^32 and the "
               "scatter wrote past its buffer (src/group.cpp buildPlaneGrid). Fixed by leaving out "
               "discs hidden behind a sphere that covers the cell, ending long lists in a tree of "
               "bounding discs, 64-bit offsets (src/plane_grid.cpp): 0.1 s and 16 MB."),
    Case("perf.stacked_spheres_8000", "degenerate scenes: shape",
         "8,000 stacked unit spheres (as above), under `ulimit -v` 400 MiB, within 10 s",
         render_both(size=("200", "200")), 0,
         scene=lambda: axis_spheres(8000, "1"), memory_limit_mb=400, timeout=10, serial=True,
         found="right image, but 21 s and 4.8 GiB to build the grid (8,000 x 16,000 entries) for "
               "3 ms of rendering; now 0.02 s and 5 MB."),
    Case("perf.nearly_concentric_shells_20000", "degenerate scenes: shape",
         "20,000 spheres with centres within 10^-3 of one point and radii 1 to 2, 64x64, under "
         "`ulimit -v` 400 MiB, within 10 s", render_both(size=("64", "64")), 0,
         scene=lambda: shells(20000), memory_limit_mb=400, timeout=10, serial=True,
         found="out of memory (it needed 20,000 x 40,000 grid entries, 32 GB): no sphere hides "
               "the next one in every cell, so the lists now stop at 64 discs and go on in the "
               "tree; 0.3 s and 10 MB."),

    # ---- file system: input ----
    Case("fs.input_missing", "file system: input", "`-input missing.txt`", render(scene="missing.txt"), 1,
         P + "cannot open scene 'missing.txt': No such file or directory"),
    Case("fs.input_in_missing_directory", "file system: input", "`-input nodir/scene.txt`",
         render(scene="nodir/scene.txt"), 1, P + "cannot open scene 'nodir/scene.txt': No such file or directory"),
    Case("fs.input_directory", "file system: input", "`-input scenes` (a directory)", render(scene="scenes"), 1,
         P + "cannot read scene 'scenes': it is a directory", setup=make_dir("scenes")),
    Case("fs.input_device", "file system: input", "`-input /dev/null`", render(scene="/dev/null"), 1,
         P + "cannot read scene '/dev/null': not a regular file"),
    Case("fs.input_symlink_loop", "file system: input", "`-input loop.txt`, a symlink to itself",
         render(scene="loop.txt"), 1,
         P + "cannot open scene 'loop.txt': Too many levels of symbolic links", setup=make_symlink_loop),
    Case("fs.input_fifo", "file system: input", "`-input fifo.txt`, a named pipe nobody writes to",
         render(scene="fifo.txt"), 1, P + "cannot read scene 'fifo.txt': not a regular file",
         setup=make_fifo, timeout=5,
         found="hangs forever: loadScene() (src/scene_parser.cpp) calls open(path, O_RDONLY) before it "
             "checks S_ISREG, and open() of a FIFO blocks until a writer appears. Open with "
             "O_NONBLOCK (then clear it) or stat() first."),
    Case("fs.input_huge_sparse_file", "file system: input", "`-input huge.txt`, a 64 GiB sparse file",
         render(scene="huge.txt"), 1,
         P + "cannot read scene 'huge.txt': it is 65536 MiB, and scenes are limited to 4096 MiB",
         setup=make_sparse("huge.txt", 64 << 30),
         found="the message is \"raytracer: error: out of memory\", naming neither the file nor the "
             "cause: loadScene() (src/scene_parser.cpp) sizes a std::string to st_size before "
             "reading. A 4 GiB sparse file is read in full (29 s, 4 GiB of memory) only to report "
             "the NUL bytes at 1:1. A scene file far larger than any scene (or than memory) should "
             "be refused up front with a message naming it and its size."),
    Case("fs.input_unreadable", "file system: input", "`chmod 000 scene.txt` (as root: run as nobody)",
         render(), 1, P + "cannot open scene 'scene.txt': Permission denied",
         runner=run_as_unprivileged(unreadable_input)),

    # ---- file system: output ----
    Case("fs.output_missing_directory", "file system: output", "`-output nodir/out.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "nodir/out.tga"], 1,
         P + "cannot write 'nodir/out.tga': No such file or directory", scene=GOOD),
    Case("fs.depth_missing_directory", "file system: output", "`-depth 9 11 nodir/depth.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "out.tga", "-depth", "9", "11", "nodir/depth.tga"], 1,
         P + "cannot write 'nodir/depth.tga': No such file or directory", scene=GOOD),
    Case("fs.output_is_directory", "file system: output", "`-output out.tga` where out.tga is a directory",
         render(), 1, P + "cannot write 'out.tga': Is a directory", scene=GOOD, setup=make_dir("out.tga")),
    Case("fs.depth_is_directory_colour_kept", "file system: output",
         "`-output out.tga -depth 9 11 d.tga`, d.tga a directory, out.tga a good file",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "out.tga", "-depth", "9", "11", "d.tga"], 1,
         P + "cannot write 'd.tga': Is a directory", scene=GOOD, setup=make_dir("d.tga"),
         found="the run fails (exit 1, right message) but only after rendering, and out.tga has already "
             "been replaced: src/main.cpp run() commits the colour image before the depth image's "
             "rename fails. A destination that is a directory should be refused when it is opened "
             "(ImageDestination/OutputFile: stat the target), and no commit should happen before "
             "every rename is known to succeed."),
    Case("fs.output_directory_trailing_slash", "file system: output", "`-output outdir/`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "outdir/"], 1,
         P + "cannot write 'outdir/': no file extension to choose an image format by (use .tga)",
         scene=GOOD, setup=make_dir("outdir")),
    Case("fs.output_no_extension", "file system: output", "`-output out`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "out"], 1,
         P + "cannot write 'out': no file extension to choose an image format by (use .tga)", scene=GOOD),
    Case("fs.output_unknown_extension", "file system: output", "`-output out.xyz`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "out.xyz"], 1,
         P + "cannot write 'out.xyz': unknown image format '.xyz'", scene=GOOD),
    Case("fs.output_empty_name", "file system: output", "`-output ''`",
         ["-input", "scene.txt", "-size", "4", "4", "-output", ""], 2,
         P + "-output expects an image file name, got ''" + U, scene=GOOD),
    Case("fs.output_bad_scene_keeps_existing", "file system: output",
         "a scene error with good images already at both outputs", render_both(), 1,
         E(1, 1, "expected 'OrthographicCamera', 'PerspectiveCamera', 'Background', 'Lights', 'Materials', 'Fog' or 'Group', found 'Foo'"),
         scene="Foo\n"),
    Case("fs.output_name_255_bytes", "file system: output", "`-output aaa...a.tga`, a 255-byte name (NAME_MAX)",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "a" * 251 + ".tga"], 0, scene=GOOD,
         found="refused with \"cannot write 'aaa...a.tga': File name too long\" although the name is "
             "legal: the temporary '.<name>.XXXXXX' is 8 bytes longer (src/output_file.cpp, "
             "OutputFile::OutputFile), so every name of 248 to 255 bytes fails, and the message "
             "blames the user's name. Shorten the temporary's base name to fit NAME_MAX."),
    Case("fs.output_symlink_written_through", "file system: output",
         "`-output link.tga`, link.tga -> images/target.tga (a good file)", render(), 0, scene=GOOD,
         setup=make_symlink_to("out.tga", "images/target.tga"),
         check=expect_symlink_to_image("out.tga", "images/target.tga", 4, 4),
         found="the symlink was replaced by a regular file and its target left as it was "
             "(src/output_file.cpp renamed over the name). Now the target is replaced, in its own "
             "directory, and the link kept."),
    Case("fs.output_dangling_symlink_creates_its_target", "file system: output",
         "`-output link.tga`, link.tga -> images/new.tga (not there yet)", render(), 0, scene=GOOD,
         setup=make_symlink_to("out.tga", "images/new.tga", make_target=False),
         check=expect_symlink_to_image("out.tga", "images/new.tga", 4, 4)),
    Case("fs.output_named_pipe", "file system: output", "`-output out.tga`, out.tga a named pipe",
         render(), 1, P + "cannot write 'out.tga': it is a named pipe, not a regular file", scene=GOOD,
         setup=make_fifo_at("out.tga"), timeout=5,
         found="exit 0 and the named pipe replaced by a regular file."),
    Case("fs.output_device", "file system: output", "`-output out.tga`, out.tga a character device (1, 3)",
         render(), 1, P + "cannot write 'out.tga': it is a device, not a regular file", scene=GOOD,
         setup=make_device("out.tga"),
         found="exit 0 and the device node replaced by a regular file (as root, `-output /dev/null` "
             "destroyed /dev/null)."),
    Case("fs.depth_not_replaceable_colour_kept", "file system: output",
         "a sticky directory: nobody's sticky/out.tga, root's sticky/depth.tga (run as nobody)",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "sticky/out.tga", "-depth", "9", "11",
          "sticky/depth.tga"], 1,
         P + "cannot write 'sticky/depth.tga': Operation not permitted", runner=run_sticky_pair(),
         found="exit 1, but sticky/out.tga had already been replaced: the two renames were done one "
             "after the other (src/main.cpp). Now OutputFile::commitTogether exchanges each into "
             "place and, when one fails, exchanges the others back."),
    Case("fs.file_size_limit", "file system: output", "a 200x200 TGA under `ulimit -f 64` (KiB)",
         ["-input", "scene.txt", "-size", "200", "200", "-output", "out.tga"], 1,
         P + "cannot write 'out.tga': File too large", scene=GOOD, file_size_limit_kb=64,
         found="killed by SIGXFSZ halfway through the write, leaving the partial temporary "
             ".out.tga.XXXXXX. SIGXFSZ is now ignored, so write() fails with EFBIG."),
    Case("fs.named_temporaries_control", "file system: output",
         "both images, one over a good file, without O_TMPFILE and RENAME_EXCHANGE (vfat, NFS)",
         render_both(), 0, runner=run_named_control),
    Case("fs.unnamed_files_linked_through_proc", "file system: output",
         "both images, one over a good file, where linkat(AT_EMPTY_PATH) is refused (before Linux 6.10)",
         render_both(), 0, runner=run_proc_link_control),
    Case("fs.depth_not_replaceable_colour_kept_named", "file system: output",
         "the same sticky directory, without O_TMPFILE and RENAME_EXCHANGE (run as nobody)",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "sticky/out.tga", "-depth", "9", "11",
          "sticky/depth.tga"], 1,
         P + "cannot write 'sticky/depth.tga': Operation not permitted", runner=run_sticky_pair(named=True)),
    Case("fs.output_unwritable_directory", "file system: output",
         "`-output ro/out.tga`, ro mode 555 (as root: run as nobody)",
         ["-input", "scene.txt", "-size", "4", "4", "-output", "ro/out.tga"], 1,
         P + "cannot write 'ro/out.tga': Permission denied", runner=run_as_unprivileged(unwritable_directory)),
    Case("fs.full_disk_tga", "file system: full disk", "200x200 TGA into a 64 KiB tmpfs",
         ["-input", "scene.txt", "-size", "200", "200", "-output", "full/out.tga"], 1,
         P + "cannot write 'full/out.tga': No space left on device",
         runner=run_full_disk("out.tga", 200, lambda: GOOD, existing=False), serial=True),
    Case("fs.full_disk_tga_existing_file_kept", "file system: full disk",
         "the same over a good full/out.tga", ["-input", "scene.txt", "-size", "200", "200", "-output", "full/out.tga"],
         1, P + "cannot write 'full/out.tga': No space left on device",
         runner=run_full_disk("out.tga", 200, lambda: GOOD, existing=True), serial=True),
    Case("fs.full_disk_png", "file system: full disk", "a noisy 600x600 PNG into a 64 KiB tmpfs",
         ["-input", "scene.txt", "-size", "600", "600", "-output", "full/out.png"], 1,
         P + "cannot write 'full/out.png': No space left on device",
         runner=run_full_disk("out.png", 600, noisy_scene, existing=True), serial=True,
         found="exit 0 and a truncated 65536-byte PNG replaces the good full/out.png: OpenImageIO's PNG "
             "writer does not report the failed write (src/oiio_module.cpp rt_oiio_write trusts "
             "open/write_image/close; the file is written by OIIO behind OutputFile's back, so "
             "OutputFile::write's error checks never run). Encode through an OIIO IOProxy into "
             "memory and write the bytes with OutputFile::write, or fsync and verify the temporary "
             "before commit."),
    Case("fs.full_disk_bmp", "file system: full disk", "a noisy 600x600 BMP into a 64 KiB tmpfs",
         ["-input", "scene.txt", "-size", "600", "600", "-output", "full/out.bmp"], 1,
         P + "cannot write 'full/out.bmp': No space left on device",
         runner=run_full_disk("out.bmp", 600, noisy_scene, existing=True), serial=True,
         found="exit 0 and a truncated BMP replaces the good full/out.bmp (same cause as the PNG case)."),
    Case("fs.full_disk_jpg", "file system: full disk", "a noisy 600x600 JPEG into a 64 KiB tmpfs",
         ["-input", "scene.txt", "-size", "600", "600", "-output", "full/out.jpg"], 1,
         P + "cannot write 'full/out.jpg': No space left on device",
         runner=run_full_disk("out.jpg", 600, noisy_scene, existing=True), serial=True,
         found="exit 1 but stderr is libjpeg's own \"Output file write error --- out of disk space?\" "
             "(no program name, no file) and the temporary full/.out.jpg.XXXXXX.jpg is left behind: "
             "libjpeg's default error_exit calls exit() from inside OpenImageIO, so no destructor "
             "and no handler removes it (src/oiio_module.cpp; the IOProxy fix of the PNG case "
             "avoids it, as libjpeg would then write to memory)."),
    Case("fs.full_disk_tiff", "file system: full disk", "a noisy 600x600 TIFF into a 64 KiB tmpfs",
         ["-input", "scene.txt", "-size", "600", "600", "-output", "full/out.tif"], 1,
         P + "cannot write 'full/out.tif': No space left on device",
         runner=run_full_disk("out.tif", 600, noisy_scene, existing=True), serial=True),
    Case("fs.full_disk_exr", "file system: full disk", "a noisy 600x600 OpenEXR into a 64 KiB tmpfs",
         ["-input", "scene.txt", "-size", "600", "600", "-output", "full/out.exr"], 1,
         P + "cannot write 'full/out.exr': No space left on device",
         runner=run_full_disk("out.exr", 600, noisy_scene, existing=True), serial=True),

    # ---- file system: -t and -diff ----
    Case("fs.ray_parameter_eight_bit_format", "file system: -t and -diff", "`-t t.png`: PNG holds no 32-bit floats",
         render("-t", "t.png"), 1,
         P + "cannot write 't.png': '.png' is not a format OpenImageIO writes 32-bit floats in (use .exr)",
         scene=GOOD),
    Case("fs.ray_parameter_missing_directory", "file system: -t and -diff", "`-t nodir/t.exr`",
         render("-t", "nodir/t.exr"), 1, P + "cannot write 'nodir/t.exr': No such file or directory", scene=GOOD),
    Case("fs.diff_reference_missing", "file system: -t and -diff", "`-diff nope.tga diff.png`",
         render("-diff", "nope.tga", "diff.png"), 1,
         P + "cannot read reference image 'nope.tga': No such file or directory", scene=GOOD),
    Case("fs.diff_reference_other_size", "file system: -t and -diff", "`-size 4 4 -diff ref.tga diff.png`, ref.tga 3x2",
         render("-diff", "ref.tga", "diff.png"), 1,
         P + "reference image 'ref.tga' is 3x2 but the render is 4x4", scene=GOOD, extra={"ref.tga": tga(3, 2)}),
    Case("fs.diff_reference_not_an_image", "file system: -t and -diff", "`-diff scene.txt diff.png`",
         render("-diff", "scene.txt", "diff.png"), 1,
         regex=r"raytracer: error: cannot read reference image 'scene.txt': .+", scene=GOOD),
    Case("fs.diff_reference_is_a_directory", "file system: -t and -diff", "`-diff refs diff.png`, refs a directory",
         render("-diff", "refs", "diff.png"), 1,
         P + "cannot read reference image 'refs': Is a directory", scene=GOOD, setup=make_dir("refs")),
    Case("fs.diff_over_its_reference", "file system: -t and -diff", "`-diff ref.tga ref.tga`",
         ["-input", "scene.txt", "-size", "4", "4", "-diff", "ref.tga", "ref.tga"], 1,
         P + "cannot write 'ref.tga': it is the reference image 'ref.tga'", scene=GOOD,
         extra={"ref.tga": tga(4, 4)}),
    Case("stdout.diff_with_closed_stdout", "standard output",
         "`-diff ref.tga diff.png >&-`: the line would be lost (or land in an image)",
         ["-input", "scene.txt", "-size", "4", "4", "-diff", "ref.tga", "diff.png"], 1,
         P + "cannot write to standard output: Bad file descriptor", scene=GOOD, extra={"ref.tga": tga(4, 4)},
         runner=run_with_stdout("closed", ["-input", "scene.txt", "-size", "4", "4", "-diff", "ref.tga", "diff.png"])),
    *[full_disk_case(ext) for ext in FULL_DISK_EXTENSIONS],
    Case("fs.full_disk_covers_every_format", "file system: full disk",
         "every extension OpenImageIO writes here has a case above", [], 0, runner=run_every_format_covered),

    # ---- image formats ----
    Case("format.jpeg_too_wide", "image formats", "`-size 65501 1 -output wide.jpg`",
         ["-input", "scene.txt", "-size", "65501", "1", "-output", "wide.jpg"], 1,
         P + "cannot write 'wide.jpg': a JPEG image is at most 65500 pixels wide and high, not 65501x1",
         scene=GOOD,
         found="after rendering, libjpeg's own unprefixed \"Maximum supported image dimension is 65500 "
             "pixels\", exit from inside the library and both temporaries left: OpenImageIO's JPEG "
             "writer keeps libjpeg's default error_exit, which calls exit(). Each format's known "
             "limits are now checked before rendering (src/image_format_limits.cpp)."),
    Case("format.jpeg_too_tall_depth", "image formats", "`-size 1 65501 -depth 9 11 tall.jpeg`",
         ["-input", "scene.txt", "-size", "1", "65501", "-output", "a.tga", "-depth", "9", "11", "tall.jpeg"], 1,
         P + "cannot write 'tall.jpeg': a JPEG image is at most 65500 pixels wide and high, not 1x65501",
         scene=GOOD),
    Case("format.webp_too_wide", "image formats", "`-size 16384 1 -output wide.webp`",
         ["-input", "scene.txt", "-size", "16384", "1", "-output", "wide.webp"], 1,
         P + "cannot write 'wide.webp': a WebP image is at most 16383 pixels wide and high, not 16384x1",
         scene=GOOD),
    Case("format.ico_refused", "image formats", "`-size 61 37 -output out.ico`",
         ["-input", "scene.txt", "-size", "61", "37", "-output", "out.ico"], 1,
         P + "cannot write 'out.ico': OpenImageIO's ICO writer corrupts memory at most image widths "
             "(and ICO holds at most 256x256)", scene=GOOD,
         found="killed by SIGABRT (\"malloc(): corrupted top size\") or SIGSEGV, a temporary left: "
             "OpenImageIO 2.4.7's ICO writer overruns its buffer at most widths (1-4, 9-13, 17-21, ...)."),
    Case("format.term_refused", "image formats", "`-output out.term`", render_as("out.term"), 1,
         P + "cannot write 'out.term': '.term' draws the image on the terminal: it is not an image "
             "file format", scene=GOOD,
         found="the image was drawn on stdout as terminal escape codes, then \"the written file does "
             "not read back\"."),
    Case("format.zfile_refused", "image formats", "`-output out.zfile`", render_as("out.zfile"), 1,
         P + "cannot write 'out.zfile': OpenImageIO cannot write an RGB image file in this format", scene=GOOD),
    Case("format.null_refused", "image formats", "`-output out.null`", render_as("out.null"), 1,
         P + "cannot write 'out.null': OpenImageIO cannot write an RGB image file in this format", scene=GOOD,
         found="\"cannot write 'out.null': \" with no reason after rendering."),
    Case("format.rla_writer_loses_pixels", "image formats", "a noisy 600x600 `.rla`",
         ["-input", "scene.txt", "-size", "600", "600", "-output", "out.rla"], 1,
         P + "cannot write 'out.rla': the written image reads back with other pixels (OpenImageIO's rla writer)",
         scene=noisy_scene,
         found="exit 0 with 18 pixels of the right edge wrong (black): OpenImageIO 2.4.7's RLA "
             "run-length encoder loses them (`oiiotool in.png -o out.rla` does the same). Lossless "
             "formats are now compared pixel for pixel after encoding."),

    # ---- memory ----
    Case("memory.image_too_large_both_outputs", "memory", "`-size 65535 65535` with both outputs, `ulimit -v` 1 GiB",
         render_both(size=("65535", "65535")), 1,
         regex=r"raytracer: error: a 65535x65535 render needs 24575 MiB for its images, more than half "
               r"of this machine's \d+ MiB of memory",
         scene=GOOD, memory_limit_mb=1024, runner=image_too_large(2), timeout=5),
    Case("memory.image_too_large_colour_only", "memory", "`-size 65535 65535 -output`, `ulimit -v` 1 GiB",
         render(size=("65535", "65535")), 1,
         regex=r"raytracer: error: a 65535x65535 render needs 12287 MiB for its images, more than half "
               r"of this machine's \d+ MiB of memory",
         scene=GOOD, memory_limit_mb=1024, runner=image_too_large(1), timeout=5),
    Case("memory.image_over_address_space_limit", "memory",
         "`-size 20000 20000 -output out.png` (1.1 GiB: a format OpenImageIO encodes is held whole; a TGA is "
         "written as its rows are done) under `ulimit -v` 1 GiB", render_as("out.png", size=("20000", "20000")), 1,
         P + "out of memory", scene=GOOD, memory_limit_mb=1024, timeout=5,
         sanitized_skip="ASan's operator new reports and aborts on a failed allocation instead of "
                        "throwing std::bad_alloc, so the program's own message cannot be seen"),

    # ---- signals ----
    Case("signals.sigint_during_render", "signals", "Ctrl-C during a long render over good images",
         [], -2, runner=run_signal(signal.SIGINT), serial=True, timeout=20),
    Case("signals.sigterm_during_render", "signals", "`kill` during a long render over good images",
         [], -15, runner=run_signal(signal.SIGTERM), serial=True, timeout=20),
    Case("signals.sighup_during_render", "signals", "the terminal closing during a long render",
         [], -1, runner=run_signal(signal.SIGHUP), serial=True, timeout=20),

    Case("signals.sighup_ignored_under_nohup", "signals", "`nohup`: a hangup while SIGHUP is ignored",
         [], 0, runner=run_ignored_hangup, serial=True, timeout=30,
         found="the render died of the hangup: the handler that removes temporaries replaced the "
             "inherited SIG_IGN (src/output_file.cpp installHandlers)."),
    *[Case(f"signals.{sig.name.lower()}_during_render", "signals",
           f"{sig.name} during a long render over good images (unnamed files)",
           [], -int(sig), runner=run_signal(sig), serial=True, timeout=20,
           found=f"{sig.name} left .out.tga.XXXXXX and .depth.tga.XXXXXX behind "
                 + ("(it cannot be caught; the OOM killer and `timeout -s KILL` send it): the outputs "
                    "are now unnamed (O_TMPFILE) until they are linked into place."
                    if sig == signal.SIGKILL else "(only SIGINT, SIGTERM and SIGHUP were handled)."))
      for sig in (signal.SIGKILL, signal.SIGQUIT, signal.SIGUSR1, signal.SIGUSR2, signal.SIGALRM,
                  signal.SIGXCPU, signal.SIGPIPE)],
    *[Case(f"signals.{sig.name.lower()}_named_temporaries", "signals",
           f"{sig.name} during a long render where the temporaries have names (no O_TMPFILE)",
           [], -int(sig), runner=run_signal(sig, named=True), serial=True, timeout=20)
      for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT, signal.SIGUSR1,
                  signal.SIGUSR2, signal.SIGALRM, signal.SIGXCPU, signal.SIGPIPE)],

    # ---- controls: these must succeed ----
    Case("control.version", "controls (must succeed)", "`-version`: the version and each library's, exit 0",
         ["-version"], 0, runner=run_version),
    Case("control.ray_parameter_only", "controls (must succeed)", "`-t t.exr` alone: t through OpenImageIO",
         ["-input", "scene.txt", "-size", "4", "4", "-t", "t.exr"], 0, scene=GOOD),
    Case("control.minimal_scene", "controls (must succeed)", "the minimal scene, both outputs",
         render_both(), 0, scene=GOOD),
    Case("control.groups_1000_deep", "controls (must succeed)", "1000 nested groups: the limit",
         render(), 0, scene=lambda: deep_groups(1000)),
    Case("control.empty_counts", "controls (must succeed)", "`numMaterials 0`, `numObjects 0`",
         render_both(), 0, scene=CAM + "Materials { numMaterials 0 }\nGroup { numObjects 0 }\n"),
    Case("control.crlf_tabs_no_spaces_around_braces", "controls (must succeed)",
         "CRLF line ends, tabs, `Group{numObjects 0}`", render(), 0,
         scene="OrthographicCamera{\r\n\tcenter 0 0 10\r\n\tdirection 0 0 -1\r\n\tup 0 1 0\r\n\tsize 5}\r\n"
               "Materials{numMaterials 0}Group{numObjects 0}\r\n"),
    Case("control.extreme_finite_numbers", "controls (must succeed)",
         "`1e100` sizes and radii, `1e-100` centres and radii", render_both(), 0,
         scene="OrthographicCamera { center 0 0 1e100 direction 0 0 -1 up 0 1 0 size 1e100 }\n" + MAT
               + "Group { numObjects 3 MaterialIndex 0 Sphere { center 1e-100 0 0 radius 1e100 } "
                 "Sphere { center -1e100 1e100 -1e100 radius 1e100 } Sphere { center 0 0 0 radius 1e-100 } }\n"),
    Case("control.colours_any_finite_number", "controls (must succeed)",
         "`color 1e300 -1e300 0.5`: colours are only clamped", render(), 0,
         scene=CAM + "Background { color 1e300 -1e300 0.5 }\n"
               + "Materials { numMaterials 1 PhongMaterial { diffuseColor -5 2 1e-300 } }\nGroup { numObjects 0 }\n"),
]
