#!/usr/bin/python3
"""Plots bench/results/shading_convergence.json: RMSE against seconds, per scene and sampler."""
import json
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("shading_plot: no matplotlib (scripts/install-deps.sh --bench installs it)")

results = json.load(open(sys.argv[1]))
cases = []
for r in results:
    if r["case"] not in cases:
        cases.append(r["case"])
fig, axes = plt.subplots(1, len(cases), figsize=(4.2 * len(cases), 3.6))
if len(cases) == 1:
    axes = [axes]
for ax, case in zip(axes, cases):
    for sampler, style in [("random", "o--"), ("lowdiscrepancy", "s-")]:
        rows = [r for r in results if r["case"] == case and r["sampler"] == sampler]
        ax.loglog([r["seconds"] for r in rows], [r["rmse"] for r in rows], style, label=sampler)
        for r in rows:
            ax.annotate(str(r["spp"]), (r["seconds"], r["rmse"]), fontsize=7,
                        textcoords="offset points", xytext=(3, 3))
    ax.set_title(case, fontsize=9)
    ax.set_xlabel("seconds (whole run)")
    ax.set_ylabel("RMSE vs reference (clamped to [0,1])")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
print("wrote %s" % sys.argv[2], file=sys.stderr)
