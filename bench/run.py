#!/usr/bin/python3
"""One-command benchmark driver for the ray caster ("Fast at every scale").

    /usr/bin/python3 bench/run.py            # full run, writes BENCHMARKS.md
    /usr/bin/python3 bench/run.py --quick    # fewer runs, no 10^6 case

Steps: build the renderer in Release (build-bench/), build the Embree baseline and
the two-TGA floor program (bench/out/build/), generate the scenes
(bench/out/scenes/), time every case with whole-process wall time and peak memory,
ours and Embree alternating in one loop, compare the images, time every
-intersect method against its error on the stress scenes, and write
BENCHMARKS.md plus bench/time_vs_error.png. See bench/README.md.
"""

import argparse
import datetime
import json
import os
import platform
import re
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import threading
import time

BENCH_DIR = os.path.dirname(os.path.abspath(__file__))
REPO_DIR = os.path.dirname(BENCH_DIR)
OUT_DIR = os.path.join(BENCH_DIR, "out")
SCENE_DIR = os.path.join(OUT_DIR, "scenes")
TOOLS_BUILD = os.path.join(OUT_DIR, "build")
IMAGE_DIR = os.path.join(OUT_DIR, "images")
RENDERER_BUILD = os.path.join(REPO_DIR, "build-bench")
COURSE_DIR = os.path.normpath(os.path.join(REPO_DIR, "..", "shared", "conformance",
                                           "assignment1"))
STRESS_MANIFEST = os.path.join(REPO_DIR, "tests", "stress", "scenes", "manifest.txt")
STRESS_REFERENCE_DIR = os.path.join(REPO_DIR, "reference_images", "stress")
PLOT_PATH = os.path.join(BENCH_DIR, "time_vs_error.png")
REPORT_PATH = os.path.join(REPO_DIR, "BENCHMARKS.md")

METHODS = ["float-algebraic", "double-algebraic", "float-geometric",
           "double-geometric", "robust", "exact"]
DEFAULT_METHOD = "exact"
# Scenes on which every -intersect method is timed (--quick: the cheaper ones).
METHOD_TIMING_CASES = ["random_1e5", "nested_8x4", "random_1e6"]
METHOD_TIMING_CASES_QUICK = ["random_1e3", "nested_8x4"]

# The course scenes at 200x200 (issue 13): our whole process at most this many times the
# two-TGA floor's.
SMALL_TARGET_RATIO = 1.5
PROGRAM_LABEL = {"ours": "ours", "embree": "Embree", "floor": "two-TGA floor"}

# "Embree" is embree_baseline in its fastest configuration (bench/README.md, "The Embree
# baseline"), named in full so that a change of the program's defaults cannot weaken it.
EMBREE_ARGS = ["-geometry", "user", "-packet", "16", "-quality", "low", "-order", "morton",
               "-transforms", "flatten", "-quadrics", "user"]


def log(msg=""):
    print(msg, flush=True)


def run_checked(cmd, cwd=REPO_DIR):
    log("$ " + " ".join(shlex.quote(c) for c in cmd))
    subprocess.run(cmd, cwd=cwd, check=True)


# ----------------------------------------------------------------------------
# TGA reading and comparison
# ----------------------------------------------------------------------------

def read_tga(path):
    """(width, height, pixel bytes B,G,R with rows from the top)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 18:
        raise ValueError("%s: shorter than a TGA header" % path)
    width = data[12] | (data[13] << 8)
    height = data[14] | (data[15] << 8)
    if data[1] != 0 or data[2] != 2 or data[16] != 24:
        raise ValueError("%s: not an uncompressed 24-bit TGA" % path)
    start = 18 + data[0]
    size = width * height * 3
    pixels = data[start:start + size]
    if len(pixels) != size:
        raise ValueError("%s: truncated pixel data" % path)
    if not data[17] & 0x20:  # bottom-left origin: flip to rows from the top
        row = width * 3
        pixels = b"".join(pixels[r * row:(r + 1) * row] for r in range(height - 1, -1, -1))
    return width, height, pixels


def compare_tga(path_a, path_b):
    """{'differ': pixels with any channel different, 'max': largest channel
    difference} or {'error': message}."""
    try:
        wa, ha, a = read_tga(path_a)
        wb, hb, b = read_tga(path_b)
    except (OSError, ValueError) as e:
        return {"error": str(e)}
    if (wa, ha) != (wb, hb):
        return {"error": "sizes differ: %dx%d vs %dx%d" % (wa, ha, wb, hb)}
    if a == b:
        return {"differ": 0, "max": 0}
    try:
        import numpy as np
        x = np.frombuffer(a, dtype=np.uint8).reshape(-1, 3).astype(np.int16)
        y = np.frombuffer(b, dtype=np.uint8).reshape(-1, 3).astype(np.int16)
        d = np.abs(x - y).max(axis=1)
        return {"differ": int(np.count_nonzero(d)), "max": int(d.max())}
    except ImportError:
        pass
    differ, biggest, row = 0, 0, wa * 3
    for r in range(ha):
        ra, rb = a[r * row:(r + 1) * row], b[r * row:(r + 1) * row]
        if ra == rb:
            continue
        for k in range(0, row, 3):
            d = max(abs(ra[k] - rb[k]), abs(ra[k + 1] - rb[k + 1]), abs(ra[k + 2] - rb[k + 2]))
            if d:
                differ += 1
                biggest = max(biggest, d)
    return {"differ": differ, "max": biggest}


# ----------------------------------------------------------------------------
# Running one process
# ----------------------------------------------------------------------------

STATS_PAIR = re.compile(r"([A-Za-z_][\w]*)\s*[=:]\s*([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)"
                        r"\s*(ms|s)?\b")


def parse_stats(stderr_text):
    """Lenient parse of the last line that starts with 'stats': key=value pairs;
    times end up as '<name>_ms' in milliseconds."""
    line = None
    for candidate in stderr_text.splitlines():
        if candidate.strip().lower().startswith("stats"):
            line = candidate
    if line is None:
        return {}
    out = {}
    body = line.split(":", 1)[1] if ":" in line.split("=")[0] else line[5:]
    for key, value, unit in STATS_PAIR.findall(body):
        v = float(value)
        key = key.lower()
        if unit == "s" and not key.endswith("_ms"):
            key, v = (key[:-2] if key.endswith("_s") else key) + "_ms", v * 1000.0
        elif unit == "ms" and not key.endswith("_ms"):
            key = key + "_ms"
        out[key] = v
    return out


class RunResult:
    def __init__(self, wall, maxrss_kib, returncode, stderr, timed_out):
        self.wall = wall
        self.maxrss_mib = maxrss_kib / 1024.0
        self.returncode = returncode
        self.stderr = stderr
        self.timed_out = timed_out
        self.stats = parse_stats(stderr)

    @property
    def ok(self):
        return self.returncode == 0 and not self.timed_out


LAUNCHER = None  # bench/out/build/measure_child, once built


def run_process(argv, timeout, err_path):
    """Run argv with stdout to /dev/null and stderr to a file; return its
    whole-process wall time and peak resident set.

    The command runs under the measure_child launcher, which forks it, waits
    with wait4() and reports ru_maxrss and the wall time: a process spawned
    straight from this driver would inherit the driver's own peak RSS in its
    ru_maxrss (Linux keeps the exec()ing process's high-water mark). Without
    the launcher the driver measures directly with os.wait4."""
    result_path = err_path + ".result"
    cmd = [LAUNCHER, result_path] + argv if LAUNCHER else argv
    if LAUNCHER:
        try:
            os.remove(result_path)
        except FileNotFoundError:
            pass
    actions = [
        (os.POSIX_SPAWN_OPEN, 0, os.devnull, os.O_RDONLY, 0),
        (os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
        (os.POSIX_SPAWN_OPEN, 2, err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644),
    ]
    done = threading.Event()
    killed = []
    t0 = time.perf_counter()
    pid = os.posix_spawn(cmd[0], cmd, os.environ, file_actions=actions)

    def on_timeout():
        if not done.is_set():
            killed.append(True)
            try:
                os.kill(pid, signal.SIGKILL)  # the launcher's child dies with it
            except ProcessLookupError:
                pass

    timer = threading.Timer(timeout, on_timeout)
    timer.start()
    _, status, usage = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    done.set()
    timer.cancel()
    code, maxrss = os.waitstatus_to_exitcode(status), usage.ru_maxrss
    if LAUNCHER:
        try:
            with open(result_path) as f:
                c, rss, w = f.read().split()
            code, maxrss, wall = int(c), int(rss), float(w)
        except (OSError, ValueError):
            if code == 0:
                code = 125  # the launcher itself failed
    with open(err_path, errors="replace") as f:
        stderr = f.read()
    return RunResult(wall, maxrss, code, stderr, bool(killed))


# ----------------------------------------------------------------------------
# Building and generating
# ----------------------------------------------------------------------------

def find_executable(root, name):
    direct = os.path.join(root, name)
    if os.path.isfile(direct) and os.access(direct, os.X_OK):
        return direct
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if not d.startswith(("CMakeFiles", "_deps"))]
        if name in filenames:
            p = os.path.join(dirpath, name)
            if os.access(p, os.X_OK):
                return p
    return None


def build_renderer(args):
    if args.raytracer:
        return os.path.abspath(args.raytracer)
    if not args.skip_build:
        run_checked(["cmake", "-S", ".", "-B", RENDERER_BUILD, "-G", "Ninja",
                     "-DCMAKE_BUILD_TYPE=Release"])
        try:
            run_checked(["cmake", "--build", RENDERER_BUILD, "--target", "raytracer"])
        except subprocess.CalledProcessError:
            log("building the 'raytracer' target failed; trying the whole project")
            run_checked(["cmake", "--build", RENDERER_BUILD])
    exe = find_executable(RENDERER_BUILD, "raytracer")
    if exe is None:
        sys.exit("run.py: no raytracer executable under %s" % RENDERER_BUILD)
    return exe


def build_tools(args):
    if not args.skip_build:
        run_checked(["cmake", "-S", BENCH_DIR, "-B", TOOLS_BUILD, "-G", "Ninja",
                     "-DCMAKE_BUILD_TYPE=Release"])
        run_checked(["cmake", "--build", TOOLS_BUILD])
    embree = None if args.no_embree else find_executable(TOOLS_BUILD, "embree_baseline")
    floor = find_executable(TOOLS_BUILD, "write_two_tgas")
    global LAUNCHER
    LAUNCHER = find_executable(TOOLS_BUILD, "measure_child")
    if LAUNCHER is None:
        log("note: measure_child was not built; peak memory includes the driver's own")
    if embree is None and not args.no_embree:
        log("note: embree_baseline was not built (Embree 3 not found); no Embree column")
    return embree, floor


def generate_scenes(args):
    cmd = [sys.executable, os.path.join(BENCH_DIR, "generate_scenes.py"), SCENE_DIR]
    if args.quick:
        cmd.append("--skip-1e6")
    if args.skip_adversarial:
        cmd.append("--skip-adversarial")
    if args.skip_new:
        cmd.append("--skip-new")
    cmd += ["--new-scale", str(args.new_scale), "--new-size", str(args.new_size),
            "--scaling-max", str(args.scaling_max)]
    if args.scaling:
        cmd.append("--scaling-only")
        run_checked(cmd)
        return []
    if not args.skip_scaling and not args.new_only and not args.exactness:
        cmd.append("--scaling")
    if args.new_only:
        cmd.append("--new-only")
        run_checked(cmd)
        return []
    if args.exactness:
        cmd.append("--exactness-only")
        run_checked(cmd)
        return []
    run_checked(cmd)
    cases = []
    with open(os.path.join(SCENE_DIR, "manifest.txt")) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                name, path, w, h, dmin, dmax = line.split()
                cases.append(dict(name=name, scene=path, w=int(w), h=int(h),
                                  dmin=dmin, dmax=dmax))
    return cases


def course_commands():
    """The course's published 200x200 command lines."""
    out = []
    with open(os.path.join(COURSE_DIR, "commands.txt")) as f:
        for line in f:
            tok = line.split()
            if not tok:
                continue
            scene = tok[tok.index("-input") + 1]
            k = tok.index("-size")
            d = tok.index("-depth")
            o = tok.index("-output")
            out.append(dict(name=os.path.splitext(scene)[0],
                            scene=os.path.join(COURSE_DIR, scene),
                            w=int(tok[k + 1]), h=int(tok[k + 2]),
                            dmin=tok[d + 1], dmax=tok[d + 2],
                            sample=os.path.join(COURSE_DIR, tok[o + 1]),
                            sample_depth=os.path.join(COURSE_DIR, tok[d + 3])))
    return out


# ----------------------------------------------------------------------------
# The benchmark
# ----------------------------------------------------------------------------

class Bench:
    def __init__(self, args, raytracer, embree, floor):
        self.args = args
        self.programs = {"ours": raytracer}
        if embree:
            self.programs["embree"] = embree
        self.floor = floor
        self.threads = str(args.threads)
        self.ours_stats = True
        self.methods = []
        self.method_notes = {}
        self.cli_issues = []
        self.err_path = os.path.join(OUT_DIR, "stderr.txt")

    # Command lines --------------------------------------------------------

    def argv(self, program, case, stem, method=None):
        color = stem + ".tga"
        depth = stem + "_depth.tga"
        if program == "floor":
            return [self.floor, color, depth]
        argv = [self.programs[program], "-input", case["scene"], "-size", str(case["w"]),
                str(case["h"]), "-output", color, "-depth", case["dmin"], case["dmax"], depth]
        # The course's own command lines name no thread count: each program picks its own
        # (ours: one per core, at most one per 65536 pixels; Embree's: one per core).
        if not case.get("sample") and not case.get("as_written"):
            argv += ["-threads", self.threads]
        if program == "embree" or self.ours_stats:
            argv.append("-stats")
        if program == "embree":
            argv += EMBREE_ARGS
        if program == "ours" and method is not None:
            argv += ["-intersect", method]
        return argv

    def probe(self):
        """Check the renderer's command line once before spending time on it."""
        probe_dir = os.path.join(OUT_DIR, "probe")
        os.makedirs(probe_dir, exist_ok=True)
        case = dict(scene=os.path.join(COURSE_DIR, "scene1_01.txt"), w=16, h=16,
                    dmin="9", dmax="10")
        stem = os.path.join(probe_dir, "probe")
        r = run_process(self.argv("ours", case, stem), 120, self.err_path)
        if not r.ok:
            self.ours_stats = False
            r2 = run_process(self.argv("ours", case, stem), 120, self.err_path)
            if not r2.ok:
                sys.exit("run.py: the renderer fails on a 16x16 render of scene1_01:\n"
                         "  %s\n%s" % (" ".join(self.argv("ours", case, stem)), r2.stderr))
            self.cli_issues.append("`-stats` is rejected (exit %d: %s); phases are not "
                                   "reported" % (r.returncode, r.stderr.strip()[:200]))
        elif not r.stats:
            self.cli_issues.append("`-stats` is accepted but printed no `stats:` line")
        rejected = {}
        for m in METHODS:
            rm = run_process(self.argv("ours", case, stem, m), 120, self.err_path)
            if rm.ok:
                self.methods.append(m)
            else:
                first = rm.stderr.strip().splitlines()[0][:160] if rm.stderr.strip() else ""
                why = "exit %d: %s" % (rm.returncode, first)
                self.method_notes[m] = "rejected (%s)" % why
                rejected.setdefault(why, []).append(m)
        for why, names in rejected.items():
            self.cli_issues.append("`-intersect` %s rejected (%s)" % (
                ", ".join("`%s`" % n for n in names), why.replace("|", "\\|")))

    # Timing loop -------------------------------------------------------------

    def time_case(self, case, keys, runs, warmup, label, make_argv=None, budget=None):
        """Warm-up rounds, then up to `runs` timed rounds of every key (a program,
        or a method of ours). The order reverses from round to round (ABBA) so
        drift hits all alike. No new round starts once the timed rounds have
        taken `budget` seconds (at least one round always runs)."""
        if make_argv is None:
            make_argv = lambda key, stem: self.argv(key, case, stem)
        case_dir = os.path.join(IMAGE_DIR, label)
        os.makedirs(case_dir, exist_ok=True)
        results = {k: [] for k in keys}
        failed = {}
        stems = {k: os.path.join(case_dir, k) for k in keys}

        def one(k):
            r = run_process(make_argv(k, stems[k]), self.args.timeout, self.err_path)
            if not r.ok:
                why = "timed out" if r.timed_out else "exit %d" % r.returncode
                failed[k] = "%s: %s" % (why, r.stderr.strip()[-300:])
                log("    %-7s FAILED (%s)" % (k, failed[k]))
            return r

        last_round = None
        for _ in range(warmup):
            last_round = sum(one(k).wall for k in keys if k not in failed)
        spent = 0.0
        for n in range(runs):
            if budget is not None and n >= 1 and spent + (last_round or 0) > budget:
                log("    (stopped after %d of %d rounds: %.0f s budget)" % (n, runs, budget))
                break
            order = keys if n % 2 == 0 else list(reversed(keys))
            this_round = 0.0
            for k in order:
                if k in failed:
                    continue
                r = one(k)
                this_round += r.wall
                if r.ok:
                    results[k].append(r)
            spent += this_round
            last_round = this_round
        summary = {k: summarize(results[k], case, failed.get(k)) for k in keys}
        log("  %-22s " % label + "  ".join(
            "%s %s" % (k, fmt_time(summary[k]["median"])) for k in keys))
        return summary, stems

    # The cases ---------------------------------------------------------------

    def run_small(self, runs, warmup):
        rows = []
        log("\n== course scenes at 200x200 with -depth (%d warm-up + %d runs)" % (warmup, runs))
        for case in course_commands():
            programs = list(self.programs) + (["floor"] if self.floor else [])
            summary, stems = self.time_case(case, programs, runs, warmup,
                                            "200_" + case["name"])
            row = dict(case=case, summary=summary)
            row["agree"] = self.agreement(stems)
            row["vs_sample"] = {}
            for p in self.programs:
                row["vs_sample"][p] = {
                    "color": compare_tga(stems[p] + ".tga", case["sample"]),
                    "depth": compare_tga(stems[p] + "_depth.tga", case["sample_depth"])}
            rows.append(row)
        return rows

    def time_programs(self, case, label, runs, warmup, budget):
        """Every program on one case, in one alternating loop: the case's row (its summary
        per program, and where our images and Embree's differ). The images are removed
        unless --keep-images."""
        summary, stems = self.time_case(case, list(self.programs), runs, warmup, label,
                                        budget=budget)
        row = dict(case=case, summary=summary, agree=self.agreement(stems))
        if not self.args.keep_images:
            remove_images(stems)
        return row

    def run_large(self, cases, runs, warmup, runs_1e6, warmup_1e6, budget):
        log("\n== 4096x4096 cases (%d warm-up + up to %d runs; %d + %d for 10^6; "
            "%.0f s per case)" % (warmup, runs, warmup_1e6, runs_1e6, budget))
        return [self.time_programs(case, "4096_" + case["name"],
                                   runs_1e6 if case["name"] == "random_1e6" else runs,
                                   warmup_1e6 if case["name"] == "random_1e6" else warmup, budget)
                for case in cases]

    def agreement(self, stems):
        if "embree" not in stems:
            return None
        return {"color": compare_tga(stems["ours"] + ".tga", stems["embree"] + ".tga"),
                "depth": compare_tga(stems["ours"] + "_depth.tga",
                                     stems["embree"] + "_depth.tga")}

    # Exactness where doubles cannot decide (bench/exactness_scenes.py) -------

    def run_exactness(self, runs, warmup, budget, baseline, baseline_runs):
        """Each pathological case and its yardstick, alternating in one loop (ABBA),
        as the course's command lines are run (no -threads). With a baseline
        renderer (--exactness-baseline), the same pair once more with it, in its
        own loop: the figures before and after."""
        cases = {}
        with open(os.path.join(SCENE_DIR, "exactness_manifest.txt")) as f:
            for line in f:
                if line.strip() and not line.startswith("#"):
                    name, path, w, h, dmin, dmax, yardstick = line.split()
                    cases[name] = dict(name=name, scene=path, w=int(w), h=int(h), dmin=dmin,
                                       dmax=dmax, as_written=True,
                                       yardstick=None if yardstick == "-" else yardstick)
        if self.args.exactness and self.args.only:
            wanted = {n for n in cases if re.search(self.args.only, n)}
        else:
            wanted = set(cases)
        log("\n== exactness where doubles cannot decide: each case beside its yardstick "
            "(%d warm-up + up to %d runs, %.0f s per pair)" % (warmup, runs, budget))
        rows = []
        for name, case in cases.items():
            if not case["yardstick"] or name not in wanted:
                continue
            yard = cases[case["yardstick"]]
            row = dict(case=case, yardstick=yard["name"])
            programs = [("after", self.programs["ours"], runs, warmup)]
            if baseline:
                programs.append(("before", baseline, baseline_runs, 0))
            for label, program, n, w in programs:
                scenes = {"case": case, "yardstick": yard}

                def make_argv(key, stem, program=program, scenes=scenes):
                    argv = self.argv("ours", scenes[key], stem)
                    argv[0] = program
                    return argv

                summary, stems = self.time_case(case, ["case", "yardstick"], n, w,
                                                "exactness_%s_%s" % (label, name),
                                                make_argv=make_argv, budget=budget)
                row[label] = summary
                if label == "after":
                    row["same_image"] = {
                        "color": compare_tga(stems["case"] + ".tga", stems["yardstick"] + ".tga"),
                        "depth": compare_tga(stems["case"] + "_depth.tga",
                                             stems["yardstick"] + "_depth.tga")}
            rows.append(row)
        return rows

    # Time against error ------------------------------------------------------

    def run_methods(self, cases, large, runs, budget, timing_names):
        """Time every method on `timing_names`; random_1e6 only if our default
        method took at most --method-1e6-limit seconds on it."""
        by_name = {c["name"]: c for c in cases}
        ours_median = {row["case"]["name"]: row["summary"]["ours"]["median"] for row in large}
        names, notes = [], []
        for name in timing_names:
            if name not in by_name:
                continue
            if name == "random_1e6":
                t = ours_median.get(name)
                if t is None or t > self.args.method_1e6_limit:
                    notes.append("`random_1e6` left out of the method timing: our default "
                                 "method took %s there (limit %.0f s, `--method-1e6-limit`)"
                                 % (fmt_time(t), self.args.method_1e6_limit))
                    continue
            names.append(name)
        log("\n== -intersect methods: time (up to %d runs, %.0f s per scene) and error" %
            (runs, budget))
        timing = {m: {} for m in self.methods}
        for name in names:
            case = by_name[name]
            summary, _ = self.time_case(
                case, list(self.methods), runs, 0, "methods_" + name,
                make_argv=lambda m, stem, case=case: self.argv("ours", case, stem, m),
                budget=budget)
            for m in self.methods:
                timing[m][name] = summary[m]
            if not self.args.keep_images:
                shutil.rmtree(os.path.join(IMAGE_DIR, "methods_" + name), ignore_errors=True)
        errors, stress_notes = self.stress_errors()
        return dict(timing=timing, errors=errors, notes=notes + stress_notes,
                    timing_cases=names)

    def stress_errors(self):
        notes = []
        if not os.path.isfile(STRESS_MANIFEST):
            notes.append("no stress manifest at `%s`: error column not measured" %
                         os.path.relpath(STRESS_MANIFEST, REPO_DIR))
            return None, notes
        scenes = []
        with open(STRESS_MANIFEST) as f:
            for line in f:
                tok = line.split()
                if not tok or tok[0].startswith("#"):
                    continue
                if len(tok) < 5:
                    notes.append("manifest line not understood: `%s`" % line.strip())
                    continue
                name = os.path.splitext(os.path.basename(tok[0]))[0]
                ref = os.path.join(STRESS_REFERENCE_DIR, name + ".tga")
                ref_depth = os.path.join(STRESS_REFERENCE_DIR, name + "_depth.tga")
                if not (os.path.isfile(ref) and os.path.isfile(ref_depth)):
                    notes.append("`%s`: no reference images in `%s`; skipped" %
                                 (tok[0], os.path.relpath(STRESS_REFERENCE_DIR, REPO_DIR)))
                    continue
                scenes.append(dict(name=name, scene=os.path.join(os.path.dirname(
                    STRESS_MANIFEST), tok[0]), w=int(tok[1]), h=int(tok[2]),
                    dmin=tok[3], dmax=tok[4], ref=ref, ref_depth=ref_depth))
        if not scenes:
            notes.append("no stress scene with reference images: error column not measured")
            return None, notes
        out_dir = os.path.join(OUT_DIR, "stress")
        errors = {}
        for m in self.methods:
            total = dict(color=0, depth=0, max_depth=0, scenes=0, failed=[], per_scene={})
            os.makedirs(os.path.join(out_dir, m), exist_ok=True)
            for s in scenes:
                stem = os.path.join(out_dir, m, s["name"])
                r = run_process(self.argv("ours", s, stem, m), self.args.timeout, self.err_path)
                if not r.ok:
                    total["failed"].append(s["name"])
                    continue
                c = compare_tga(stem + ".tga", s["ref"])
                d = compare_tga(stem + "_depth.tga", s["ref_depth"])
                if "error" in c or "error" in d:
                    total["failed"].append(s["name"])
                    notes.append("%s / %s: %s" % (m, s["name"], c.get("error") or d.get("error")))
                    continue
                total["color"] += c["differ"]
                total["depth"] += d["differ"]
                total["max_depth"] = max(total["max_depth"], d["max"])
                total["scenes"] += 1
                total["per_scene"][s["name"]] = (c["differ"], d["differ"], d["max"])
            errors[m] = total
            log("  stress %-17s colour %d px, depth %d px, max depth error %d (%d scenes)" %
                (m, total["color"], total["depth"], total["max_depth"], total["scenes"]))
        return errors, notes


def summarize(results, case, failure):
    if not results:
        return dict(median=None, min=None, max=None, peak_mib=None, mrays=None,
                    mrays_render=None, phases={}, runs=0, failure=failure)
    walls = [r.wall for r in results]
    med = statistics.median(walls)
    rays = case["w"] * case["h"]
    phases = {}
    for key in results[0].stats:
        if key.endswith("_ms"):
            vals = [r.stats[key] for r in results if key in r.stats]
            phases[key[:-3]] = statistics.median(vals)
    stat_rays = [r.stats.get("rays") for r in results if r.stats.get("rays")]
    if stat_rays:
        rays = stat_rays[0]
    render_ms = phases.get("render")
    return dict(median=med, min=min(walls), max=max(walls),
                peak_mib=max(r.maxrss_mib for r in results),
                mrays=rays / med / 1e6,
                mrays_render=(rays / (render_ms / 1000.0) / 1e6) if render_ms else None,
                phases=phases, runs=len(results), failure=failure)


# ----------------------------------------------------------------------------
# Report
# ----------------------------------------------------------------------------

def fmt_time(t):
    if t is None:
        return "n/a"
    return "%.1f ms" % (t * 1000) if t < 1 else "%.2f s" % t


def fmt_range(s):
    if s["min"] is None:
        return "n/a"
    if s["max"] < 1:
        return "%.1f–%.1f ms" % (s["min"] * 1000, s["max"] * 1000)
    return "%.2f–%.2f s" % (s["min"], s["max"])


def fmt_phases(phases):
    if not phases:
        return "–"
    return " / ".join("%s %.0f" % (k, v) if v >= 10 else "%s %.1f" % (k, v)
                      for k, v in phases.items())


def fmt_ratio(a, b):
    if not a or not b:
        return "n/a"
    return "%.2f" % (a / b)


def fmt_cmp(c):
    if c is None:
        return "n/a"
    if "error" in c:
        return "error: " + c["error"]
    return "%d" % c["differ"] + (" (max %d)" % c["max"] if c["differ"] else "")


def machine_info():
    info = {}
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            k, _, v = line.partition(":")
            if k.strip() in ("Model name", "CPU(s)", "Thread(s) per core", "Hypervisor vendor"):
                info[k.strip()] = v.strip()
    except OSError:
        pass
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    info["memory"] = "%.1f GiB" % (int(line.split()[1]) / 1024 / 1024)
    except OSError:
        pass
    info["kernel"] = platform.release()
    try:
        info["compiler"] = subprocess.run(["c++", "--version"], capture_output=True,
                                          text=True).stdout.splitlines()[0]
    except (OSError, IndexError):
        pass
    try:
        with open(os.path.join(TOOLS_BUILD, "CMakeCache.txt")) as f:
            for line in f:
                if line.startswith("embree_DIR:"):
                    info["embree"] = os.path.basename(line.strip().split("=", 1)[1])
    except OSError:
        pass
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO_DIR,
                             capture_output=True, text=True)
        info["commit"] = rev.stdout.strip() if rev.returncode == 0 else "(no commit yet)"
        # The run's own outputs do not count: the plot is rewritten before this is asked.
        dirty = subprocess.run(["git", "status", "--porcelain", "--", ".",
                                ":(exclude)BENCHMARKS.md", ":(exclude)bench/time_vs_error.png",
                                ":(exclude)bench/scaling_spheres.png",
                                ":(exclude)bench/scaling_resolution.png"],
                               cwd=REPO_DIR, capture_output=True, text=True).stdout.strip()
        if dirty:
            info["commit"] += " (working tree has uncommitted changes)"
    except OSError:
        pass
    return info


def make_plot(methods, timing_cases, timing, errors):
    """x = summed median time on the timing scenes, y = differing pixels."""
    points = []
    for m in methods:
        t = [timing[m][c]["median"] for c in timing_cases if timing[m][c]["median"]]
        if len(t) != len(timing_cases) or not errors or m not in errors:
            continue
        points.append((m, sum(t), errors[m]["color"] + errors[m]["depth"]))
    if not points:
        return False
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("note: matplotlib is not available to %s; no plot" % sys.executable)
        return False
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for m, x, y in points:
        ax.scatter([x], [y], s=40, zorder=3)
        ax.annotate(m, (x, y), textcoords="offset points", xytext=(6, 4), fontsize=9)
    ax.set_xlabel("time: summed median wall time on %s (s)" % ", ".join(timing_cases))
    ax.set_ylabel("differing pixels on the stress scenes (colour + depth)")
    if max(p[2] for p in points) > 0:
        ax.set_yscale("symlog", linthresh=1)
    ax.set_ylim(bottom=-0.5)
    ax.grid(True, alpha=0.3)
    ax.set_title("-intersect methods: time against error")
    fig.tight_layout()
    fig.savefig(PLOT_PATH)
    plt.close(fig)
    return True


def write_report(args, bench, info, small, large, methods, elapsed, started, load,
                 exactness_lines=()):
    L = []
    w = L.append
    w("# Benchmarks")
    w("")
    w("Written by `bench/run.py` (see `bench/README.md` for the cases and what is measured).")
    w("")
    w("- Date: %s; whole run took %.1f min." % (started, elapsed / 60))
    w("- Command: `%s`%s" % (" ".join(shlex.quote(a) for a in [sys.executable] + sys.argv),
                              " (quick mode: fewer runs, no 10^6 case)" if args.quick else ""))
    w("- Machine: %s, %s CPU(s), %s threads per core%s; %s memory; Linux %s." % (
        info.get("Model name", "?"), info.get("CPU(s)", "?"),
        info.get("Thread(s) per core", "?"),
        " (%s guest)" % info["Hypervisor vendor"] if "Hypervisor vendor" in info else "",
        info.get("memory", "?"), info.get("kernel", "?")))
    w("- Software: %s; %s; renderer commit %s." % (
        info.get("compiler", "?"), info.get("embree", "Embree not found"),
        info.get("commit", "?")))
    w("- Embree: `bench/embree_baseline.cpp` run as `embree_baseline %s`." % " ".join(EMBREE_ARGS))
    w("- Load average (1 min) at start %.2f, at end %.2f: the machine is shared, so only "
      "ratios measured in the same loop are meaningful." % load)
    w("- Both programs get `-threads %s` in the 4096x4096 cases; the 200x200 cases run the "
      "course's command lines as written, so each program picks its own thread count. "
      "Times are whole-process wall time "
      "(fork to exit) and peak memory is the process's `ru_maxrss`, both measured by "
      "`bench/measure_child.c`; Mrays/s is W·H over the median wall time (render: over "
      "the `render` phase). Phases are the medians of what `-stats` printed, in ms. "
      "Runs per 4096x4096 case: %d warm-up + up to %d (10^6: %d + up to %d), no new "
      "round after %.0f s of timed rounds in a case." % (
          bench.threads, bench.plan["warmup"], bench.plan["runs"], bench.plan["warmup_1e6"],
          bench.plan["runs_1e6"], bench.plan["case_budget"]))
    if bench.cli_issues:
        w("- Renderer command-line issues seen: " + "; ".join(bench.cli_issues) + ".")
    w("")

    # 200x200
    w("## Course scenes at 200x200 with `-depth`")
    w("")
    w("Target: at most %.1fx the time of a process that only writes two 200x200 TGAs "
      "(`bench/write_two_tgas.c`)." % SMALL_TARGET_RATIO)
    w("")
    w("| scene | ours median (min–max) | two-TGA floor | ours / floor | target met | "
      "Embree median | ours / Embree | ours peak MiB | ours phases (ms) |")
    w("|---|---|---|---|---|---|---|---|---|")
    for row in small:
        s = row["summary"]
        o, fl, e = s["ours"], s.get("floor"), s.get("embree")
        ratio = o["median"] / fl["median"] if o["median"] and fl and fl["median"] else None
        w("| %s | %s (%s) | %s | %s | %s | %s | %s | %s | %s |" % (
            row["case"]["name"], fmt_time(o["median"]), fmt_range(o),
            fmt_time(fl["median"]) if fl else "n/a",
            "%.2f" % ratio if ratio else "n/a",
            ("yes" if ratio <= SMALL_TARGET_RATIO else "**no**") if ratio else "n/a",
            fmt_time(e["median"]) if e else "n/a",
            fmt_ratio(o["median"], e["median"]) if e else "n/a",
            "%.1f" % o["peak_mib"] if o["peak_mib"] else "n/a", fmt_phases(o["phases"])))
    w("")
    w("Pixels that differ from the course's sample results (`output1_0N.tga`, "
      "`depth1_0N.tga`; the conformance README says an exact renderer differs at "
      "0, 0, 0, 0, 0, 0, 0 colour and 8, 16, 0, 16, 14, 0, 0 depth pixels), "
      "and between ours and Embree:")
    w("")
    w("| scene | ours colour | ours depth | Embree colour | Embree depth | "
      "ours vs Embree colour | ours vs Embree depth |")
    w("|---|---|---|---|---|---|---|")
    for row in small:
        vs, ag = row["vs_sample"], row["agree"]
        e = vs.get("embree")
        w("| %s | %s | %s | %s | %s | %s | %s |" % (
            row["case"]["name"], fmt_cmp(vs["ours"]["color"]), fmt_cmp(vs["ours"]["depth"]),
            fmt_cmp(e["color"]) if e else "n/a", fmt_cmp(e["depth"]) if e else "n/a",
            fmt_cmp(ag["color"]) if ag else "n/a", fmt_cmp(ag["depth"]) if ag else "n/a"))
    w("")

    # 4096x4096
    w("## 4096x4096 cases (`-output` and `-depth`)")
    w("")
    w("| case | program | runs | median | min–max | peak MiB | Mrays/s (wall) | "
      "Mrays/s (render) | phases (ms) | ours / Embree |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for row in large:
        s = row["summary"]
        e = s.get("embree")
        for p in bench.programs:
            x = s[p]
            if x["median"] is None:
                w("| %s | %s | 0 | failed: %s | | | | | | |" % (
                    row["case"]["name"], PROGRAM_LABEL[p],
                    (x["failure"] or "").replace("|", "\\|").replace("\n", " ")[:200]))
                continue
            w("| %s | %s | %d | %s | %s | %.0f | %.1f | %s | %s | %s |" % (
                row["case"]["name"], PROGRAM_LABEL[p], x["runs"], fmt_time(x["median"]),
                fmt_range(x), x["peak_mib"], x["mrays"],
                "%.1f" % x["mrays_render"] if x["mrays_render"] else "–",
                fmt_phases(x["phases"]),
                fmt_ratio(x["median"], e["median"]) if p == "ours" and e else ""))
    w("")
    if "embree" in bench.programs:
        w("Image agreement, ours against Embree (differing pixels; Embree works in single "
          "precision, so small differences at silhouettes and at equal-depth ties are "
          "expected and are not failures):")
        w("")
        w("| case | colour | depth |")
        w("|---|---|---|")
        for row in large:
            ag = row["agree"]
            w("| %s | %s | %s |" % (row["case"]["name"], fmt_cmp(ag["color"]),
                                    fmt_cmp(ag["depth"])))
        w("")

    write_adversarial_section(w, bench, getattr(bench, "adversarial", []))

    # Time against error
    w("## Time against error (`-intersect`)")
    w("")
    if methods is None:
        w("Not measured: %s." % ("`--skip-methods`" if args.skip_methods else
                                 "the renderer accepted no `-intersect` method"))
    else:
        tc = methods["timing_cases"]
        errors = methods["errors"]
        w("Time: median wall time at 4096x4096 on each scene. Error: pixels that differ from "
          "the reference images of the stress scenes (`tests/stress/scenes/manifest.txt`, "
          "`reference_images/stress/`), summed over the scenes, and the largest depth-byte "
          "error.")
        w("")
        w("| method | " + " | ".join(tc) + " | total | colour px | depth px | "
          "max depth error | stress scenes |")
        w("|---|" + "---|" * (len(tc) + 5))
        for m in METHODS:
            if m not in bench.methods:
                w("| %s | %s |" % (m, bench.method_notes.get(m, "not run")) +
                  " |" * (len(tc) + 4))
                continue
            t = [methods["timing"][m][c]["median"] for c in tc]
            total = sum(t) if all(t) else None
            err = errors.get(m) if errors else None
            w("| %s%s | %s | %s | %s |" % (
                m, " (default)" if m == DEFAULT_METHOD else "",
                " | ".join(fmt_time(x) for x in t), fmt_time(total),
                " | ".join([str(err["color"]), str(err["depth"]), str(err["max_depth"]),
                            str(err["scenes"]) + (" (%d failed)" % len(err["failed"])
                                                  if err["failed"] else "")])
                if err else "n/a | n/a | n/a | 0"))
        w("")
        for n in methods["notes"]:
            w("- " + n)
        if methods["notes"]:
            w("")
        if methods.get("plot"):
            w("![time against error](bench/time_vs_error.png)")
            w("")
            w("[bench/time_vs_error.png](bench/time_vs_error.png): x = total time, "
              "y = differing pixels (colour + depth), one point per method.")
        else:
            w("No plot: the error column was not measured.")
        w("")
    L += list(exactness_lines)
    with open(REPORT_PATH, "w") as f:
        f.write("\n".join(L))
    log("\nwrote %s" % REPORT_PATH)


def exactness_report(rows, baseline):
    """Markdown lines for the exactness cases."""
    L = ["## Exactness where doubles cannot decide (`bench/exactness_scenes.py`)", "",
         "200x200 with `-output` and `-depth`, the course's command-line form (no "
         "`-threads`). Each case runs in one loop with its yardstick, a scene of the same "
         "size that doubles decide; ratio = case median / yardstick median. Targets: a far "
         "camera at most 3x the near one, the inseparable shells at most 10x the separated "
         "ones, equal values written apart as cheap as exact duplicates. The last column "
         "counts differing pixels: a far camera sees its yardstick's images (the oblique one's "
         "depth window is moved by a whole number near the irrational shift, so only its "
         "colour image is the same); the shells' yardstick is another scene.", ""]
    head = "| case | yardstick | case median | yardstick median | ratio |"
    rule = "|---|---|---|---|---|"
    if baseline:
        head += " before: case | before: yardstick | before: ratio |"
        rule += "---|---|---|"
    L += [head + " same image as the yardstick (colour, depth) |", rule + "---|"]
    for row in rows:
        a = row["after"]
        cells = [row["case"]["name"], row["yardstick"], fmt_time(a["case"]["median"]),
                 fmt_time(a["yardstick"]["median"]),
                 fmt_ratio(a["case"]["median"], a["yardstick"]["median"])]
        if baseline:
            b = row.get("before")
            cells += ([fmt_time(b["case"]["median"]), fmt_time(b["yardstick"]["median"]),
                       fmt_ratio(b["case"]["median"], b["yardstick"]["median"])]
                      if b else ["n/a"] * 3)
        same = row.get("same_image", {})
        cells.append("%s, %s" % (fmt_cmp(same.get("color", {"error": "n/a"})),
                                 fmt_cmp(same.get("depth", {"error": "n/a"}))))
        L.append("| " + " | ".join(cells) + " |")
    L.append("")
    return L


def to_json(obj):
    if isinstance(obj, RunResult):
        return obj.__dict__
    return str(obj)

# ----------------------------------------------------------------------------
# Adversarial shapes for the image-plane grid (stacks, shells, one cell)
# ----------------------------------------------------------------------------
# Scenes whose shape, not their size, used to make the orthographic grid quadratic; written
# by generate_scenes.py into adversarial_manifest.txt, timed like the large cases (ours and
# Embree, both images) and reported in their own section.

ADVERSARIAL_MANIFEST = os.path.join(SCENE_DIR, "adversarial_manifest.txt")


def adversarial_cases():
    cases = []
    if not os.path.exists(ADVERSARIAL_MANIFEST):
        return cases
    with open(ADVERSARIAL_MANIFEST) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                name, path, w, h, dmin, dmax = line.split()
                cases.append(dict(name=name, scene=path, w=int(w), h=int(h), dmin=dmin, dmax=dmax))
    return cases


def run_adversarial(bench, cases, runs, warmup, budget):
    rows = []
    log("\n== adversarial shapes (%d warm-up + up to %d runs, %.0f s per case)" % (warmup, runs, budget))
    for case in cases:
        summary, stems = bench.time_case(case, list(bench.programs), runs, warmup,
                                         "adversarial_" + case["name"], budget=budget)
        rows.append(dict(case=case, summary=summary, agree=bench.agreement(stems)))
        if not bench.args.keep_images:
            for p in bench.programs:
                for suffix in (".tga", "_depth.tga"):
                    try:
                        os.remove(stems[p] + suffix)
                    except FileNotFoundError:
                        pass
    return rows


def write_adversarial_section(w, bench, rows):
    if not rows:
        return
    w("## Adversarial shapes for the image-plane grid")
    w("")
    w("Stacks along the view axis, nearly concentric shells, all spheres in one cell, a stack "
      "among dust (`bench/generate_scenes.py`, `write_adversarial`): before the grid left out "
      "hidden discs and ended long lists in a tree, 8,000 stacked spheres took 21 s and 4.8 GiB "
      "and 46,341 crashed.")
    w("")
    w("| case | size | program | runs | median | min–max | peak MiB | phases (ms) | "
      "differing px vs Embree (colour, depth) |")
    w("|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        c, s, ag = row["case"], row["summary"], row["agree"]
        for p in bench.programs:
            x = s[p]
            size = "%dx%d" % (c["w"], c["h"])
            if x["median"] is None:
                w("| %s | %s | %s | 0 | failed: %s | | | | |" % (
                    c["name"], size, PROGRAM_LABEL[p],
                    (x["failure"] or "").replace("|", "\\|").replace("\n", " ")[:200]))
                continue
            agree = ("%s, %s" % (fmt_cmp(ag["color"]), fmt_cmp(ag["depth"]))
                     if p == "ours" and ag else "")
            w("| %s | %s | %s | %d | %s | %s | %.0f | %s | %s |" % (
                c["name"], size, PROGRAM_LABEL[p], x["runs"], fmt_time(x["median"]),
                fmt_range(x), x["peak_mib"], fmt_phases(x["phases"]), agree))
    w("")


# ----------------------------------------------------------------------------
# The new paths: perspective, meshes, transforms, cylinders and cones
# ----------------------------------------------------------------------------
# Cases written by bench/new_path_scenes.py (through generate_scenes.py) into
# new_manifest.txt; timed ours against Embree in one alternating loop per case, then the
# Embree alternatives that the world path offers (to show the default is Embree's
# fastest), then every -intersect method against the default's images.

NEW_MANIFEST = os.path.join(SCENE_DIR, "new_manifest.txt")
NEW_BLOCK_BEGIN = "<!-- new paths block: written by bench/run.py (--new-only rewrites only this) -->"
NEW_BLOCK_END = "<!-- end of the new paths block -->"
# Embree's alternatives, each timed against the default on the case it concerns.
EMBREE_VARIANTS = [
    ("transformed_1e5", "instance", ["-transforms", "instance"],
     "one Embree scene per group of spheres, instanced with the group's matrix"),
    ("persp_random_1e5", "sphere-point", ["-geometry", "sphere-point"],
     "Embree's own RTC_GEOMETRY_TYPE_SPHERE_POINT"),
    ("cyl_cone_1e5_persp", "tessellate-16", ["-quadrics", "tessellate", "-segments", "16"],
     "cylinders and cones as triangles, 16 segments around (a different image: facets)"),
    ("cyl_cone_1e5_ortho", "tessellate-16", ["-quadrics", "tessellate", "-segments", "16"],
     "as above, orthographic"),
]
# Where the -intersect methods are compared on the new paths.
NEW_METHOD_CASES = ["persp_random_1e5", "mesh_1e6_persp", "transformed_1e5",
                    "cyl_cone_1e5_ortho", "cyl_cone_1e5_persp"]
# What each path does with -intersect (from the sources: sphere.cpp, triangle.cpp,
# capped_quadric.cpp, transform.cpp).
NEW_METHOD_NOTES = [
    "Spheres (both cameras) take every method as named.",
    "Triangles, cylinders and cones have two behaviours: `exact` settles what the "
    "bounded double filter cannot decide with exact arithmetic; every other method "
    "decides it with the doubles as they are (triangles) or counts it as a miss "
    "(cylinders and cones: `CappedQuadric::intersect`); the float/double and "
    "algebraic/geometric distinctions do not apply to their hit tests.",
    "Inside a `Transform` the child is intersected with a ray that carries no camera "
    "context, that is by the robust method in double, whatever `-intersect` says.",
    "The single-precision methods also turn t into the depth byte in single precision "
    "(`renderer.cpp`, as such a renderer would): their few depth pixels off by 1 on the "
    "mesh, transformed and cylinder cases come from that, not from the hit tests.",
]


def new_cases():
    cases = []
    if not os.path.exists(NEW_MANIFEST):
        return cases
    with open(NEW_MANIFEST) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                name, path, w, h, dmin, dmax = line.split()
                cases.append(dict(name=name, scene=path, w=int(w), h=int(h), dmin=dmin,
                                  dmax=dmax))
    return cases


def remove_images(stems):
    for stem in stems.values():
        for suffix in (".tga", "_depth.tga"):
            try:
                os.remove(stem + suffix)
            except FileNotFoundError:
                pass


def run_new_paths(bench, cases, runs, warmup, runs_1e6, warmup_1e6, budget, method_runs,
                  method_budget, skip_methods, skip_variants):
    out = dict(cases=[], variants=[], methods=[])
    log("\n== new paths (%d warm-up + up to %d runs; %d + %d for 10^6; %.0f s per case)" %
        (warmup, runs, warmup_1e6, runs_1e6, budget))
    for case in cases:
        big = "1e6" in case["name"]
        out["cases"].append(bench.time_programs(case, "new_" + case["name"],
                                                runs_1e6 if big else runs,
                                                warmup_1e6 if big else warmup, budget))
    by_name = {c["name"]: c for c in cases}
    if "embree" in bench.programs and not skip_variants:
        log("\n== Embree's alternatives on the new paths")
        for name, label, extra, what in EMBREE_VARIANTS:
            if name not in by_name:
                continue
            case = by_name[name]
            keys = ["default", label, "ours"]

            def make_argv(key, stem, case=case, extra=extra):
                if key == "ours":
                    return bench.argv("ours", case, stem)
                return bench.argv("embree", case, stem) + (extra if key != "default" else [])

            summary, stems = bench.time_case(case, keys, runs, warmup,
                                             "variant_%s_%s" % (name, label),
                                             make_argv=make_argv, budget=budget)
            agree = {k: {"color": compare_tga(stems["ours"] + ".tga", stems[k] + ".tga"),
                         "depth": compare_tga(stems["ours"] + "_depth.tga",
                                              stems[k] + "_depth.tga")}
                     for k in ("default", label)}
            out["variants"].append(dict(case=case, label=label, what=what, summary=summary,
                                        agree=agree))
            if not bench.args.keep_images:
                remove_images(stems)
    if not skip_methods and bench.methods:
        log("\n== -intersect methods on the new paths (up to %d runs, %.0f s per case)" %
            (method_runs, method_budget))
        for name in NEW_METHOD_CASES:
            if name not in by_name:
                continue
            case = by_name[name]
            summary, stems = bench.time_case(
                case, list(bench.methods), method_runs, 0, "new_methods_" + name,
                make_argv=lambda m, stem, case=case: bench.argv("ours", case, stem, m),
                budget=method_budget)
            ref = stems.get(DEFAULT_METHOD)
            errors = {}
            for m in bench.methods:
                errors[m] = {"color": compare_tga(stems[m] + ".tga", ref + ".tga"),
                             "depth": compare_tga(stems[m] + "_depth.tga", ref + "_depth.tga")}
            out["methods"].append(dict(case=case, summary=summary, errors=errors))
            if not bench.args.keep_images:
                remove_images(stems)
    return out


def comparison_table(rows):
    """Ours against Embree, a row per case (time_programs' rows), then an empty line."""
    L = ["| case | size | ours | Embree | **ours / Embree** | runs | ours peak MiB | "
         "Embree peak MiB | ours phases (ms) | Embree phases (ms) | differing px "
         "(colour, depth) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        c, s, ag = row["case"], row["summary"], row["agree"]
        o, e = s["ours"], s.get("embree")

        def cell(x):
            if x is None:
                return "n/a"
            if x["median"] is None:
                return "failed: " + (x["failure"] or "").replace("|", "\\|").replace("\n", " ")[:120]
            return fmt_time(x["median"])

        L.append("| %s | %dx%d | %s | %s | **%s** | %s | %s | %s | %s | %s | %s |" % (
            c["name"], c["w"], c["h"], cell(o), cell(e),
            fmt_ratio(o["median"], e["median"] if e else None),
            "%d, %d" % (o["runs"], e["runs"] if e else 0),
            "%.0f" % o["peak_mib"] if o["peak_mib"] else "n/a",
            "%.0f" % e["peak_mib"] if e and e["peak_mib"] else "n/a",
            fmt_phases(o["phases"]), fmt_phases(e["phases"]) if e else "–",
            "%s, %s" % (fmt_cmp(ag["color"]), fmt_cmp(ag["depth"])) if ag else "n/a"))
    L.append("")
    return L


def new_paths_report(bench, res, note=None):
    L = [NEW_BLOCK_BEGIN, "## The new paths: perspective, meshes, transforms, cylinders and cones",
         ""]
    if note:
        L += [note, ""]
    L += ["Cases from `bench/new_path_scenes.py` (generated in the benchmark step, never "
          "committed), flat-shaded (no lights), `-output` and `-depth`, `-threads %s`; "
          "whole-process wall time, ours and Embree alternating in one loop per case "
          "(ABBA), medians; ratio = our median / Embree's. Embree is `embree_baseline`'s "
          "world path in its fastest configuration (native triangles, transformed spheres "
          "as one user geometry that moves each ray itself, user-geometry spheres and capped cones, `rtcIntersect16` over 4x4 "
          "tiles, parallel readers; `bench/README.md`)." % bench.threads, ""]
    L += comparison_table(res["cases"])
    L += ["Where ours loses (perf record -g at 1024x1024 to 2048x2048, 2026-12-22, after this round's changes):", "",
          "- Perspective spheres: the packet walk of the four-wide BVH (about 59% of the profile, mostly cache misses on leaf entries and nodes); making the rays (about 6%) and the tile loop (about 7%). An unlit scene seen from outside every sphere no longer bounds a normal at any pixel (`back_faces.h`). Embree walks an 8-wide BVH with 16-ray packets. At 10^6 the parse and the BVH build are most of the rest.",
          "- Meshes: under the orthographic camera the plane grid (render kernel about a quarter, `cellRange` about 10%, sorting and filling the lists about 10%), the exact unit normals (8-11%), the .obj parse (about 6%) and page faults (about 5%); under the perspective camera the BVH walk (about 16%), the triangle test (about 14%) and `boundingBox()` (called three times a triangle, once in a serial loop of the flattening). Memory: a `Triangle` 64 B, exact vertex decimals 48 B a vertex, grid entry and kernel data 64 B a triangle.",
          "- Transforms: the packet walk (about a third) and the object-space sphere test (about 23%: `boundedDiscriminantAnyLength`, `nearestT`, `objectRay`); a sphere below a Transform is filtered by the ball around its ellipsoid, and a float test of the ellipsoid itself would cull more.",
          "- Cylinders and cones: the bounded filter (`CappedQuadric::filtered`, about 41% under the perspective camera, spread over its arithmetic), the packet walk (about 20%) and the bounding-sphere test (about 9%: the BVH's boxes still offer rays that miss the solid's sphere); under the orthographic camera the filter, then the grid walk and `normalError`. The solids still lie in file order, not in the accelerators' order.",
          ""]
    if res["variants"]:
        L += ["Embree's alternatives, each in one loop with Embree's default and ours on the "
              "case it concerns (ratio = alternative / default; differing pixels against "
              "ours):", "",
              "| case | alternative | what | default | alternative | alternative / default "
              "| default's differing px | alternative's differing px | peak MiB (default, "
              "alternative) |", "|---|---|---|---|---|---|---|---|---|"]
        for v in res["variants"]:
            s, ag = v["summary"], v["agree"]
            d, a = s["default"], s[v["label"]]
            L.append("| %s | `%s` | %s | %s | %s | %s | %s, %s | %s, %s | %s, %s |" % (
                v["case"]["name"], v["label"], v["what"], fmt_time(d["median"]),
                fmt_time(a["median"]), fmt_ratio(a["median"], d["median"]),
                fmt_cmp(ag["default"]["color"]), fmt_cmp(ag["default"]["depth"]),
                fmt_cmp(ag[v["label"]]["color"]), fmt_cmp(ag[v["label"]]["depth"]),
                "%.0f" % (d["peak_mib"] or 0), "%.0f" % (a["peak_mib"] or 0)))
        L.append("")
    if res["methods"]:
        L += ["### Time against error on the new paths (`-intersect`)", "",
              "Each method timed on each case in one alternating loop; error = pixels that "
              "differ from the default method's (`exact`) images of the same case (colour, "
              "depth).", ""]
        names = [r["case"]["name"] for r in res["methods"]]
        L.append("| method | " + " | ".join(names) + " |")
        L.append("|---|" + "---|" * len(names))
        for m in bench.methods:
            cells = []
            for r in res["methods"]:
                x, err = r["summary"][m], r["errors"][m]
                cells.append("%s; %s, %s" % (fmt_time(x["median"]), fmt_cmp(err["color"]),
                                             fmt_cmp(err["depth"])))
            L.append("| %s%s | %s |" % (m, " (default)" if m == DEFAULT_METHOD else "",
                                        " | ".join(cells)))
        L.append("")
        L += ["- " + n for n in NEW_METHOD_NOTES]
        L.append("")
    L.append(NEW_BLOCK_END)
    L.append("")
    return L


def merge_new_results(res):
    """The earlier run's rows (bench/out/new_results.json) for what this run left out."""
    try:
        with open(os.path.join(OUT_DIR, "new_results.json")) as f:
            old = json.load(f)
    except (OSError, ValueError):
        return res

    def key(row, part):
        return (row["case"]["name"], row.get("label")) if part == "variants" else row["case"]["name"]

    merged = {}
    for part in ("cases", "variants", "methods"):
        fresh = {key(r, part): r for r in res[part]}
        rows = []
        rerun = {r["case"]["name"] for r in res[part]}
        for r in old.get(part, []):
            k = key(r, part)
            if k in fresh:
                rows.append(fresh.pop(k))
            elif r["case"]["name"] not in rerun:
                rows.append(r)
        merged[part] = rows + list(fresh.values())
    return merged


def splice_block(lines, begin, end, what):
    """Puts a block (begin ... end) into BENCHMARKS.md in place of the old one (or at the
    end), keeping every other section as the last full run wrote it."""
    try:
        with open(REPORT_PATH) as f:
            text = f.read()
    except FileNotFoundError:
        text = ""
    block = "\n".join(lines)
    if begin in text and end in text:
        a = text.index(begin)
        b = text.index(end) + len(end)
        text = text[:a] + block.rstrip("\n") + text[b:]
    else:
        text = text.rstrip("\n") + "\n\n" + block
    with open(REPORT_PATH, "w") as f:
        f.write(text)
    log("\nwrote %s into %s" % (what, REPORT_PATH))

# ----------------------------------------------------------------------------
# Scaling curves (--scaling): time and peak memory against the number of spheres
# and against the image size, ours and Embree's
# ----------------------------------------------------------------------------

SCALING_MANIFEST = os.path.join(SCENE_DIR, "scaling_manifest.txt")
SCALING_BLOCK_BEGIN = "<!-- scaling block: written by bench/run.py (--scaling rewrites only this) -->"
SCALING_BLOCK_END = "<!-- end of the scaling block -->"
SCALING_SIZE = 2048  # the image size of the curve against the number of spheres
SCALING_RESOLUTION_SCENE = "random_1e5"  # the scene of the curve against the image size
SCALING_RESOLUTIONS = [512, 1024, 2048, 4096, 8192, 16384]
SCALING_ISSUE_CASE = ("random_1e7", 8192)  # the issue's "10^7 spheres at 8192x8192"
SCALING_PLOTS = {"spheres": os.path.join(BENCH_DIR, "scaling_spheres.png"),
                 "resolution": os.path.join(BENCH_DIR, "scaling_resolution.png")}


def scaling_cases(max_size):
    """The curves' cases from scaling_manifest.txt: {"spheres": [...], "resolution": [...],
    "issue": [...]}, each case named for its scene and size (a case in two curves is the
    same dict, timed once)."""
    scenes = {}
    if os.path.exists(SCALING_MANIFEST):
        with open(SCALING_MANIFEST) as f:
            for line in f:
                if line.strip() and not line.startswith("#"):
                    name, path, n, dmin, dmax = line.split()
                    scenes[name] = dict(path=path, spheres=int(n), dmin=dmin, dmax=dmax)
    made = {}

    def case(name, size):
        key = (name, size)
        if key not in made:
            sc = scenes[name]
            made[key] = dict(name="%s_%d" % (name, size), scene=sc["path"], w=size, h=size,
                             dmin=sc["dmin"], dmax=sc["dmax"], spheres=sc["spheres"])
        return made[key]

    issue_name, issue_size = SCALING_ISSUE_CASE
    return {"spheres": [case(name, SCALING_SIZE) for name in scenes],
            "resolution": [case(SCALING_RESOLUTION_SCENE, size) for size in SCALING_RESOLUTIONS
                           if size <= max_size and SCALING_RESOLUTION_SCENE in scenes],
            "issue": [case(issue_name, issue_size)]
            if issue_name in scenes and issue_size <= max_size else []}


def run_scaling(bench, curves, runs, warmup, budget):
    """Every case of the curves once (time_programs), smallest first; the rows by curve."""
    log("\n== scaling curves (%d warm-up + up to %d runs; %.0f s per case)" %
        (warmup, runs, budget))
    cases = {id(c): c for curve in curves.values() for c in curve}
    order = sorted(cases.values(), key=lambda c: (c["spheres"] * c["w"] * c["h"], c["name"]))
    rows = {id(c): bench.time_programs(c, "scaling_" + c["name"], runs, warmup, budget)
            for c in order}
    return {curve: [rows[id(c)] for c in cases_of] for curve, cases_of in curves.items()}


def make_scaling_plots(bench, res):
    """Time and peak memory, ours and Embree's, against the number of spheres and against
    the number of pixels, log-log: one PNG per curve (SCALING_PLOTS); the paths written."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("note: matplotlib not found; no scaling plots")
        return []
    axes_of = {"spheres": ("spheres", lambda c: c["spheres"],
                           "spheres (random_1e*, %dx%d)" % (SCALING_SIZE, SCALING_SIZE)),
               "resolution": ("pixels", lambda c: c["w"] * c["h"],
                              "pixels (W x H, %s)" % SCALING_RESOLUTION_SCENE)}
    written = []
    for curve, (_, x_of, xlabel) in axes_of.items():
        rows = res.get(curve) or []
        if not rows:
            continue
        fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(11, 4.2))
        for program in bench.programs:
            pts = [(x_of(r["case"]), r["summary"][program]) for r in rows
                   if r["summary"].get(program) and r["summary"][program]["median"]]
            if not pts:
                continue
            xs = [x for x, _ in pts]
            line, = ax_t.plot(xs, [s["median"] for _, s in pts], "o-", label=PROGRAM_LABEL[program])
            ax_m.plot(xs, [s["peak_mib"] for _, s in pts], "o-", label=PROGRAM_LABEL[program],
                      color=line.get_color())
            if curve == "spheres":  # the issue's case, as a point of its own
                for r in res.get("issue") or []:
                    s = r["summary"].get(program)
                    if s and s["median"]:
                        label = "%s, %dx%d" % (PROGRAM_LABEL[program], r["case"]["w"], r["case"]["h"])
                        for ax, y in ((ax_t, s["median"]), (ax_m, s["peak_mib"])):
                            ax.plot([r["case"]["spheres"]], [y], "s", label=label,
                                    color=line.get_color(), fillstyle="none", markersize=9)
        for ax, ylabel in ((ax_t, "whole-process wall time, median (s)"),
                           (ax_m, "peak memory, ru_maxrss (MiB)")):
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
        fig.suptitle("Ours and Embree against the number of %s (-threads %s)" %
                     (axes_of[curve][0], bench.threads))
        fig.tight_layout()
        fig.savefig(SCALING_PLOTS[curve], dpi=110)
        plt.close(fig)
        written.append(SCALING_PLOTS[curve])
    return written


def scaling_report(bench, res, note=None):
    L = [SCALING_BLOCK_BEGIN, "## Scaling: the number of spheres and the image size", ""]
    if note:
        L += [note, ""]
    L += ["Scenes from `bench/generate_scenes.py --scaling` (`write_random`'s spheres, the "
          "radius shrinking with the count so that about 60%% of the box's silhouette stays "
          "covered; generated in the benchmark step, never committed), `-output` and "
          "`-depth`, `-threads %s`; whole-process wall time and peak memory, ours and Embree "
          "alternating in one loop per case (ABBA), medians; ratio = our median / Embree's. "
          "Plots: `bench/scaling_spheres.png`, `bench/scaling_resolution.png`." % bench.threads,
          ""]
    titles = {"spheres": "Against the number of spheres, at %dx%d:" % (SCALING_SIZE, SCALING_SIZE),
              "resolution": "Against the image size, %s:" % SCALING_RESOLUTION_SCENE,
              "issue": "The issue's case, %s spheres at %dx%d:" % (
                  "10^7", SCALING_ISSUE_CASE[1], SCALING_ISSUE_CASE[1])}
    for curve in ("spheres", "resolution", "issue"):
        if res.get(curve):
            L += [titles[curve], ""] + comparison_table(res[curve])
    L.append(SCALING_BLOCK_END)
    L.append("")
    return L



def main():
    ap = argparse.ArgumentParser(description="Benchmark driver; writes BENCHMARKS.md.")
    ap.add_argument("--quick", action="store_true",
                    help="fewer runs and no 10^6-sphere case, for fast iteration")
    ap.add_argument("--runs", type=int, help="timed runs per 4096x4096 case (default 5; quick 2)")
    ap.add_argument("--warmup", type=int, help="warm-up runs per case (default 1; quick 0)")
    ap.add_argument("--runs-1e6", type=int, help="timed runs for the 10^6 case (default 3)")
    ap.add_argument("--small-runs", type=int, help="timed runs per 200x200 case (default 30; quick 5)")
    ap.add_argument("--warmup-1e6", type=int, default=0,
                    help="warm-up runs for the 10^6 case (default 0: the generator has "
                         "just written the file, so it is in the page cache)")
    ap.add_argument("--case-budget", type=float,
                    help="seconds of timed rounds per case before no new round starts "
                         "(default 150; quick 60)")
    ap.add_argument("--method-runs", type=int,
                    help="timed runs per -intersect method and scene (default 3; quick 1)")
    ap.add_argument("--method-budget", type=float,
                    help="seconds of method-timing rounds per scene (default 300; quick 120)")
    ap.add_argument("--method-1e6-limit", type=float, default=60.0,
                    help="time the methods on random_1e6 only if our default method "
                         "took at most this many seconds there (default 60)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds per process")
    ap.add_argument("--skip-build", action="store_true", help="use the existing builds")
    ap.add_argument("--raytracer", help="use this renderer binary instead of building one")
    ap.add_argument("--no-embree", action="store_true")
    ap.add_argument("--skip-methods", action="store_true", help="no time-vs-error section")
    ap.add_argument("--only", help="run only the 4096x4096 cases whose name matches this regex")
    ap.add_argument("--exactness", action="store_true",
                    help="run only the exactness cases (bench/exactness_scenes.py); "
                         "writes bench/out/exactness.md, not BENCHMARKS.md")
    ap.add_argument("--exactness-runs", type=int,
                    help="timed rounds per exactness pair (default 10; quick 3)")
    ap.add_argument("--exactness-baseline",
                    help="also time the pairs with this renderer binary (the figures before)")
    ap.add_argument("--exactness-baseline-runs", type=int, default=1,
                    help="timed rounds per pair for the baseline (default 1)")
    ap.add_argument("--keep-images", action="store_true",
                    help="keep the 4096x4096 images in bench/out/images")
    ap.add_argument("--skip-adversarial", action="store_true",
                    help="no adversarial shapes (stacks, shells, one cell)")
    ap.add_argument("--new-only", action="store_true",
                    help="run only the new paths' cases (perspective, meshes, transforms, "
                         "cylinders and cones) and rewrite only their block of BENCHMARKS.md")
    ap.add_argument("--skip-new", action="store_true", help="no new paths' cases")
    ap.add_argument("--new-scale", type=float, default=1.0,
                    help="multiply the new paths' primitive counts (0.01 while developing)")
    ap.add_argument("--new-size", type=int, default=2048,
                    help="image size of the new paths' cases (default 2048)")
    ap.add_argument("--skip-variants", action="store_true",
                    help="do not time Embree's alternatives on the new paths")
    ap.add_argument("--new-merge", action="store_true",
                    help="with --new-only: keep the rows of bench/out/new_results.json that "
                         "this run (--only) did not measure")
    ap.add_argument("--scaling", action="store_true",
                    help="run only the scaling curves (time and peak memory against the number "
                         "of spheres and the image size) and rewrite only their block of "
                         "BENCHMARKS.md and their plots")
    ap.add_argument("--skip-scaling", action="store_true", help="no scaling curves")
    ap.add_argument("--scaling-max", type=int, default=7,
                    help="the scaling curves go up to 10^K spheres (default 7; quick 5)")
    ap.add_argument("--scaling-max-size", type=int, default=16384,
                    help="the largest image of the scaling curves (default 16384; quick 2048)")
    ap.add_argument("--scaling-runs", type=int,
                    help="timed runs per scaling case (default 3; quick 1)")
    args = ap.parse_args()
    if args.quick:
        args.scaling_max = min(args.scaling_max, 5)
        args.scaling_max_size = min(args.scaling_max_size, 2048)
    runs = args.runs if args.runs is not None else (2 if args.quick else 5)
    warmup = args.warmup if args.warmup is not None else (0 if args.quick else 1)
    runs_1e6 = args.runs_1e6 if args.runs_1e6 is not None else min(runs, 3)
    small_runs = args.small_runs if args.small_runs is not None else (5 if args.quick else 30)
    method_runs = args.method_runs if args.method_runs is not None else (1 if args.quick else 3)
    case_budget = args.case_budget if args.case_budget is not None else (
        60.0 if args.quick else 150.0)
    method_budget = args.method_budget if args.method_budget is not None else (
        120.0 if args.quick else 300.0)
    scaling_runs = args.scaling_runs if args.scaling_runs is not None else (
        1 if args.quick else 3)

    started = datetime.datetime.now().astimezone().isoformat(timespec="seconds")
    t_start = time.perf_counter()
    load_start = os.getloadavg()[0]
    os.makedirs(OUT_DIR, exist_ok=True)

    raytracer = build_renderer(args)
    embree, floor = build_tools(args)
    cases = generate_scenes(args)
    adversarial = [] if args.skip_adversarial else adversarial_cases()
    if args.only:
        cases = [c for c in cases if re.search(args.only, c["name"])]
        adversarial = [c for c in adversarial if re.search(args.only, c["name"])]

    bench = Bench(args, raytracer, embree, floor)
    bench.plan = dict(warmup=warmup, runs=runs, warmup_1e6=args.warmup_1e6,
                      runs_1e6=runs_1e6, case_budget=case_budget)
    exactness_runs = args.exactness_runs if args.exactness_runs is not None else (
        3 if args.quick else 10)
    baseline = os.path.abspath(args.exactness_baseline) if args.exactness_baseline else None
    if args.exactness:
        rows = bench.run_exactness(exactness_runs, 1, case_budget, baseline,
                                   args.exactness_baseline_runs)
        text = "\n".join(exactness_report(rows, baseline))
        with open(os.path.join(OUT_DIR, "exactness.md"), "w") as f:
            f.write(text + "\n")
        with open(os.path.join(OUT_DIR, "exactness.json"), "w") as f:
            json.dump(rows, f, indent=1, default=to_json)
        log("\n" + text)
        log("wrote %s" % os.path.join(OUT_DIR, "exactness.md"))
        return 0
    bench.probe()
    log("renderer: %s%s" % (raytracer, "" if bench.ours_stats else " (no -stats)"))
    log("methods: %s" % (", ".join(bench.methods) or "none"))
    if args.scaling:
        curves = scaling_cases(args.scaling_max_size)
        scaling_res = run_scaling(bench, curves, scaling_runs, warmup, case_budget)
        for path in make_scaling_plots(bench, scaling_res):
            log("wrote %s" % path)
        note = ("From a run of the scaling curves only (`bench/run.py --scaling`, %s, load "
                "average %.1f at the start, %.1f min); the sections above are from the last "
                "full run." % (started, load_start, (time.perf_counter() - t_start) / 60))
        splice_block(scaling_report(bench, scaling_res, note), SCALING_BLOCK_BEGIN,
                     SCALING_BLOCK_END, "the scaling block")
        with open(os.path.join(OUT_DIR, "scaling_results.json"), "w") as f:
            json.dump(scaling_res, f, indent=1, default=to_json)
        return 0
    new_list = [] if args.skip_new else new_cases()
    if args.only:
        new_list = [c for c in new_list if re.search(args.only, c["name"])]
    new_note = None
    if args.new_scale != 1.0 or args.new_size != 2048:
        new_note = ("**Reduced run** (`--new-scale %g --new-size %d`): not the figures of the "
                    "full cases." % (args.new_scale, args.new_size))
    if args.new_only:
        new_res = run_new_paths(bench, new_list, runs, warmup, runs_1e6, args.warmup_1e6,
                                case_budget, method_runs, method_budget, args.skip_methods,
                                args.skip_variants)
        if args.new_merge:
            new_res = merge_new_results(new_res)
        note = ("From a run of the new cases only (`bench/run.py --new-only`, %s, load "
                "average %.1f at the start, %.1f min); the sections above are from the last "
                "full run." % (started, load_start, (time.perf_counter() - t_start) / 60))
        splice_block(new_paths_report(bench, new_res, (new_note + " " if new_note else "") + note),
                     NEW_BLOCK_BEGIN, NEW_BLOCK_END, "the new paths' block")
        with open(os.path.join(OUT_DIR, "new_results.json"), "w") as f:
            json.dump(new_res, f, indent=1, default=to_json)
        return 0

    small = bench.run_small(small_runs, max(warmup, 1))
    exactness = bench.run_exactness(exactness_runs, 1, case_budget, baseline,
                                    args.exactness_baseline_runs)
    large = bench.run_large(cases, runs, warmup, runs_1e6, args.warmup_1e6, case_budget)
    bench.adversarial = run_adversarial(bench, adversarial, runs, warmup, case_budget)
    new_res = run_new_paths(bench, new_list, runs, warmup, runs_1e6, args.warmup_1e6,
                            case_budget, method_runs, method_budget, args.skip_methods,
                            args.skip_variants) if new_list else None
    scaling_res = None
    if not args.skip_scaling:
        scaling_res = run_scaling(bench, scaling_cases(args.scaling_max_size), scaling_runs,
                                  warmup, case_budget)
        for path in make_scaling_plots(bench, scaling_res):
            log("wrote %s" % path)
    methods = None
    if not args.skip_methods and bench.methods:
        methods = bench.run_methods(
            cases, large, method_runs, method_budget,
            METHOD_TIMING_CASES_QUICK if args.quick else METHOD_TIMING_CASES)
        methods["plot"] = make_plot(bench.methods, methods["timing_cases"], methods["timing"],
                                    methods["errors"])
        if methods["plot"]:
            log("wrote %s" % PLOT_PATH)

    elapsed = time.perf_counter() - t_start
    info = machine_info()
    write_report(args, bench, info, small, large, methods, elapsed, started,
                 (load_start, os.getloadavg()[0]),
                 (new_paths_report(bench, new_res, new_note) if new_res else []) +
                 (scaling_report(bench, scaling_res) if scaling_res else []) +
                 exactness_report(exactness, baseline))
    with open(os.path.join(OUT_DIR, "results.json"), "w") as f:
        json.dump(dict(small=small, large=large, adversarial=bench.adversarial, methods=methods,
                       info=info, exactness=exactness, scaling=scaling_res), f, indent=1,
                  default=to_json)
    log("total %.1f min" % (elapsed / 60))
    return 0


if __name__ == "__main__":
    sys.exit(main())
