#!/usr/bin/env python3
"""The thesis' section 6.2 snippet with beeview's Python API, and a tiny agent.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/thesis_snippet.py [--out-dir out]

1. Loads the demo terrain (generated and cached by `bash scripts/run.sh`),
   sets the position and direction, renders the bee view, shows it with
   matplotlib (saved as a figure when there is no display) and saves it as a
   PNG; switches to the pinhole camera with an 80 degree field of view and
   saves that too.
2. An agent loop: 50 steps of "look, turn toward the brightest patch of
   ground the bee sees ahead, fly 0.5 m forward at 5 m above the ground",
   printing the path.
"""

import argparse
import os
import sys

import matplotlib

if not os.environ.get("DISPLAY") and "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")  # no display: save the figure instead of showing it
import matplotlib.pyplot as plt
import numpy as np

import beeview


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out-dir", default="out", help="where the PNGs go (default: out)")
    parser.add_argument("--demo-triangles", type=int, default=1_000_000, help="size of the demo terrain")
    parser.add_argument("--steps", type=int, default=50, help="agent steps")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)

    # --- the thesis' snippet (section 6.2), on the demo terrain ------------
    renderer = beeview.Renderer(demo_triangles=args.demo_triangles)  # the scene, the honeybee's eyes
    renderer.position = [20.0, 0.0, -30.0]
    renderer.place_above_ground(5.0)  # the thesis set y = 1 on its flat test scene
    renderer.direction = [1.5, 0, -1]
    img = renderer.render()  # (H, W, 3) uint8

    plt.figure(figsize=(6, 6))
    plt.imshow(img)
    plt.axis("off")
    plt.title("bee view, 5 m above the demo terrain")
    if matplotlib.get_backend().lower() == "agg":
        figure = os.path.join(args.out_dir, "bee_view_figure.png")
        plt.savefig(figure, dpi=100, bbox_inches="tight")
        print(f"saved the matplotlib figure to {figure}")
    else:
        plt.show()

    beeview.write_image(img, os.path.join(args.out_dir, "beeview.png"))  # the thesis saved it with PIL

    renderer.mode = beeview.Renderer.Pinhole  # or "pinhole"
    renderer.set_pinhole_fov(80)              # or renderer.pinhole_fov = 80
    img2 = renderer.render()
    beeview.write_image(img2, os.path.join(args.out_dir, "pinhole.png"))
    print(f"wrote {args.out_dir}/beeview.png {img.shape[1]}x{img.shape[0]} and "
          f"{args.out_dir}/pinhole.png {img2.shape[1]}x{img2.shape[0]}")

    # --- a tiny agent --------------------------------------------------------
    renderer.mode = "bee"
    renderer.quality = "fast"  # 49 rays per ommatidium: an agent wants many looks per second
    step_m, height_m, max_turn_deg = 0.5, 5.0, 15.0
    print("step,x_m,z_m,height_m,heading_deg,turn_deg")
    for step in range(args.steps):
        seen = renderer.render_agent()
        az, el = seen["azimuth"], seen["elevation"]
        ground_ahead = (np.abs(az) < 60) & (el < -10) & (el > -60)
        brightness = seen["color"][ground_ahead].mean(axis=1)
        target_az = float(az[ground_ahead][np.argmax(brightness)])  # degrees, positive to the right
        turn = float(np.clip(0.5 * target_az, -max_turn_deg, max_turn_deg))
        renderer.rotate_right(turn)
        d = renderer.direction
        level = np.array([d[0], 0.0, d[2]]) / np.hypot(d[0], d[2])
        renderer.position = renderer.position + step_m * level
        renderer.place_above_ground(height_m)
        p = renderer.position
        print(f"{step + 1},{p[0]:.3f},{p[2]:.3f},{height_m:.1f},{renderer.heading:.2f},{round(turn, 2) + 0.0:+.2f}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except beeview.InputError as e:
        print(f"thesis_snippet: error: {e}", file=sys.stderr)
        sys.exit(2)
