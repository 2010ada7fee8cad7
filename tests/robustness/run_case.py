#!/usr/bin/env python3
"""Runs one robustness case (cases.py) against the real raytracer executable.

    run_case.py --list | --list-serial          the case names, for CMake
    run_case.py --markdown                      ERRORS.md, generated from the table
    run_case.py --check-markdown ERRORS.md      fails if ERRORS.md is out of date
    run_case.py --raytracer EXE [--without-tmpfile EXE] --work DIR [--sanitized] --case NAME

A failing case (bad input) must, in every variant it runs in:
  - exit with the expected code within its time limit (10 s unless the case says otherwise);
  - print exactly one line on stderr, equal to the expected message (or matching its regex),
    and nothing on stdout;
  - leave its work directory exactly as it found it: no output, no temporary, and every file
    that existed before (a good image where the output goes) byte for byte unchanged.
Each such case runs twice: into an empty directory ("fresh") and over good images already
at the output paths ("existing"). A control case (exit 0) must write its outputs, print
nothing, and leave no temporary. Exit 77 means skipped (the reason is printed).
"""

import argparse
import hashlib
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))
# cases.py imports helpers from "run_case": make that this very module, not a second copy
# (a second copy would have its own Failure class, which main() would not catch).
if __name__ == "__main__":
    sys.modules.setdefault("run_case", sys.modules["__main__"])
import cases as case_table  # noqa: E402

SKIP = 77


class Skip(Exception):
    pass


class Failure(Exception):
    pass


# A valid 2x1 TGA: what "a good file already at the output path" contains.
GOOD_IMAGE = bytes([0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 1, 0, 24, 0x20]) + bytes([10, 20, 30, 40, 50, 60])


def snapshot(root):
    """Every entry below root: relative path -> (kind, mode, size, sha256)."""
    result = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            path = Path(dirpath) / name
            rel = str(path.relative_to(root))
            st = path.lstat()
            if stat.S_ISREG(st.st_mode) and st.st_size > (64 << 20):
                # Too big to hash (a sparse test input): inode, size and mtime must hold.
                digest = f"inode {st.st_ino} mtime {st.st_mtime_ns}"
            elif stat.S_ISREG(st.st_mode):
                digest = hashlib.sha256(path.read_bytes()).hexdigest()
                result[rel] = ("file", stat.S_IMODE(st.st_mode), st.st_size, digest)
            elif stat.S_ISDIR(st.st_mode):
                result[rel] = ("dir", stat.S_IMODE(st.st_mode), 0, "")
            else:
                result[rel] = ("other", stat.S_IMODE(st.st_mode), 0, "")
    return result


def describe_changes(before, after):
    lines = []
    for rel in sorted(set(before) | set(after)):
        if rel not in after:
            lines.append(f"  removed: {rel}")
        elif rel not in before:
            hint = " (a temporary left behind)" if re.search(r"(^|/)\..+\.[A-Za-z0-9]{6}", rel) else ""
            lines.append(f"  appeared: {rel} ({after[rel][2]} bytes){hint}")
        elif before[rel] != after[rel]:
            lines.append(f"  changed: {rel} ({before[rel][2]} -> {after[rel][2]} bytes)")
    return "\n".join(lines)


def temporaries(root):
    return sorted(rel for rel in snapshot(root)
                  if re.search(r"(^|/)\.[^/]+\.[A-Za-z0-9]{6}(\.[A-Za-z0-9]+)?$", rel))


class Context:
    """What a case's setup and runner get: where to work and what to run."""

    def __init__(self, raytracer, work, sanitized, without_tmpfile=None):
        self.raytracer = raytracer
        self.without_tmpfile = without_tmpfile  # see without_tmpfile.cpp
        self.work = work
        self.sanitized = sanitized

    def write(self, rel, data):
        path = self.work / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data if isinstance(data, bytes) else data.encode())
        return path

    def env(self, memory_limit_mb=None):
        env = dict(os.environ)
        env.pop("RAYTRACER_OIIO_MODULE", None)
        if self.sanitized and memory_limit_mb:
            # ASan reserves terabytes of address space, so RLIMIT_AS cannot bound it; its own
            # allocator limits do the same job: an allocation above the limit fails (and
            # operator new throws std::bad_alloc, as it would under ulimit -v).
            extra = (f"max_allocation_size_mb={memory_limit_mb}:allocator_may_return_null=1:"
                     f"hard_rss_limit_mb={memory_limit_mb}")
            env["ASAN_OPTIONS"] = (env.get("ASAN_OPTIONS", "") + ":" + extra).lstrip(":")
        return env

    def preexec(self, memory_limit_mb=None, user=None, stack_limit_kb=None, file_size_limit_kb=None):
        def limit():
            import resource
            if file_size_limit_kb:
                resource.setrlimit(resource.RLIMIT_FSIZE, (file_size_limit_kb << 10, file_size_limit_kb << 10))
            if stack_limit_kb:
                resource.setrlimit(resource.RLIMIT_STACK, (stack_limit_kb << 10, stack_limit_kb << 10))
            if memory_limit_mb and not self.sanitized:
                limit_bytes = memory_limit_mb << 20
                resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))
            if user is not None:
                os.setgroups([])
                os.setgid(user[1])
                os.setuid(user[0])
        return limit

    def run(self, args, timeout, memory_limit_mb=None, user=None, exe=None, stack_limit_kb=None,
            file_size_limit_kb=None):
        exe = exe or self.raytracer
        start = time.monotonic()
        proc = subprocess.Popen([str(exe)] + list(args), cwd=self.work, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, env=self.env(memory_limit_mb),
                                preexec_fn=self.preexec(memory_limit_mb, user, stack_limit_kb, file_size_limit_kb))
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            # SIGTERM first, so the program can remove its temporaries; then SIGKILL.
            proc.terminate()
            try:
                out, err = proc.communicate(timeout=5)
                how = "SIGTERM"
            except subprocess.TimeoutExpired:
                proc.kill()
                out, err = proc.communicate()
                how = "SIGKILL (SIGTERM was ignored for 5 s)"
            raise Failure(f"no answer within {timeout} s: a hang (stopped with {how}); "
                          f"stderr so far: {err[:500]!r}")
        return subprocess.CompletedProcess(proc.args, proc.returncode, out, err), time.monotonic() - start


def check_message(case, stderr):
    text = stderr.decode("utf-8", errors="backslashreplace")
    if not text.endswith("\n") or text.count("\n") != 1:
        raise Failure(f"stderr is not exactly one line:\n{text[:3000]}")
    line = text[:-1]
    if case.message is not None and line != case.message:
        raise Failure(f"wrong message\n  expected: {case.message}\n  actual:   {line}")
    if case.regex is not None and not re.fullmatch(case.regex, line):
        raise Failure(f"message does not match\n  expected (regex): {case.regex}\n  actual:           {line}")
    for ch in line:
        if not (0x20 <= ord(ch) < 0x7f):
            raise Failure(f"message has a non-printable character: {line!r}")


def output_paths(args):
    """The output paths a command line names (after -output and -t, the third value of -depth,
    the second of -diff)."""
    outs = []
    for i, a in enumerate(args):
        if a in ("-output", "-t") and i + 1 < len(args):
            outs.append(args[i + 1])
        if a == "-depth" and i + 3 < len(args):
            outs.append(args[i + 3])
        if a == "-diff" and i + 2 < len(args):
            outs.append(args[i + 2])
    return outs


def run_standard(case, ctx):
    """A case described by data only: scene files, a command line and the expected answer."""
    variants = ["fresh", "existing"] if case.exit != 0 else ["fresh"]
    for variant in variants:
        if ctx.work.exists():
            shutil.rmtree(ctx.work)
        ctx.work.mkdir(parents=True)
        for rel, content in case.files().items():
            ctx.write(rel, content)
        if case.setup:
            case.setup(ctx)
        protected = []
        if variant == "existing":
            for out in output_paths(case.args):
                path = ctx.work / out
                if out and path.parent.is_dir() and not path.exists() and not out.endswith("/"):
                    path.write_bytes(GOOD_IMAGE)
                    protected.append(out)
            if not protected:
                continue  # nothing to pre-create: the fresh variant said it all
        before = snapshot(ctx.work)
        proc, seconds = ctx.run(case.args, case.timeout, case.memory_limit_mb,
                                stack_limit_kb=case.stack_limit_kb, file_size_limit_kb=case.file_size_limit_kb)
        where = f"[{variant}] raytracer {' '.join(a[:60] for a in case.args)}"
        if proc.returncode != case.exit:
            changes = describe_changes(before, snapshot(ctx.work))
            raise Failure(f"{where}\nexit code {proc.returncode}, expected {case.exit}; stderr:\n"
                          f"{proc.stderr.decode(errors='backslashreplace')[:3000]}"
                          + (f"\nand the directory changed:\n{changes}" if changes and case.exit else ""))
        if proc.stdout:
            raise Failure(f"{where}\nunexpected stdout: {proc.stdout[:500]!r}")
        after = snapshot(ctx.work)
        if case.exit != 0:
            check_message(case, proc.stderr)
            changes = describe_changes(before, after)
            if changes:
                raise Failure(f"{where}\na failed run changed its directory:\n{changes}")
        else:
            if case.message is not None or case.regex is not None:
                check_message(case, proc.stderr)  # a success that says one thing (a note)
            elif proc.stderr:
                raise Failure(f"{where}\nunexpected stderr: {proc.stderr[:1000]!r}")
            for out in output_paths(case.args):
                if not (ctx.work / out).is_file() or (ctx.work / out).stat().st_size == 0:
                    raise Failure(f"{where}\noutput {out} was not written")
            if temporaries(ctx.work):
                raise Failure(f"{where}\ntemporaries left: {temporaries(ctx.work)}")
            if case.check:
                case.check(ctx)
        print(f"ok [{variant}] exit {proc.returncode} in {seconds:.2f} s"
              + (f"; kept {', '.join(protected)} unchanged" if protected else ""))
        if proc.stderr:
            print("   " + proc.stderr.decode(errors="backslashreplace").rstrip()[:400])


def markdown():
    out = [
        "# Robustness: error classes",
        "",
        "<!-- Generated by `tests/robustness/run_case.py --markdown` from `tests/robustness/cases.py`;",
        "     ctest's robustness.errors_md_up_to_date fails when this file is out of date. -->",
        "",
        "Every bad input gets one line on stderr and a non-zero exit: **2** for a bad command line,",
        "**1** for a bad scene, file system or memory problem. A scene error names",
        "`file:line:column` (counted from 1; the column counts bytes; LF, CRLF and a lone CR end",
        "a line). A failed run leaves no output, no temporary and every existing file as it was;",
        "a run replaces both images or neither. Each row is a ctest test, `robustness.<test>`;",
        "all of them also check that.",
        "",
        "The outputs are unnamed files (`O_TMPFILE`) until both are complete, so no signal,",
        "SIGKILL included, can leave anything behind. Where the file system has no `O_TMPFILE`",
        "they are hidden temporaries beside the target (`.name.XXXXXX`), removed on every",
        "catchable fatal signal; the `*_named_temporaries` and `*_named` cases run the program",
        "as there (`without_tmpfile.cpp`, a seccomp filter).",
        "",
        "Rows marked **BUG** describe what the program should do and currently does not: those",
        "tests fail until the bug is fixed. Rows marked *fixed* found a bug that has been fixed",
        "since. Both are described in the Findings section at the end.",
        "",
    ]
    current = None
    for case in case_table.CASES:
        if case.klass != current:
            current = case.klass
            out += ["", f"## {current}", "", "| test | example input | exit | message (stderr) |",
                    "|---|---|---|---|"]
        message = case.message if case.message is not None else (
            f"regex `{case.regex}`" if case.regex else "(none)")
        if case.message is not None:
            message = "`" + message.replace("|", "\\|") + "`"
        else:
            message = message.replace("|", "\\|")
        example = case.example.replace("|", "\\|").replace("\n", " ")
        bug = " **BUG**" if case.bug else (" *fixed*" if case.found else "")
        code = f"killed by {signal.Signals(-case.exit).name}" if case.exit < 0 else str(case.exit)
        if case.exit < 0:
            message = "(none: the default action of the signal, after removing the temporaries)"
        out.append(f"| `{case.name}`{bug} | {example} | {code} | {message} |")
    out += ["", "## Findings", "", "Open (the test fails until it is fixed):", ""]
    for case in case_table.CASES:
        if case.bug:
            out.append(f"- `{case.name}`: {case.bug}")
    out += ["", "Found by these tests and fixed since (the test guards against a relapse):", ""]
    for case in case_table.CASES:
        if case.found:
            out.append(f"- `{case.name}`: {case.found}")
    out.append("")
    # The record of the last long fuzzing runs (kept by hand in fuzz/RECORD.md).
    record = Path(__file__).resolve().parent / "fuzz" / "RECORD.md"
    if record.is_file():
        out += [record.read_text().rstrip("\n"), ""]
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--list-serial", action="store_true")
    parser.add_argument("--markdown", action="store_true")
    parser.add_argument("--check-markdown", type=Path)
    parser.add_argument("--raytracer", type=Path)
    parser.add_argument("--without-tmpfile", type=Path)
    parser.add_argument("--work", type=Path)
    parser.add_argument("--sanitized", action="store_true")
    parser.add_argument("--not-sanitized", dest="sanitized", action="store_false")
    parser.add_argument("--case")
    args = parser.parse_args()

    names = [c.name for c in case_table.CASES]
    if len(set(names)) != len(names):
        sys.exit("duplicate case names in cases.py")
    if args.list:
        print("\n".join(names))
        return 0
    if args.list_serial:
        print("\n".join(c.name for c in case_table.CASES if c.serial))
        return 0
    if args.markdown:
        sys.stdout.write(markdown())
        return 0
    if args.check_markdown:
        if args.check_markdown.read_text() != markdown():
            print(f"{args.check_markdown} is out of date: regenerate it with\n"
                  f"  python3 tests/robustness/run_case.py --markdown > tests/robustness/ERRORS.md")
            return 1
        print("ERRORS.md is up to date")
        return 0
    if not (args.raytracer and args.work and args.case):
        parser.error("--raytracer, --work and --case are needed to run a case")

    case = next((c for c in case_table.CASES if c.name == args.case), None)
    if case is None:
        sys.exit(f"no case named {args.case}")
    ctx = Context(args.raytracer.resolve(), (args.work / case.name).resolve(), args.sanitized,
                  args.without_tmpfile.resolve() if args.without_tmpfile else None)
    print(f"case {case.name}: {case.example}")
    if case.bug:
        print(f"known bug: {case.bug}")
    try:
        if args.sanitized and case.sanitized_skip:
            raise Skip(f"under the sanitizers: {case.sanitized_skip}")
        if args.sanitized and case.stack_limit_kb:
            # ASan's red zones make every frame several times larger; the default 8 MiB stack
            # is what a sanitized build is checked with.
            case.stack_limit_kb = max(case.stack_limit_kb, 8192)
        (case.runner or run_standard)(case, ctx)
    except Skip as e:
        print(f"SKIPPED: {e}")
        return SKIP
    except Failure as e:
        print(f"FAILED: {e}")
        return 1
    print("PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
