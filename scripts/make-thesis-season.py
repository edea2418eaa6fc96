#!/usr/bin/python3
"""Writes a season manifest the size of the thesis' 2013 season (153 flights,
111,624 frames at the balanced quality, the thesis' 462 samples) over the demo
terrain, with synthetic radar tracks (slow loops around the radar), so that
`beeview season plan` can estimate what such a season costs (docs/seasons.md).

    /usr/bin/python3 scripts/make-thesis-season.py /tmp/thesis-season
    beeview season plan /tmp/thesis-season/season.json --calibrate 20 --nodes 100
"""

import argparse
import json
import math
import os

FLIGHTS, FRAMES = 153, 111_624


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", help="output folder (created)")
    ap.add_argument("--flights", type=int, default=FLIGHTS)
    ap.add_argument("--frames", type=int, default=FRAMES, help="frames in all flights")
    args = ap.parse_args()
    if not (1 <= args.flights <= args.frames):
        ap.error("need 1 <= flights <= frames")
    os.makedirs(os.path.join(args.folder, "tracks"), exist_ok=True)
    flights = []
    base, extra = divmod(args.frames, args.flights)
    for i in range(args.flights):
        n = base + (1 if i < extra else 0)  # frames of this flight: n s of track (n + 1 fixes) at 1 fps
        r, phase = 10 + 15 * ((i * 37) % 100) / 100, 2 * math.pi * i / args.flights
        name = f"flight{i + 1:03d}"
        with open(os.path.join(args.folder, "tracks", name + ".csv"), "w") as f:
            f.write("time_s,x_m,y_m\n")
            for t in range(n + 1):
                a = phase + 2 * math.pi * t / 240  # one loop in 4 minutes
                f.write(f"{t},{r * math.cos(a):.2f},{r * math.sin(a) - 5:.2f}\n")
        flights.append({"name": name, "track": f"tracks/{name}.csv", "fps": 1, "quality": "balanced",
                        "out": f"out/{name}"})
    with open(os.path.join(args.folder, "season.json"), "w") as f:
        json.dump({"_": f"{args.flights} synthetic flights, {args.frames} frames (scripts/make-thesis-season.py)",
                   "flights": flights}, f, indent=1)
    print(f"wrote {args.folder}/season.json: {args.flights} flights, {args.frames} frames")


if __name__ == "__main__":
    main()
