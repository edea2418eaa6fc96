#!/usr/bin/env python3
"""What Python adds to render_agent(): N calls from Python versus the same N
bee-eye renders looped in C++, in one process, on one renderer and pose.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_agent_overhead.py [--calls 1000] [--rounds 7]

Each round times `calls` render_agent() calls from Python (the dict and its
numpy arrays included) and `calls` renders, each with the ommatidia's
world-frame directions, in the C++ loop (Renderer._time_agent_renders_cpp),
in alternating order. Reports the
median per-call times and the median of the per-round ratios (the machine
is shared and noisy: the ratio within a round is the robust figure).
"""

import argparse
import json
import statistics
import sys
import time

import beeview


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--calls", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--samples", type=int, default=1, help="rays per ommatidium (default 1)")
    ap.add_argument("--demo-triangles", type=int, default=1_000_000)
    ap.add_argument("--json", help="also write the figures to this JSON file")
    args = ap.parse_args()

    r = beeview.Renderer(demo_triangles=args.demo_triangles, num_samples=args.samples)
    s = r.settings()
    print(f"scene: {s['scene']}; {s['ommatidia']} ommatidia x {s['samples_traced']} ray(s); kernel {s['kernel']}",
          file=sys.stderr)
    for _ in range(50):  # warm up caches and TBB's threads
        r.render_agent()
    r._time_agent_renders_cpp(50)

    py_s, cpp_s, ratios = [], [], []
    for k in range(args.rounds):
        def python_loop():
            t0 = time.perf_counter()
            for _ in range(args.calls):
                r.render_agent()
            return time.perf_counter() - t0

        if k % 2 == 0:
            p = python_loop()
            c = r._time_agent_renders_cpp(args.calls)
        else:
            c = r._time_agent_renders_cpp(args.calls)
            p = python_loop()
        py_s.append(p)
        cpp_s.append(c)
        ratios.append(p / c)
        print(f"round {k + 1}: python {p:.3f} s, C++ {c:.3f} s, ratio {p / c:.4f}", file=sys.stderr)

    result = {
        "calls": args.calls, "rounds": args.rounds, "ommatidia": s["ommatidia"], "rays_per_ommatidium": s["samples_traced"],
        "python_ms_per_call_median": 1e3 * statistics.median(py_s) / args.calls,
        "cpp_ms_per_call_median": 1e3 * statistics.median(cpp_s) / args.calls,
        "ratio_median": statistics.median(ratios), "ratio_min": min(ratios), "ratio_max": max(ratios),
    }
    print(f"render_agent() from Python: {result['python_ms_per_call_median']:.4f} ms per call; C++ loop "
          f"{result['cpp_ms_per_call_median']:.4f} ms; Python adds {100 * (result['ratio_median'] - 1):+.2f} % "
          f"(median of {args.rounds} rounds, range {100 * (result['ratio_min'] - 1):+.2f} .. "
          f"{100 * (result['ratio_max'] - 1):+.2f} %)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
