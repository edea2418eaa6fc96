#!/usr/bin/env python3
"""The option-space test of the beeview command line (docs/cli.md).

It reads the command tree from the binary itself (`beeview help-tree`), so an
option is covered the day it is added, and runs every option of every command
with valid, boundary and invalid values, on each kind of scene (the demo world
with its georeference and skydome, a plain OBJ without georeference, a .eye
eye, the pinhole and the panoramic camera). For every run it asserts:

  * no signal, ever;
  * exit 0 with an observable effect (the output files or standard output
    differ from the same command without the option), or exit 2 with a
    message that names the option;
  * an option that is accepted and never changes anything fails the test,
    unless NO_EFFECT below lists it with the reason.

Boundary values only have to be handled (exit 0 or 2, no signal): a yaw of
360 degrees is rightly the same view as none. The declared rules are checked
both ways: options that exclude each other (either order: exit 2 naming one
of them), options that need another, and overrides (A B and B A give what A
alone gives). Pairwise runs on the demo world combine many options at once,
so that every pair of render options meets at least once, with the same
properties (no signal, exit 0 or 2 with a named option).

Usage: option_space.py BEEVIEW SOURCE_DIR [--jobs N] [--only COMMAND] [--show=OPTION,...]
(--show prints every run of those options: kind, exit code, whether it had an effect.)
Prints one line per failure and a summary; exits 1 on any failure.
"""
import argparse
import concurrent.futures
import hashlib
import itertools
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

# Options accepted without a visible effect in these tests, and why.
NO_EFFECT = {
    ("*", "--force"): "acts only when the default output exists (excluded with -o); tested by "
                      "Cli*.DefaultOutput*IsNeverSilentlyOverwritten",
    ("eye export", "--format"): "its one value is the default (eye); the option names the format for the ones to come",
    ("season plan", "--demo-triangles"): "plan --calibrate 0 renders nothing; the frame counts do not depend on the terrain",
    ("season verify", "--demo-triangles"): "verify of a season with no frames reports every frame missing on any terrain",
    ("bench season", "--demo-triangles"): "its outputs are timings (masked here); season render shows the effect",
    ("*", "manifest"): "the base run's own input; a missing manifest is checked as an invalid value",
    ("season render", "--threads"): "frames are the same with any thread count (deterministic rendering, "
                                    "CliSeason.*); it changes only the time",
}

# Values that change nothing on some base runs, because there they are what
# the base already uses without saying so, and why. Any other value that
# changes nothing fails, unless the run's messages say why (a note naming the
# option).
PARTIAL = {
    "--acceptance-rule": "constant is the zone-model eye's own rule, and the small .eye file's angles are constant",
    "--eye-layout": "auto picks rows for zone-model eyes and panels for .eye eyes: one value is each base's own",
    "--zone3-factor": "continuous is the default profile's (clean) rule",
    "--no-shadows": "the flat test canvas casts no shadow on itself",
    "--axes": "left-handed mirrors z: the test canvas lies in the plane z = 0; bench accuracy's errors are masked",
    "--texture-filter": "bilinear is the default lookup",
    "--sampler": "disk is the --quality fast preset's pattern",
}

# Exit codes other than 0 and 2 that a command documents.
EXIT_CODES = {"season verify": {1: "the season is incomplete (docs/seasons.md)"}}

# Commands whose outputs hold timings: numbers with a fraction (and
# percentages) are masked in their text, and the images of those marked True
# (plots of timings) only count by their presence. Lines that say what was
# measured (the benchmarks' "setup" line: pose, eye, effects) are kept.
TIMED = {"bench render": False, "bench accuracy": True, "bench effects": False, "bench season": False,
         "season plan": False, "season render": False}
TIMING = re.compile(r"\d+:\d\d:\d\d|[+-]?\d+\.\d+(e[+-]?\d+)?|\d+ MiB|[+-]?\d+ %")
NUMBER = re.compile(r"\d+")


def mask_timings(text):
    def mask(line):
        if re.search(r"\bsetup\b", line, re.I):
            return line
        line = TIMING.sub("#", line)
        return NUMBER.sub("#", line) if re.match(r"\s*memory\b", line) else line  # resident set sizes vary
    return "\n".join(mask(l) for l in text.split("\n"))


# Files that only record the settings of a run (a flight's sidecar): an option
# that changes nothing else has no effect, however faithfully it is recorded.
ECHO_FILES = {"flight.json"}


class Fixtures:
    """Small inputs made once per run in a private folder."""

    def __init__(self, exe, src, root):
        self.exe, self.src, self.root = exe, src, root
        self.demo = os.path.join(root, "demo", "scene.obj")
        run = lambda *a: subprocess.run([exe, *a], cwd=root, capture_output=True, text=True, check=True)
        run("demo-scene", "--out", "demo", "--triangles", "10000", "--texture-px", "64")
        self.canvas = os.path.join(src, "data", "test_canvas", "test_scene.obj")
        run("eye", "generate", "-o", "full.csv")
        with open(os.path.join(root, "full.csv")) as f:
            rows = f.read().splitlines()
        self.eye_csv = os.path.join(root, "small.csv")
        with open(self.eye_csv, "w") as f:
            f.write("\n".join(rows[::40]) + "\n")
        self.eye_csv2 = os.path.join(root, "small2.csv")
        with open(self.eye_csv2, "w") as f:
            f.write("\n".join(rows[::37]) + "\n")
        self.eye_file = os.path.join(root, "small.eye")
        run("eye", "export", "--eye", self.eye_csv, "-o", self.eye_file)
        self.species = os.path.join(src, "data", "species", "template.json")
        # Seidl's border with every azimuth 3 degrees wider: a table that differs from the built-in one.
        with open(os.path.join(src, "data", "borders", "seidl1981_honeybee.csv")) as f:
            lines = f.read().splitlines()
        wider = [lines[0]]
        for line in lines[1:]:
            cells = line.split(",")
            wider.append(",".join(c if i % 2 == 0 or not c.strip() else "%.6g" % (float(c) + 3)
                                  for i, c in enumerate(cells)))
        self.border_table = self.write("wider_border.csv", "\n".join(wider) + "\n")
        self.effects = self.write("haze.effects.json", '{"haze": {"distance_m": 40}}\n')
        self.skydome = os.path.join(root, "demo", "scene.skydome.json")
        # The demo's skydome turned by 90 degrees: another skydome than the scene's own.
        with open(self.skydome) as f:
            sky = json.load(f)
        sky["heading_deg"] = sky.get("heading_deg", 0) + 90
        self.skydome2 = self.write("demo/turned.skydome.json", json.dumps(sky) + "\n")
        self.track = self.write("track.csv", "time_s,x_m,y_m,z_m\n0,0,0,0\n1,4,0,-3\n2,8,0,-5\n")
        self.radar_track = self.write("radar.csv", "time_s,x_m,y_m\n0,0,0\n1,3,4\n2,6,7\n")
        self.radar_track2 = self.write("radar2.csv", "time_s,x_m,y_m\n0,0,0\n1,-3,4\n2,-6,7\n")
        self.am_eye = os.path.join(src, "data", "eyes", "AM_60185-real.eye")
        demo_dir = os.path.join(root, "demo")
        # Season outputs are relative to the manifest: each run gets its own copy ("season.json").
        self.write("season.json", json.dumps({"flights": [
            {"name": "a", "track": self.radar_track, "fps": 1, "quality": "fast", "out": "out/a"}]}) + "\n")
        self.manifest = "season.json"
        self.demo_dir = demo_dir
        # The demo with an effects sidecar (for --no-effects), and a flat ground plane.
        shutil.copytree(demo_dir, os.path.join(root, "demo_fx"))
        self.demo_fx = os.path.join(root, "demo_fx", "scene.obj")
        self.write("demo_fx/scene.effects.json", '{"haze": {"distance_m": 25}}\n')
        self.ground = self.write("ground.obj", "v -50 0 -50\nv 50 0 -50\nv 50 1 50\nv -50 0 50\nf 1 2 3\nf 1 3 4\n")

    def write(self, name, text):
        path = os.path.join(self.root, name)
        with open(path, "w") as f:
            f.write(text)
        return path


def table(fx):
    """Valid values for options whose type says too little (files, vectors, free text)."""
    return {
        "--scene": [fx.ground], "--eye": [fx.eye_csv2], "--acceptance-deg": ["4"], "--eye-file": [fx.eye_file], "--species": [fx.species],
        "--border-table": [fx.border_table], "--effects": [fx.effects], "--skydome": [fx.skydome2],
        "--track": [fx.radar_track2], "--against": [os.path.join(fx.src, "data", "eyes", "AM_60186-real.eye")], "--format": ["eye"], "manifest": [fx.manifest],
        "--agent": ["sub/a.csv", "sub/a.npy"], "--movie": ["sub/m.mp4"], "--track-format": ["scene"],
        "--position": ["3,8,-4"], "--at-lla": ["50.8155,8.8786,250"], "--at-utm": ["32n,491420,5629295,250"],
        "--at-radar": ["10,20", "10,20,6"], "--heading": ["90"], "--direction": ["1,-0.2,0", "0,-1,0"],
        "--look-at": ["20,0,-20"], "--up": ["0.3,1,0"], "--eye-offset": ["0.4,0,0"], "--sun": ["135,35"],
        "--background": ["0.1,0.9,0.2"], "--haze": ["30"], "--eye-scale-m-per-mm": ["0.01"],
        "--name": ["Test bee"], "--credit": ["a test"], "--shard": ["0/2"], "--partition": ["batch"],
        "--time": ["10"], "--log-dir": ["logs2"], "--job-name": ["bvtest"], "--beeview": ["/usr/bin/true"],
        "--setup": ["module load embree"], "--counts": ["4,16"], "--methods": ["square"], "--distances": ["2,1"],
        "--seed": ["7"], "--from": ["-20"], "--to": ["20"], "--step": ["2"], "--fps": ["2"],
        "--reference-samples": ["200"], "--demo-triangles": ["12000"], "--triangles": ["12000"],
    }


# Options added to a run so that an option can act at all (not CLI11 needs),
# and options taken out of the base run for it.
def requires(fx):
    return {"--sun-ambient": ["--sun", "135,35"],
            "--no-shadows": ["--sun", "135,3"],  # a low sun: the trees' and hills' long shadows are in every view
            "--no-effects": ["--scene", fx.demo_fx],
            "--eye-scale-m-per-mm": ["--eye-file", fx.eye_file], "--track-format": ["--track", fx.track],
            "--distances": ["--position", "0,3,10", "--look-at", "0,2,0"], "--nodes": ["--calibrate", "1"],
            # A plain OBJ has no georeference: the flight's track in scene coordinates.
            ("flight", "--scene"): ["--track", fx.track, "--track-format", "scene"]}


REMOVES = {"--movie": ["--no-movie"], "--demo-triangles": ["--scene"]}
# Options taken out of the base run and of its reference, because they exclude
# the option tested: the benchmarks' small --eye CSV excludes the zone model's
# options and --eye-file.
EYE_MODEL = ["--eye"]
REMOVES_FROM_BOTH = {n: EYE_MODEL for n in ("--border", "--border-table", "--profile", "--zone3-factor", "--species",
                                           "--eye-file", "--eye-scale-m-per-mm")}


def bases(fx):
    """Per command: the fast base runs (name -> argv), the first one the main one."""
    d, c = fx.demo, fx.canvas
    render = {
        "demo": ["render", "--scene", d, "--quality", "fast", "-o", "out.png"],
        "plain-obj": ["render", "--scene", c, "--position", "0.2,0.1,1.5", "--quality", "fast", "-o", "out.png"],
        "eye-file": ["render", "--scene", d, "--eye-file", fx.eye_file, "--quality", "fast", "-o", "out.png"],
        "pinhole": ["render", "--scene", d, "--camera", "pinhole", "--width", "40", "--height", "30", "-o", "out.png"],
        "panoramic": ["render", "--scene", d, "--camera", "panoramic", "--width", "60", "-o", "out.png"],
    }
    return {
        "eye generate": {"main": ["eye", "generate", "-o", "out.csv"]},
        "eye border": {"main": ["eye", "border", "--from", "-10", "--to", "10", "--step", "5", "-o", "out.csv"]},
        "eye plot": {"main": ["eye", "plot", "-o", "out.png"]},
        "eye export": {"main": ["eye", "export", "-o", "out.eye"]},
        "eye fit-border": {"main": ["eye", "fit-border", "-o", "fit.json"]},
        "eye validate": {"main": ["eye", "validate", "-o", "val"]},
        "eye fit-species": {"main": ["eye", "fit-species", "--against", fx.am_eye, "-o", "sp.json"]},
        "demo-scene": {"main": ["demo-scene", "--out", "d", "--triangles", "10000", "--texture-px", "16"]},
        "render": render,
        "bench render": {"main": ["bench", "render", "--scene", d, "--quality", "fast", "--views", "1"]},
        "bench accuracy": {"main": ["bench", "accuracy", "--scene", d, "--eye", fx.eye_csv, "--counts", "1",
                                    "--methods", "disk", "--runs", "1", "--reference-samples", "100", "--out", "acc"]},
        "bench effects": {"main": ["bench", "effects", "--scene", d, "--eye", fx.eye_csv, "--quality", "fast",
                                   "--runs", "3"]},
        "bench season": {"main": ["bench", "season", fx.manifest, "--demo-triangles", "12000", "--shards", "1",
                                  "--repeat", "1"]},
        "flight": {"main": ["flight", "--scene", d, "--quality", "fast", "--no-movie", "--out", "fl",
                            "--track", fx.radar_track, "--fps", "1"]},
        "season plan": {"main": ["season", "plan", fx.manifest, "--demo-triangles", "12000", "--calibrate", "0"]},
        "season render": {"main": ["season", "render", fx.manifest, "--demo-triangles", "12000"]},
        "season verify": {"main": ["season", "verify", fx.manifest, "--demo-triangles", "12000"]},
        "season slurm": {"main": ["season", "slurm", fx.manifest, "--demo-triangles", "12000", "--shards", "2",
                                  "-o", "job.sbatch"]},
        "help-tree": {"main": ["help-tree"]},
    }


# Commands that share the view options with render: their own options are
# tested like render's; the shared ones (parsed and checked by the same code,
# whose boundary and invalid values render tests) only with valid values, for
# their effect on this command, except those with a meaning of its own.
SHARED_WITH_RENDER = {"bench render", "bench accuracy", "bench effects", "flight"}
OWN_MEANING = {"flight": {"--yaw", "--pitch", "--roll", "--height-above-ground"}}


def fmt(x):
    return ("%.6g" % x) if isinstance(x, float) else str(x)


def values_for(opt, fx, tab):
    """(valid, boundary, invalid) value lists; each value a list of argv words."""
    name, kind = opt["name"], opt["type"]
    n = max(1, opt["values_min"])
    def vec(v):
        return [",".join([v] * n)] if n > 1 else [v]
    valid, boundary, invalid = [], [], []
    if opt["flag"]:
        return [[]], [], []
    if "choices" in opt:
        valid = [[c] for c in opt["choices"] if c != opt["default"]]
        invalid = [["bogus-value"]]
    elif "range" in opt:
        r = opt["range"]
        lo, hi = r["min"], r["max"]
        is_int = kind == "INT"
        if is_int:
            # Counts (views, runs, samples) cost time: a small valid value, not the middle.
            mid = int(lo) + 1 if hi - lo < 50 else int(lo) + 2
            if str(mid) == opt["default"]:
                mid += 1
        else:
            span_hi = min(hi, lo + 1000) if hi - lo > 1e4 else hi
            mid = lo + 0.37 * (span_hi - lo)
            if fmt(mid) == opt["default"]:
                mid = lo + 0.61 * (span_hi - lo)
        valid = [vec(fmt(mid))]
        if not r["min_open"]:
            boundary.append(vec(fmt(int(lo) if is_int else lo)))
        # Upper bounds of counts above 100 would run for minutes: only their
        # first invalid value (hi + 1) is run.
        if not r["max_open"] and hi < 1e7 and (not is_int or hi <= 100):
            boundary.append(vec(fmt(int(hi) if is_int else hi)))
        below = lo - 1 if is_int else (lo if r["min_open"] else lo - abs(lo) * 0.5 - 1)
        invalid = [vec(fmt(int(below) if is_int else below))]
        if hi < 1e7:
            invalid.append(vec(fmt(int(hi) + 1 if is_int else (hi if r["max_open"] else hi * 1.5 + 1))))
    elif kind in ("INT", "UINT"):
        default = int(opt["default"]) if re.fullmatch(r"-?\d+", opt["default"] or "") else 0
        valid = [vec(str(default + 3))]
    elif kind == "FLOAT":
        valid = [vec("1.25")]
    elif opt.get("output_file"):
        valid = [["sub/out" + os.path.splitext(opt["default"] or "x.png")[1]]]
    elif opt.get("existing_file"):
        valid = []
    else:
        valid = [["value"]]
    if kind in ("INT", "FLOAT") or "range" in opt:
        invalid.append(vec("nan" if kind == "FLOAT" else "1.5x"))
        invalid.append(vec("abc"))
    if opt.get("existing_file"):
        invalid.append(["no/such/file.txt"])
    if opt.get("output_file"):
        invalid.append(["no-such-folder/out.png"])
    if name in tab:  # the table's valid values; the type's boundary and invalid ones stay
        valid = [[v] for v in tab[name]]
    return valid, boundary, invalid


class Runner:
    def __init__(self, exe, root):
        self.exe, self.root = exe, root
        self.count = 0
        self.seconds = {}  # command -> (runs, seconds of wall time)
        self.cache = {}
        self.lock = threading.Lock()
        self.key_locks = {}

    def run(self, argv, key, salt=0):
        """Runs argv once (cached; `salt` > 0: another run of the same argv);
        returns (code, stderr, signature of outputs)."""
        sig_key = (tuple(argv), salt)
        with self.lock:
            key_lock = self.key_locks.setdefault(sig_key, threading.Lock())
        with key_lock:
            if sig_key not in self.cache:
                self.cache[sig_key] = self._run(argv, key, salt)
            return self.cache[sig_key]

    def _run(self, argv, key, salt):
        sig_key = (tuple(argv), salt)
        # The same folder name in every run of the same argv; outputs that
        # print it have it replaced.
        work = os.path.join(self.root, "runs", hashlib.sha1(repr(sig_key).encode()).hexdigest()[:16])
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(os.path.join(work, "sub"))
        os.makedirs(os.path.join(work, "logs2"))
        shutil.copy(os.path.join(self.root, "season.json"), work)
        env = dict(os.environ, BEEVIEW_CACHE_DIR=os.path.join(self.root, "cache"))
        t0 = time.monotonic()
        p = subprocess.run([self.exe, *argv], cwd=work, capture_output=True, text=True, env=env, timeout=300)
        returncode, stdout, stderr = p.returncode, p.stdout, p.stderr  # returncode < 0: a signal
        with self.lock:
            self.count += 1
            command = " ".join(itertools.takewhile(lambda w: not w.startswith("-"), argv[:2]))
            runs, secs = self.seconds.get(command, (0, 0.0))
            self.seconds[command] = (runs + 1, secs + time.monotonic() - t0)
        timed = key in TIMED
        files = []
        for dirpath, _, names in os.walk(work):
            for n in sorted(names):
                path = os.path.join(dirpath, n)
                rel = os.path.relpath(path, work)
                with open(path, "rb") as f:  # the folder's path and name (a Slurm job name) masked
                    data = f.read().replace(work.encode(), b"<work>").replace(os.path.basename(work).encode(), b"<w>")
                if n in ECHO_FILES:
                    data = b"settings"
                elif timed:
                    if n.endswith((".png", ".jpg")):
                        if TIMED[key]:
                            data = b"binary"
                    else:
                        data = mask_timings(data.decode("utf-8", "replace")).encode()
                files.append((rel, hashlib.sha1(data).hexdigest()))
        out = stdout.replace(work, "<work>").replace(os.path.basename(work), "<w>")
        if timed:
            out = mask_timings(out)
        signature = (tuple(sorted(files)), out)
        shutil.rmtree(work, ignore_errors=True)
        return (returncode, stderr, signature)


def without(argv, names):
    """argv without the options `names` (and their values)."""
    out, skip = [], False
    for w in argv:
        if w in names:
            skip = True
            continue
        if skip and not (w.startswith("-") and not re.fullmatch(r"-[\d.]", w[:2])):
            continue
        skip = False
        out.append(w)
    return out


def option_span(argv, name):
    """(i, j): argv[i] is `name` (any spelling) and argv[i+1:j] its values; None if absent."""
    for spelling in ALIASES.get(name, {name}):
        if spelling in argv:
            i = argv.index(spelling)
            j = i + 1
            while j < len(argv) and not (argv[j].startswith("-") and not re.fullmatch(r"-[\d.]", argv[j][:2])):
                j += 1
            return i, j
    return None


def value_in(argv, name):
    """The words after `name` (any spelling) in argv, or None."""
    span = option_span(argv, name)
    return argv[span[0] + 1:span[1]] if span else None


def with_extra(argv, extra):
    """argv with the options of `extra` ([name, value, name, value, ...]) set."""
    for i in range(0, len(extra), 2):
        argv = with_option(argv, extra[i], [extra[i + 1]])
    return argv


ALIASES = {}  # option name -> every spelling ("--out" -> {"-o", "--out"}), from the tree


def with_option(base, name, value):
    """base argv with `name value...` replacing an existing occurrence (any spelling) or appended."""
    argv = list(base)
    while (span := option_span(argv, name)) is not None:
        del argv[span[0]:span[1]]
    return argv + [name] + list(value)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("beeview")
    ap.add_argument("source_dir")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only")
    ap.add_argument("--show", default="", help="comma-separated options, e.g. --show=--haze,--sun")
    args = ap.parse_args()
    root = tempfile.mkdtemp(prefix="beeview-options-")
    failures, notes = [], []
    try:
        fx = Fixtures(args.beeview, args.source_dir, root)
        tree = json.loads(subprocess.run([args.beeview, "help-tree"], capture_output=True, text=True, check=True).stdout)
        tab = table(fx)
        req = requires(fx)
        for c in tree["commands"]:
            for o in c["options"]:
                if o["names"]:
                    ALIASES.setdefault(o["name"], set()).update(o["names"])
        all_bases = bases(fx)
        runner = Runner(args.beeview, root)
        render_options = {o["name"] for c in tree["commands"] if c["path"] == "render" for o in c["options"]}
        jobs = []  # (command, option, base name, argv, kind)
        for cmd in tree["commands"]:
            path = cmd["path"]
            if cmd["has_subcommands"] or (args.only and path != args.only):
                continue
            if path not in all_bases:
                failures.append(f"{path}: a command the test has no base run for (add it to bases())")
                continue
            cmd_bases = all_bases[path]
            for opt in cmd["options"]:
                name = opt["name"]
                shared = (path in SHARED_WITH_RENDER and name in render_options and
                          name not in OWN_MEANING.get(path, set()))
                valid, boundary, invalid = values_for(opt, fx, tab)
                if shared:
                    boundary, invalid = [], []
                if not valid and not opt["flag"] and not opt["positional"]:
                    failures.append(f"{path} {name}: no valid value known (add one to table())")
                extra = req.get((path, name), req.get(name, []))
                for bname, ref_base in cmd_bases.items():
                    ref_base = without(ref_base, REMOVES_FROM_BOTH.get(name, []))
                    # The run leaves out what the option replaces; its effect is
                    # measured against the unchanged base.
                    base = without(ref_base, REMOVES.get(name, []))
                    if opt["positional"]:
                        # The base's own positional value is replaced (only invalid ones are run).
                        if bname == next(iter(cmd_bases)):
                            for value in invalid:
                                jobs.append((path, name, bname, [value[0] if w == fx.manifest else w for w in base],
                                             "invalid", None))
                        continue
                    first = bname == next(iter(cmd_bases))
                    for value in valid:
                        if not opt["flag"] and value_in(ref_base, name) == value:
                            continue  # the base's own value: no run can show an effect
                        run_argv = with_option(with_extra(base, extra), name, value)
                        ref_argv = with_extra(ref_base, extra)
                        if opt["flag"] and any(n in ref_base for n in ALIASES.get(name, {name})):
                            run_argv, ref_argv = ref_base, without(ref_base, ALIASES.get(name, {name}))
                        jobs.append((path, name, bname, run_argv, "valid", ref_argv))
                    if first:
                        for value in boundary:
                            jobs.append((path, name, bname, with_option(with_extra(base, extra), name, value), "boundary", None))
                        for value in invalid:
                            jobs.append((path, name, bname, with_option(with_extra(base, extra), name, value), "invalid", None))
            # Declared rules, both ways.
            base = next(iter(cmd_bases.values()))
            by_name = {o["name"]: o for o in cmd["options"]}
            def value_of(n):
                v, _, _ = values_for(by_name[n], fx, tab)
                return v[0] if v else []
            for o in cmd["options"]:
                for other in o["excludes"]:
                    for a, b in ((o["name"], other), (other, o["name"])):
                        argv = with_option(with_option(base, a, value_of(a)), b, value_of(b))
                        jobs.append((path, f"{a} + {b}", "main", argv, "excludes", (a, b)))
                for needed in o["needs"]:
                    argv = [w for w in with_option(base, o["name"], value_of(o["name"]))]
                    if needed in argv:
                        i = argv.index(needed)
                        del argv[i:i + 1 + len(value_of(needed))]
                    jobs.append((path, f"{o['name']} without {needed}", "main", argv, "needs", (o["name"], needed)))
            for rule in cmd["rules"]:
                a, b = rule["option"], rule["overrides"]
                if path in TIMED:
                    continue  # timings: outputs cannot be compared
                extra = req.get(a, [])
                only_a = with_option(with_extra(base, extra), a, value_of(a))
                a_then_b = with_option(only_a, b, value_of(b))
                b_then_a = with_option(with_option(with_extra(base, extra), b, value_of(b)), a, value_of(a))
                # Whole overrides: `A B` and `B A` give what A alone gives; partial ones: the same as each other.
                ref = only_a if rule["whole"] else a_then_b
                for argv in (a_then_b, b_then_a):
                    jobs.append((path, f"{a} overrides {b}", "main", argv, "override", ref))
        # Each command's main base twice: an output that differs between
        # identical runs (a timing) would make every option look effective.
        for cmd in tree["commands"]:
            if not cmd["has_subcommands"] and cmd["path"] in all_bases and (not args.only or cmd["path"] == args.only):
                base = next(iter(all_bases[cmd["path"]].values()))
                jobs.append((cmd["path"], "(none)", "main", base, "repeat", None))
        # Pairwise on the demo world: every pair of render options together at least once.
        if not args.only or args.only == "render":
            render_cmd = next(c for c in tree["commands"] if c["path"] == "render")
            opts = [o for o in render_cmd["options"] if o["name"] not in ("--scene", "-o", "--out", "--demo-triangles")]
            pool = []
            for o in opts:
                valid, _, _ = values_for(o, fx, tab)
                if valid:
                    pool.append((o["name"], valid[0]))
            uncovered = {frozenset(p) for p in itertools.combinations([n for n, _ in pool], 2)}
            rnd = random.Random(19)
            while uncovered:
                chosen = []
                candidates = pool[:]
                rnd.shuffle(candidates)
                for n, v in candidates:
                    if len(chosen) >= 6:
                        break
                    if not chosen or any(frozenset((n, c)) in uncovered for c, _ in chosen):
                        chosen.append((n, v))
                for x, y in itertools.combinations([n for n, _ in chosen], 2):
                    uncovered.discard(frozenset((x, y)))
                argv = list(all_bases["render"]["demo"])
                for n, v in chosen:
                    argv = with_option(argv, n, v)
                jobs.append(("render", " ".join(n for n, _ in chosen), "demo", argv, "pairwise", [n for n, _ in chosen]))

        def execute(job):
            path, name, bname, argv, kind, ref = job
            code, err, sig = runner.run(argv, path)
            base_sig = None
            if kind == "valid":
                base_sig = runner.run(ref, path)[2]
            elif kind == "override":
                base_sig = runner.run(ref, path)[2]
            elif kind == "repeat":
                base_sig = runner.run(argv, path, salt=1)[2]
            return job, code, err, sig, base_sig

        results = []
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool_ex:
            for r in pool_ex.map(execute, jobs):
                results.append(r)
        effect = {}
        for (path, name, bname, argv, kind, ref), code, err, sig, base_sig in results:
            if any(o in name.split() for o in args.show.split(",") if o):
                effect_word = "" if base_sig is None else (" effect" if sig != base_sig else " no effect")
                first = err.strip().splitlines()[0] if err.strip() else ""
                print(f"show: {path} [{bname}] {kind}: exit {code}{effect_word}: {' '.join(argv[len(path.split()):])}"
                      + (f"\n      {first[:160]}" if code == 2 else ""))
            where = f"{path} [{bname}] {' '.join(argv[len(path.split()):])}"
            if code < 0:
                failures.append(f"{where}: killed by signal {signal.Signals(-code).name}")
                continue
            if code in EXIT_CODES.get(path, {}):
                continue
            if code not in (0, 2):
                failures.append(f"{where}: exit {code}, expected 0 or 2\n    {err.strip()[:300]}")
                continue
            first_line = err.strip().splitlines()[0] if err.strip() else ""
            err_lines = [l for l in err.splitlines() if "error" in l or l.startswith("-")] or [first_line]
            named = lambda names: any(n in l for l in err_lines for n in names)
            if kind in ("valid", "boundary", "invalid", "needs", "excludes", "pairwise") and code == 2:
                names = [name] if kind in ("valid", "boundary", "invalid") else (list(ref) if kind != "pairwise" else ref)
                names = names + [w for w in argv if w.startswith("-")] if kind in ("valid", "boundary") else names
                if not named(names):
                    failures.append(f"{where}: exit 2 but the message names none of {names}:\n    {err.strip()[:300]}")
            if kind == "invalid" and code == 0:
                failures.append(f"{where}: an invalid value was accepted")
            if kind == "excludes" and code != 2:
                failures.append(f"{where}: options declared exclusive were accepted together")
            if kind == "needs" and code != 2:
                failures.append(f"{where}: accepted without the option it needs")
            if kind == "override":
                if code != 0:
                    failures.append(f"{where}: exit {code}:\n    {err.strip()[:300]}")
                elif sig != base_sig:
                    failures.append(f"{where}: differs from the overriding option alone (order or override broken)")
            if kind == "repeat" and sig != base_sig:
                failures.append(f"{where}: two identical runs give different outputs (timings? add the command "
                                "to TIMED)")
            if kind == "valid":
                key = (path, name)
                # A note naming the option says why it changes nothing here.
                said = any("note:" in l and name in l for l in err.splitlines())
                effect.setdefault(key, []).append((bname, code, sig != base_sig or said, " ".join(argv)))
        for (path, name), runs in sorted(effect.items()):
            accepted = [(b, e) for b, c, e, _ in runs if c == 0]
            listed = NO_EFFECT.get((path, name)) or NO_EFFECT.get(("*", name))
            if listed and not any(e for _, e in accepted):
                notes.append(f"{path} {name}: not checked for an effect: {listed}")
            elif not accepted:
                failures.append(f"{path} {name}: no run accepted any valid value tried ({', '.join(b for b, *_ in runs)})")
            elif not any(e for _, e in accepted):
                if (path, name) in NO_EFFECT or ("*", name) in NO_EFFECT:
                    notes.append(f"{path} {name}: no effect, listed: {NO_EFFECT.get((path, name)) or NO_EFFECT[('*', name)]}")
                else:
                    failures.append(f"{path} {name}: accepted and changed nothing on {', '.join(b for b, _ in accepted)}")
            else:
                quiet = [a for b, c, e, a in runs if c == 0 and not e]
                if quiet and name in PARTIAL:
                    notes.append(f"{path} {name}: {len(quiet)} runs changed nothing, listed: {PARTIAL[name]}")
                elif quiet:
                    failures.append(f"{path} {name}: accepted and changed nothing in " + "; ".join(quiet))
        for n in notes:
            print("note:", n)
        for f in failures:
            print("FAIL:", f)
        print(f"option space: {len(tree['commands'])} commands, {sum(len(c['options']) for c in tree['commands'])} options, "
              f"{len(jobs)} checks, {runner.count} runs")
        by_time = sorted(runner.seconds.items(), key=lambda kv: -kv[1][1])
        print("process time by command: " + ", ".join(f"{c} {n} runs {t:.0f} s" for c, (n, t) in by_time))
        print(f"{len(jobs) - len(failures)} passed, {len(failures)} failed")
        return 1 if failures else 0
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
