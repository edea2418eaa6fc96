#!/usr/bin/env python3
"""Writes docs/hard-cases.md: every HardCases test and the property it asserts.

The property is the comment block right above each TEST(HardCases, Name) in
tests/<library>/test_hard_cases*.cpp (and the parameterised cases' instances), so the
page cannot drift from the suite:

    python3 scripts/list-hard-cases.py          # rewrite docs/hard-cases.md
    python3 scripts/list-hard-cases.py --check [TEST_BINARY ...]
        # exit 1 if the page is out of date, a case has no comment, or the
        # test binaries' HardCases tests (--gtest_list_tests) differ from it
"""
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "hard-cases.md"
AREAS = [
    ("eyemodel/test_hard_cases.cpp", "Eye model (zone routine, borders, species and ommatidia files)"),
    ("render/test_hard_cases_render.cpp", "Renderer (sampler, cameras, textures, geometry, effects)"),
    ("geo/test_hard_cases_geo.cpp", "Geo (UTM/UPS, georeference, tracks and flight paths)"),
    ("cli/test_hard_cases_cli.cpp", "Command line (NaN/inf in every FLOAT option and in --at-utm, zero vectors)"),
]
MIN_CASES = 40


def comment_above(lines, i):
    """The // comment lines directly above line i, joined into one paragraph."""
    block = []
    j = i - 1
    while j >= 0 and lines[j].lstrip().startswith("//"):
        block.append(lines[j].lstrip()[2:].strip())
        j -= 1
    return " ".join(reversed(block)).strip()


def cases_of(path):
    lines = path.read_text().splitlines()
    out = []
    text = "\n".join(lines)
    for i, line in enumerate(lines):
        m = re.match(r"TEST\(HardCases, (\w+)\)", line)
        if m:
            out.append((m.group(1), comment_above(lines, i)))
            continue
        m = re.match(r"TEST_P\((\w+), (\w+)\)", line)
        if m:
            fixture, name = m.groups()
            inst = re.search(r"INSTANTIATE_TEST_SUITE_P\(HardCases, " + fixture +
                             r",\s*::testing::(Values|ValuesIn)\(([^)]*)\)", text, re.S)
            if not inst:
                continue
            values = inst.group(2)
            if inst.group(1) == "ValuesIn":
                array = re.search(re.escape(values.strip()) + r"\[\]\s*=\s*\{([^}]*)\}", text, re.S)
                values = array.group(1) if array else ""
            params = re.findall(r'"([^"]+)"', values)
            prop = comment_above(lines, i)
            for k, p in enumerate(params):
                pname = re.sub(r"[ -]", "_", p)
                out.append((f"{fixture}.{name}/{pname}",
                            f"`beeview {p}`: {prop}" if k == 0 else f"As above, for `beeview {p}`." if prop else ""))
    return out


def render():
    all_cases = []
    parts = [
        "# Hard cases: what the suite covers",
        "",
        "Every `HardCases` test (docs/hard-cases.md) and the property it asserts: a value, a bound or an exact",
        "error. Generated from the tests' own comments by `scripts/list-hard-cases.py`; the test",
        "`HardCases.DocsListEveryCase` fails when this page is out of date. Run them with",
        "`ctest -R HardCases` in the build folder.",
        "",
        "Related suites: the bad-input corpus (`tests/bad_inputs/`, one malformed file per case,",
        "run through the CLI: exact message, exit 2, no file written), the libFuzzer harnesses",
        "(`tests/fuzz/`, `scripts/fuzz.sh`), the ASan + UBSan run of the whole suite",
        "(`scripts/test-sanitizers.sh`) and the SIGKILL test of atomic outputs (`AtomicWrites.*`).",
        "",
    ]
    for fname, title in AREAS:
        cases = cases_of(ROOT / "tests" / fname)
        all_cases += cases
        parts += [f"## {title}", "", f"`tests/{fname}`, {len(cases)} cases.", "", "| Case | Property |", "|---|---|"]
        for name, prop in cases:
            parts.append(f"| `{name}` | {prop.replace('|', chr(92) + '|')} |")
        parts.append("")
    parts.insert(7, f"**{len(all_cases)} cases.**")
    parts.insert(8, "")
    return "\n".join(parts), all_cases


def registered(binaries):
    """HardCases test names of the binaries, in the page's form."""
    names = set()
    for b in binaries:
        out = subprocess.run([b, "--gtest_list_tests", "--gtest_filter=HardCases*"], capture_output=True,
                             text=True, check=True).stdout
        suite = None
        for line in out.splitlines():
            if not line.startswith(" "):
                suite = line.strip().rstrip(".")
            elif suite is not None:
                test = line.split("#")[0].strip()
                names.add(test if suite == "HardCases" else suite.split("/", 1)[1] + "." + test)
    return names


def main():
    text, cases = render()
    missing = [n for n, p in cases if not p]
    if "--check" in sys.argv:
        ok = True
        binaries = [a for a in sys.argv[1:] if a != "--check"]
        if binaries:
            listed, actual = {n for n, _ in cases}, registered(binaries)
            if listed != actual:
                print("docs/hard-cases.md and the test binaries disagree: only in the page: "
                      f"{sorted(listed - actual)}; only in the binaries: {sorted(actual - listed)}")
                ok = False
        if missing:
            print("hard cases without a comment stating their property: " + ", ".join(missing))
            ok = False
        if len(cases) < MIN_CASES:
            print(f"only {len(cases)} hard cases, at least {MIN_CASES} expected")
            ok = False
        if not DOC.exists() or DOC.read_text() != text:
            print(f"{DOC.relative_to(ROOT)} is out of date: run python3 scripts/list-hard-cases.py")
            ok = False
        if ok:
            print(f"{len(cases)} hard cases, all listed in {DOC.relative_to(ROOT)}")
        sys.exit(0 if ok else 1)
    DOC.write_text(text)
    print(f"wrote {DOC.relative_to(ROOT)}: {len(cases)} cases" + (f" ({len(missing)} without comment)" if missing else ""))


if __name__ == "__main__":
    main()
