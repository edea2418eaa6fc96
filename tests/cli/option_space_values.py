"""The option-space test's values (option_space.py): the command tree as
`beeview help-tree` prints it, the valid, boundary and invalid values of each
option, and the editing of argument lists (options set, replaced, removed)."""
import json
import os
import re
import subprocess

ALIASES = {}  # option name -> every spelling ("--out" -> {"-o", "--out"}), from the tree

# Invalid values of text options that their type cannot suggest.
INVALID_TEXT = {
    "--at-crs": ["EPSG:25832,491420", "EPSG:999999,491420,5629295", "EPSG:25832,491420,5629295,1e9",
                 "EPSG:25832,nan,5629295"],
    "--crs": ["EPSG:999999", "no-such-crs"],
}


def read_tree(exe):
    """The command tree of `exe help-tree`; every option's spellings go into ALIASES."""
    tree = json.loads(subprocess.run([exe, "help-tree"], capture_output=True, text=True, check=True).stdout)
    for c in tree["commands"]:
        for o in c["options"]:
            if o["names"]:
                ALIASES.setdefault(o["name"], set()).update(o["names"])
    return tree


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
    invalid += [[v] for v in INVALID_TEXT.get(name, [])]
    return valid, boundary, invalid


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


def with_option(base, name, value):
    """base argv with `name value...` replacing an existing occurrence (any spelling) or appended."""
    argv = list(base)
    while (span := option_span(argv, name)) is not None:
        del argv[span[0]:span[1]]
    return argv + [name] + list(value)
