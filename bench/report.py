#!/usr/bin/env python3
"""Turns bench/results/accuracy.csv into the figures and docs/accuracy.md.

    /usr/bin/python3 bench/report.py [CSV]      (Debian's python3 with numpy and matplotlib)
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = os.path.join(ROOT, "docs")
IMAGES = os.path.join(DOCS, "images")

LABELS = {
    "embree-hemicube": "Embree hemicube (robust)",
    "embree-hemicube-fast": "Embree hemicube (robust off)",
    "gl-egl-hemicube": "GL hemicube, EGL, whole faces",
    "gl-osmesa-hemicube": "GL hemicube, OSMesa, whole faces",
    "gl-egl-hemicube-texel": "GL hemicube, EGL, per-texel pipeline",
    "embree-hemisphere-grid": "Embree hemisphere, pixel centres",
    "embree-hemisphere-jitter": "Embree hemisphere, jittered",
    "exact": "Exact (beam-traced) hemicube",
}
ORDER = list(LABELS)


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["size"] = int(r["size"])
        for k in ("seconds_per_vertex", "cosine_error", "solid_error"):
            r[k] = float(r[k])
        r["triangles"] = int(r["triangles"]) if r["triangles"] else None
    return rows


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else float("nan")


def by_method_size(rows):
    groups = defaultdict(list)
    for r in rows:
        groups[(r["method"], r["size"])].append(r)
    return groups


def slope(xs, ys):
    xs, ys = np.log(np.array(xs, float)), np.log(np.maximum(np.array(ys, float), 1e-300))
    if len(xs) < 2:
        return float("nan")
    return float(np.polyfit(xs, ys, 1)[0])


def main():
    csv_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "bench", "results", "accuracy.csv")
    rows = load(csv_path)
    analytic = [r for r in rows if r["kind"] == "analytic"]
    meshes = [r for r in rows if r["kind"] == "mesh"]
    os.makedirs(IMAGES, exist_ok=True)

    # 1. error against time, analytic scenes (mean over scenes), log-log.
    groups = by_method_size(analytic)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    curves = {}
    for method in ORDER:
        sizes = sorted(s for (m, s) in groups if m == method)
        if not sizes:
            continue
        t = [mean(r["seconds_per_vertex"] for r in groups[(method, s)]) for s in sizes]
        e = [mean(r["cosine_error"] for r in groups[(method, s)]) for s in sizes]
        u = [mean(r["solid_error"] for r in groups[(method, s)]) for s in sizes]
        curves[method] = (sizes, t, e, u)
        ax.loglog([max(x, 1e-6) for x in t], e, "o-", label=LABELS[method])
    ax.set_xlabel("time per vertex (s), this 2-core machine, llvmpipe for GL")
    ax.set_ylabel("mean |error| of the cosine-weighted visible fraction")
    ax.set_title("Accuracy against time, analytic occluders (closed forms)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(IMAGES, "accuracy-error-vs-time.png"), dpi=110)
    plt.close(fig)

    # 2. time against triangles at 32 per face side; 3. time against resolution on the bunny.
    def mesh_plot(x_key, keep, xlabel, ylabel, title, name):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for method in ORDER:
            pts = sorted((r[x_key], r["seconds_per_vertex"]) for r in meshes
                         if r["method"] == method and keep(r))
            if pts:
                ax.loglog([p[0] for p in pts], [max(p[1], 1e-6) for p in pts], "o-",
                          label=LABELS[method])
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(IMAGES, name), dpi=110)
        plt.close(fig)

    mesh_plot("triangles", lambda r: r["size"] == 32, "triangles in the scene",
              "time per vertex (s), 32 x 32 per face",
              "Cost against triangle count (bunny, killeroo at Loop levels 0-3)",
              "accuracy-time-vs-triangles.png")
    mesh_plot("size", lambda r: r["scene"] == "bunny", "texels per face side R",
              "time per vertex (s), bunny", "Cost against resolution (the bunny, 69k triangles)",
              "accuracy-time-vs-resolution.png")

    write_doc(curves, meshes, analytic)


def time_for(times, errors, target):
    """Time at which the error first falls to target, interpolated log-log; NaN if never."""
    for k in range(1, len(errors)):
        if errors[k] <= target < errors[k - 1] and times[k] > 0 and times[k - 1] > 0:
            f = (math.log(target) - math.log(errors[k - 1])) / (math.log(errors[k]) - math.log(errors[k - 1]))
            return math.exp(math.log(times[k - 1]) + f * (math.log(times[k]) - math.log(times[k - 1])))
    if errors and errors[0] <= target:
        return times[0]
    return float("nan")


def fmt(x):
    return "%.2e" % x if x == x else "—"


def write_doc(curves, meshes, analytic):
    template = open(os.path.join(ROOT, "bench", "accuracy.md.in")).read()
    lines = ["| method | size | time per vertex (s) | cosine-weighted error | unweighted error |",
             "|---|---|---|---|---|"]
    rates = ["| method | error against size: slope (log-log) | time for 1e-3 | time for 1e-4 |",
             "|---|---|---|---|"]
    for method in ORDER:
        if method not in curves:
            continue
        sizes, t, e, u = curves[method]
        for s, ti, ei, ui in zip(sizes, t, e, u):
            unit = "R = %d" % s if "hemicube" in method or method == "exact" else "%d rays" % s
            lines.append("| %s | %s | %s | %s | %s |" % (LABELS[method], unit, fmt(ti), fmt(ei), fmt(ui)))
        if method == "exact":  # no convergence: the error is the scenes' own (finite walls)
            rates.append("| %s | none: exact at every R | %s | %s |" % (
                LABELS[method], fmt(t[0]), fmt(t[0])))
            continue
        k = slope(sizes, e)
        rates.append("| %s | %.2f (per %s) | %s | %s |" % (
            LABELS[method], k, "R" if "hemicube" in method else "ray count",
            fmt(time_for(t, e, 1e-3)), fmt(time_for(t, e, 1e-4))))
    mesh_lines = ["| mesh | triangles | method | R | time per vertex (s) | cosine error vs exact |",
                  "|---|---|---|---|---|---|"]
    for r in sorted(meshes, key=lambda r: (r["triangles"], ORDER.index(r["method"]), r["size"])):
        if r["size"] in (16, 32, 64, 128):
            mesh_lines.append("| %s | %d | %s | %d | %s | %s |" % (r["scene"], r["triangles"], LABELS[r["method"]],
                                                               r["size"], fmt(r["seconds_per_vertex"]),
                                                               fmt(r["cosine_error"])))
    scenes = sorted(set(r["scene"] for r in analytic))
    text = (template.replace("@ANALYTIC_TABLE@", "\n".join(lines))
            .replace("@RATES_TABLE@", "\n".join(rates))
            .replace("@MESH_TABLE@", "\n".join(mesh_lines))
            .replace("@SCENES@", ", ".join(scenes)))
    with open(os.path.join(DOCS, "accuracy.md"), "w") as f:
        f.write(text)
    print("wrote docs/accuracy.md and docs/images/accuracy-*.png")


if __name__ == "__main__":
    main()
