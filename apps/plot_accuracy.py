# Error vs view time of every sampling method (log-log), the Pareto frontier
# marked. Run by `beeview bench accuracy`, which writes:
#   plot_accuracy.py ACCURACY_JSON OUT_PNG
# The PNG is 1100 x 650 pixels (100 dpi).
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
    fig, ax = plt.subplots(figsize=(11, 6.5), dpi=100)
    colours = {"disk": "#1f77b4", "square": "#2ca02c", "vogel": "#d62728"}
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
    ax.set_title("Accuracy vs time (labels: samples traced per ommatidium; reference: Vogel, %d samples)"
                 % data["reference"]["samples"])
    ax.grid(True, which="both", linewidth=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out_png, format="png")


if __name__ == "__main__":
    main()
