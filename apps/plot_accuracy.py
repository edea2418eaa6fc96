# Left: error vs view time of every sampling method (log-log), the Pareto
# frontier marked. Right: error vs rays traced per view, with the error of
# the thesis' 462-sample disk (when measured) as a line. Run by
# `beeview bench accuracy`, which writes:
#   plot_accuracy.py ACCURACY_JSON OUT_PNG
# The PNG is 1500 x 650 pixels (100 dpi).
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    data_path, out_png = sys.argv[1], sys.argv[2]
    with open(data_path) as f:
        data = json.load(f)
    rows = data["rows"]
    fig, (ax, ax_rays) = plt.subplots(1, 2, figsize=(15, 6.5), dpi=100)
    colours = {"disk": "#1f77b4", "square": "#2ca02c", "vogel": "#d62728", "vogel-rotated": "#ff7f0e",
               "filtered": "#9467bd", "adaptive": "#8c564b"}
    methods = []
    for r in rows:
        if r["method"] not in methods:
            methods.append(r["method"])
    for m in methods:
        rs = sorted((r for r in rows if r["method"] == m), key=lambda r: r["view_s_median"])
        ax.plot([r["view_s_median"] for r in rs], [max(r["rmse_255"], 1e-4) for r in rs], "o-",
                color=colours.get(m, None), label=m)
        for r in rs:
            ax.annotate(str(r["samples"]), (r["view_s_median"], max(r["rmse_255"], 1e-4)), fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
    # Pareto frontier: no other configuration is both faster and more accurate.
    pts = sorted(rows, key=lambda r: (r["view_s_median"], r["rmse_255"]))
    front, best = [], float("inf")
    for r in pts:
        if r["rmse_255"] < best:
            front.append(r)
            best = r["rmse_255"]
    ax.plot([r["view_s_median"] for r in front], [max(r["rmse_255"], 1e-4) for r in front], "--", color="black",
            linewidth=1.0, label="Pareto frontier")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("view time (s, median; %d ommatidia, both eyes)" % data["ommatidia"])
    ax.set_ylabel("RMSE per ommatidium vs reference (0-255)")
    ax.set_title("Error vs time (labels: samples per ommatidium; reference: Vogel, %d)"
                 % data["reference"]["samples"])
    ax.grid(True, which="both", linewidth=0.3)
    ax.legend()
    for m in methods:
        rs = sorted((r for r in rows if r["method"] == m), key=lambda r: r["rays_per_view"])
        ax_rays.plot([r["rays_per_view"] for r in rs], [max(r["rmse_255"], 1e-4) for r in rs], "o-",
                     color=colours.get(m, None), label=m)
    thesis = [r for r in rows if r["method"] == "disk" and r["requested_samples"] == 462]
    if thesis:
        ax_rays.axhline(thesis[0]["rmse_255"], color="black", linestyle=":", linewidth=1.0,
                        label="thesis disk, 462 samples: RMSE %.3f" % thesis[0]["rmse_255"])
        ax_rays.axvline(thesis[0]["rays_per_view"] / 4, color="grey", linestyle=":", linewidth=1.0,
                        label="1/4 of its rays")
    ax_rays.set_xscale("log")
    ax_rays.set_yscale("log")
    ax_rays.set_xlabel("rays traced per view (mean over the viewpoints)")
    ax_rays.set_ylabel("RMSE per ommatidium vs reference (0-255)")
    ax_rays.set_title("Error vs rays")
    ax_rays.grid(True, which="both", linewidth=0.3)
    ax_rays.legend()
    fig.tight_layout()
    fig.savefig(out_png, format="png")


if __name__ == "__main__":
    main()
