"""The option-space test's checks (option_space.py): what each run must show
(no signal; exit 0, or exit 2 naming an option; the declared rules; an effect
of every accepted option) and the documented exceptions to it."""
import signal

# Options accepted without a visible effect in these tests, and why.
NO_EFFECT = {
    ("*", "--force"): "acts only when the default output exists (excluded with -o); tested by "
                      "Cli*.DefaultOutput*IsNeverSilentlyOverwritten",
    ("eye export", "--format"): "its one value is the default (eye); the option names the format for the ones to come",
    ("season plan", "--demo-triangles"): "plan --calibrate 0 renders nothing; the frame counts do not depend on the terrain",
    ("season verify", "--demo-triangles"): "verify of a season with no frames reports every frame missing on any terrain",
    ("bench season", "--demo-triangles"): "its outputs are timings (masked here); season render shows the effect",
    ("*", "manifest"): "the base run's own input; a missing manifest is checked as an invalid value",
    **{(bench, "--ortho"): "the outputs are timings and the scene's size; an orthophoto adds texture lookups "
                           "(timings) and a texture of a few KiB (0.0 MiB): render and flight show its effect"
       for bench in ("bench render", "bench accuracy", "bench effects")},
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
    "--no-shadows": "the flat test canvas casts no shadow on itself, nor do the field site's gentle hills (2 m of relief "
                    "over 32 m: no hill stands between the 3-degree sun and ground that faces it; a block on a DEM "
                    "does cast one)",
    "--axes": "left-handed mirrors z: the test canvas lies in the plane z = 0; bench accuracy's errors are masked",
    "--texture-filter": "bilinear is the default lookup",
    "--sampler": "disk is the --quality fast preset's pattern",
}

# Exit codes other than 0 and 2 that a command documents.
EXIT_CODES = {"season verify": {1: "the season is incomplete (docs/seasons.md)"}}


def check_runs(results):
    """Failures of the runs (job, code, stderr, signature, reference signature),
    in their order, and per (command, option) its valid runs: (base name, exit
    code, whether it had an effect, argv)."""
    failures, effect = [], {}
    for (path, name, bname, argv, kind, ref), code, err, sig, base_sig in results:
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
    return failures, effect


def check_effects(effect):
    """(failures, notes): every accepted option must change something, unless
    NO_EFFECT or PARTIAL says why it does not."""
    failures, notes = [], []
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
    return failures, notes
