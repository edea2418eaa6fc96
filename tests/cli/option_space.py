#!/usr/bin/env python3
"""The option-space test of the beeview command line (docs/cli.md).

It reads the command tree from the binary itself (`beeview help-tree`), so an
option is covered the day it is added, and runs every option of every command
with valid, boundary and invalid values, on each kind of scene (the demo world
with its georeference and skydome, a plain OBJ without georeference, a .eye
eye, the pinhole and the panoramic camera, a field site of a DEM and an
orthophoto; scene info on a DEM, an OBJ and a glTF file). For every run it
asserts:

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

The test's parts: option_space_inputs.py (fixtures, valid values of files and
vectors, base runs), option_space_values.py (the command tree, the values of
each option, argument lists), option_space_runner.py (runs and the signatures
of their outputs), option_space_checks.py (what every run must show); this
file makes the runs of every option and rule and reports.
"""
import argparse
import concurrent.futures
import itertools
import random
import shutil
import sys
import tempfile

from option_space_checks import check_effects, check_runs
from option_space_inputs import (OWN_MEANING, REMOVES, REMOVES_FROM_BOTH, SHARED_WITH_RENDER, Fixtures, bases,
                                 requires, table, table_for)
from option_space_runner import TIMED, Runner
from option_space_values import ALIASES, read_tree, value_in, values_for, with_extra, with_option, without

# A job: (command, option or rule, base name, argv, kind, reference), where the
# reference is the argv to compare with (valid, override), the option names the
# message may name (needs, excludes, pairwise), or None.


def option_jobs(cmd, cmd_bases, fx, tab, req, render_options, failures):
    """Every option of one command with its valid values (on every base run),
    boundary and invalid ones (on the main base run)."""
    path, jobs = cmd["path"], []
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
            first = bname == next(iter(cmd_bases))
            if opt["positional"]:
                # The base's own positional value (the word after the command) is
                # replaced, on the main base: valid values other than its own, and invalid ones.
                if first:
                    at = len(path.split())
                    for value in valid:
                        if base[at:at + 1] != value:
                            jobs.append((path, name, bname, base[:at] + value + base[at + 1:], "valid", base))
                    for value in invalid:
                        jobs.append((path, name, bname, base[:at] + value + base[at + 1:], "invalid", None))
                continue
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
    return jobs


def rule_jobs(cmd, base, fx, tab, req):
    """The declared rules of one command, both ways: exclusions (either order),
    needs (the option without the one it needs) and overrides."""
    path, jobs = cmd["path"], []
    by_name = {o["name"]: o for o in cmd["options"]}

    def value_of(n):
        v, _, _ = values_for(by_name[n], fx, tab)
        return v[0] if v else []
    for o in cmd["options"]:
        for other in o["excludes"]:
            # What either option replaces leaves the base (--dem and --demo-triangles both replace
            # its --scene), so that the message is about the pair.
            replaced = [n for x in (o["name"], other) for n in REMOVES.get(x, []) + REMOVES_FROM_BOTH.get(x, [])]
            for a, b in ((o["name"], other), (other, o["name"])):
                argv = with_option(with_option(without(base, replaced), a, value_of(a)), b, value_of(b))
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
    return jobs


def pairwise_jobs(tree, render_base, fx, tab):
    """Render on the demo world with up to 6 options at once, until every pair
    of render options has met at least once."""
    render_cmd = next(c for c in tree["commands"] if c["path"] == "render")
    # The options that choose the scene are left out: the runs are on the demo world.
    opts = [o for o in render_cmd["options"]
            if o["name"] not in ("--scene", "-o", "--out", "--demo-triangles", "--dem", "--ortho")]
    pool = []
    for o in opts:
        valid, _, _ = values_for(o, fx, tab)
        if valid:
            pool.append((o["name"], valid[0]))
    uncovered = {frozenset(p) for p in itertools.combinations([n for n, _ in pool], 2)}
    rnd = random.Random(19)
    jobs = []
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
        argv = list(render_base)
        for n, v in chosen:
            argv = with_option(argv, n, v)
        jobs.append(("render", " ".join(n for n, _ in chosen), "demo", argv, "pairwise", [n for n, _ in chosen]))
    return jobs


def all_jobs(tree, fx, only, failures):
    """Every job of the test, in order: per command its options and rules, each
    command's main base twice, the pairwise render runs."""
    tab = table(fx)
    req = requires(fx)
    all_bases = bases(fx)
    render_options = {o["name"] for c in tree["commands"] if c["path"] == "render" for o in c["options"]}
    jobs = []
    for cmd in tree["commands"]:
        path = cmd["path"]
        if cmd["has_subcommands"] or (only and path != only):
            continue
        if path not in all_bases:
            failures.append(f"{path}: a command the test has no base run for (add it to bases())")
            continue
        cmd_bases = all_bases[path]
        cmd_tab = table_for(tab, path)
        jobs += option_jobs(cmd, cmd_bases, fx, cmd_tab, req, render_options, failures)
        jobs += rule_jobs(cmd, next(iter(cmd_bases.values())), fx, cmd_tab, req)
    # Each command's main base twice: an output that differs between
    # identical runs (a timing) would make every option look effective.
    for cmd in tree["commands"]:
        if not cmd["has_subcommands"] and cmd["path"] in all_bases and (not only or cmd["path"] == only):
            base = next(iter(all_bases[cmd["path"]].values()))
            jobs.append((cmd["path"], "(none)", "main", base, "repeat", None))
    if not only or only == "render":
        jobs += pairwise_jobs(tree, all_bases["render"]["demo"], fx, table_for(tab, "render"))
    return jobs


def execute(runner, job):
    """Runs a job (and the run it is compared with): (job, code, stderr, signature, reference signature)."""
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


def show_runs(results, show):
    """--show: every run of those options: kind, exit code, whether it had an effect."""
    for (path, name, bname, argv, kind, ref), code, err, sig, base_sig in results:
        if any(o in name.split() for o in show.split(",") if o):
            effect_word = "" if base_sig is None else (" effect" if sig != base_sig else " no effect")
            first = err.strip().splitlines()[0] if err.strip() else ""
            print(f"show: {path} [{bname}] {kind}: exit {code}{effect_word}: {' '.join(argv[len(path.split()):])}"
                  + (f"\n      {first[:160]}" if code == 2 else ""))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("beeview")
    ap.add_argument("source_dir")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only")
    ap.add_argument("--show", default="", help="comma-separated options, e.g. --show=--haze,--sun")
    args = ap.parse_args()
    root = tempfile.mkdtemp(prefix="beeview-options-")
    failures = []
    try:
        fx = Fixtures(args.beeview, args.source_dir, root)
        tree = read_tree(args.beeview)
        runner = Runner(args.beeview, root)
        jobs = all_jobs(tree, fx, args.only, failures)
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool_ex:
            results = list(pool_ex.map(lambda job: execute(runner, job), jobs))
        show_runs(results, args.show)
        run_failures, effect = check_runs(results)
        effect_failures, notes = check_effects(effect)
        failures += run_failures + effect_failures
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
