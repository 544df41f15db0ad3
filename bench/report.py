#!/usr/bin/env python3
"""Writes docs/accuracy.md, docs/exact.md and docs/hardware.md from their templates
(bench/accuracy.md.in, bench/exact.md.in, bench/hardware.md.in) and the results files, and the
accuracy figures (docs/images/accuracy-*.png).

    /usr/bin/python3 bench/report.py [CSV]         the docs and the figures (Debian's python3,
                                                   with numpy and matplotlib)
    python3 bench/report.py --docs-only [CSV]      the docs only (the figures are not
                                                   reproducible byte for byte)
    python3 bench/report.py --check [CSV]          exit 1 if a doc differs from what its
                                                   template and the results give (ctest
                                                   docs_generated_report)

The results: bench/results/accuracy.csv (bench/run.sh), hard_cases.json and exact.json
(bench/hard_cases.py: what the tests print), hardware.json (bench/hardware.py: pbrt runs of the
GL path). --check and --docs-only only read them (no test or render is run) and need neither
numpy nor matplotlib. Placeholders are {{name}} (and the tables' @NAME@); a template whose
prose a new result contradicts (a claim checked below) stops the generator, naming it.
"""
import csv
import json
import math
import os
import re
import sys
from collections import defaultdict
from decimal import ROUND_HALF_UP, Decimal

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = os.path.join(ROOT, "docs")
IMAGES = os.path.join(DOCS, "images")
RESULTS = os.path.join(ROOT, "bench", "results")
GENERATED = [("accuracy.md.in", "accuracy.md"), ("exact.md.in", "exact.md"),
             ("hardware.md.in", "hardware.md")]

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


class Stale(Exception):
    pass


def claim(holds, what):
    """A statement of a template's prose that the results must bear out."""
    if not holds:
        raise Stale(what)


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["size"] = int(r["size"])
        for k in ("seconds_per_vertex", "cosine_error", "solid_error"):
            r[k] = float(r[k])
        r["triangles"] = int(r["triangles"]) if r["triangles"] else None
    return rows


def load_json(name):
    with open(os.path.join(RESULTS, name)) as f:
        return json.load(f)


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else float("nan")


def geomean(values):
    values = list(values)
    return math.exp(sum(math.log(v) for v in values) / len(values))


def by_method_size(rows):
    groups = defaultdict(list)
    for r in rows:
        groups[(r["method"], r["size"])].append(r)
    return groups


def slope(xs, ys):
    """Least-squares slope of log ys against log xs."""
    if len(xs) < 2:
        return float("nan")
    lx = [math.log(x) for x in xs]
    ly = [math.log(max(y, 1e-300)) for y in ys]
    mx, my = mean(lx), mean(ly)
    return (sum((a - mx) * (b - my) for a, b in zip(lx, ly)) /
            sum((a - mx) ** 2 for a in lx))


# Figures in prose: rounded half up from the digits a test printed (repr of the parsed float),
# so that 5.65e-03 reads 5.7e-3 whatever its binary value.
def _decimal(x):
    return Decimal(repr(float(x)))


def sci(x, digits=2):
    """2.1e-2: `digits` significant digits, the exponent without padding."""
    if x == 0:
        return "0"
    d = _decimal(x)
    e = d.adjusted()
    m = d.scaleb(-e).quantize(Decimal(1).scaleb(1 - digits), rounding=ROUND_HALF_UP)
    if abs(m) >= 10:
        e += 1
        m = d.scaleb(-e).quantize(Decimal(1).scaleb(1 - digits), rounding=ROUND_HALF_UP)
    return "%se%d" % (m, e)


def sig(x, digits=2):
    """0.089, 1.3, 54, 560: `digits` significant digits, no exponent."""
    if x == 0:
        return "0"
    d = _decimal(x)
    e = d.adjusted()
    r = d.quantize(Decimal(1).scaleb(e + 1 - digits), rounding=ROUND_HALF_UP)
    if r.adjusted() > e:  # 0.0996 -> 0.10, not 0.100
        r = d.quantize(Decimal(1).scaleb(e + 2 - digits), rounding=ROUND_HALF_UP)
    return format(r, "f")


def fixed(x, places):
    return str(_decimal(x).quantize(Decimal(1).scaleb(-places), rounding=ROUND_HALF_UP))


def ms(seconds):
    return sig(seconds * 1e3)


def table_ms(seconds):
    """8.6 ms, 54 ms, 138 ms: two significant digits, whole milliseconds from 100 ms."""
    return (sig(seconds * 1e3) if seconds < 0.1 else "%d" % round(seconds * 1e3)) + " ms"


def duration(seconds):
    """0.089 ms, 54 ms, 0.56 s."""
    return sig(seconds) + " s" if seconds >= 0.1 else ms(seconds) + " ms"


def count(n):
    return "{:,}".format(int(n))


def span(values, fmt, dash="–"):
    """min–max of values in fmt, or one value where they round alike."""
    lo, hi = fmt(min(values)), fmt(max(values))
    return lo if lo == hi else lo + dash + hi


def span_sig(values):
    """min–max to two significant digits, or three where two round them alike."""
    for digits in (2, 3):
        lo, hi = sig(min(values), digits), sig(max(values), digits)
        if lo != hi:
            return lo + "–" + hi
    return lo


def signed(x, digits=3):
    return ("+" if x >= 0 else "−") + sci(abs(x), digits)


def minus(x, fmt):
    return ("−" + fmt(-x)) if x < 0 else fmt(x)


def fmt(x):
    return "%.2e" % x if x == x else "—"


def figures(curves, meshes):
    """docs/images/accuracy-*.png (matplotlib, imported only here)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(IMAGES, exist_ok=True)
    # 1. error against time, analytic scenes (mean over scenes), log-log.
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for method in ORDER:
        if method in curves:
            sizes, t, e, u = curves[method]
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


def analytic_curves(analytic):
    """method -> (sizes, mean time, mean cosine error, mean unweighted error) over the scenes."""
    groups = by_method_size(analytic)
    curves = {}
    for method in ORDER:
        sizes = sorted(s for (m, s) in groups if m == method)
        if sizes:
            curves[method] = (
                sizes, [mean(r["seconds_per_vertex"] for r in groups[(method, s)]) for s in sizes],
                [mean(r["cosine_error"] for r in groups[(method, s)]) for s in sizes],
                [mean(r["solid_error"] for r in groups[(method, s)]) for s in sizes])
    return curves


def time_for(times, errors, target):
    """Time at which the error first falls to target, interpolated log-log; NaN if never."""
    for k in range(1, len(errors)):
        if errors[k] <= target < errors[k - 1] and times[k] > 0 and times[k - 1] > 0:
            f = (math.log(target) - math.log(errors[k - 1])) / (math.log(errors[k]) - math.log(errors[k - 1]))
            return math.exp(math.log(times[k - 1]) + f * (math.log(times[k]) - math.log(times[k - 1])))
    if errors and errors[0] <= target:
        return times[0]
    return float("nan")


def accuracy_tables(curves, meshes, analytic):
    lines = ["| method | size | time per vertex (s) | cosine-weighted error | unweighted error |",
             "|---|---|---|---|---|"]
    rates = ["| method | error against size: slope (log-log) | time for 1e-3 | time for 1e-4 |",
             "|---|---|---|---|"]
    slopes = {}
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
        k = slopes[method] = slope(sizes, e)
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
    return {"@ANALYTIC_TABLE@": "\n".join(lines), "@RATES_TABLE@": "\n".join(rates),
            "@MESH_TABLE@": "\n".join(mesh_lines), "@SCENES@": ", ".join(scenes)}, slopes


class Printed:
    """The lines a test printed (bench/results/hard_cases.json, exact.json), by back end and
    case."""

    def __init__(self, records):
        self.records = records

    def case(self, backend, case, R=None):
        found = [r for r in self.records if r.get("backend") == backend and
                 r.get("case") == case and (R is None or r.get("R") == R)]
        if len(found) != 1:
            raise Stale("%d printed lines for %s %r R=%s (expected one)" % (
                len(found), backend, case, R))
        return found[0]

    def text(self, backend, prefix):
        found = [r for r in self.records if r.get("backend") == backend and
                 r["text"].startswith(prefix)]
        if len(found) != 1:
            raise Stale("%d printed lines for %s %r... (expected one)" % (
                len(found), backend, prefix))
        return found[0]["text"]

    def texts(self, backends, prefix):
        return [self.text(b, prefix) for b in backends]

    def where(self, predicate):
        return [r for r in self.records if predicate(r)]


def match(pattern, text):
    m = re.search(pattern, text)
    if not m:
        raise Stale("no %r in the printed line %r" % (pattern, text))
    return m.groups()


ALL_THREE = ("embree", "objectlist", "gl")


def accuracy_values(curves, slopes, rows, hard, exact_printed, frames, hardware, v):
    """The figures of docs/accuracy.md's prose and its hard-cases table."""
    meshes = [r for r in rows if r["kind"] == "mesh"]

    def at(method, size):
        sizes, t, e, u = curves[method]
        return t[sizes.index(size)], e[sizes.index(size)]

    def mesh(scene, method, size):
        found = [r for r in meshes if r["scene"] == scene and r["method"] == method and
                 r["size"] == size]
        claim(len(found) == 1, "one accuracy.csv row for %s %s %d" % (scene, method, size))
        return found[0]

    big = max(meshes, key=lambda r: r["triangles"])["scene"]
    small = min(meshes, key=lambda r: r["triangles"])["scene"]
    # Embree hemicube, R = 32, 64, 128, 256.
    t32, e32 = at("embree-hemicube", 32)
    t64, e64 = at("embree-hemicube", 64)
    t128, e128 = at("embree-hemicube", 128)
    t256, e256 = at("embree-hemicube", 256)
    claim(e32 < 2e-3, "Embree at R = 32 is 'up to about 1e-3'")
    v["rec_r32_error"] = sci(e32)
    v["rec_r32_time"] = duration(t32)
    b = mesh("bunny", "embree-hemicube", 32)
    v["rec_r32_bunny_time"] = duration(b["seconds_per_vertex"])
    v["rec_r32_bunny_error"] = sci(b["cosine_error"])
    v["rec_r64_gain"] = fixed(e32 / e64, 1)
    v["rec_r64_cost"] = sig(t64 / t32)
    claim(e128 < 3e-4 and e256 < 1e-4, "Embree at R = 128 to 256 is 'about 1e-4 to 3e-4'")
    v["rec_r128"] = "%s at %s" % (sci(e128), duration(t128))
    v["rec_r256"] = "%s at %s" % (sci(e256), duration(t256))
    claim(slopes["embree-hemicube"] < -1, "Embree's error 'falls faster than 1/R'")
    v["rec_embree_slope"] = minus(slopes["embree-hemicube"], lambda x: fixed(x, 1))
    # The exact method.
    sizes, t, e, u = curves["exact"]
    v["rec_exact_error"] = sci(max(e), 1)
    small_r = [ti for s, ti in zip(sizes, t) if s <= 32]
    v["rec_exact_analytic_time"] = span(small_r, ms) + " ms"
    claim(max(small_r) < t128, "the exact method at R <= 32 costs 'less than Embree at R = 128'")
    v["rec_exact_small"] = duration(mesh(small, "exact", 32)["seconds_per_vertex"])
    v["rec_exact_bunny"] = duration(mesh("bunny", "exact", 32)["seconds_per_vertex"])
    v["rec_exact_big"] = duration(mesh(big, "exact", 32)["seconds_per_vertex"])
    v["rec_embree_meshes"] = "%s, %s and %s ms" % tuple(
        ms(mesh(m, "embree-hemicube", 32)["seconds_per_vertex"]) for m in (small, "bunny", big))
    # The jittered hemisphere: its first size below 1e-3.
    sizes, t, e, u = curves["embree-hemisphere-jitter"]
    k = next(i for i, x in enumerate(e) if x < 1e-3)
    v["rec_jitter"] = "%s at %s with %s rays" % (sci(e[k]), duration(t[k]), count(sizes[k]))
    jt = time_for(t, e, 1e-3)
    ht = time_for(*curves["embree-hemicube"][1:3], 1e-3)
    claim(jt < ht, "the jittered hemisphere reaches 1e-3 in 'a little less than the "
                   "hemicube's time'")
    grid = slopes["embree-hemisphere-grid"]
    claim(grid == max(slopes.values()),
          "the hemisphere at pixel centres 'converges slowest of all'")
    v["rec_grid_slope"] = minus(grid, lambda x: fixed(x, 2))
    # GL.
    g32, _ = at("gl-egl-hemicube", 32)
    g256, ge256 = at("gl-egl-hemicube", 256)
    claim(g256 < t256, "GL at R = 256 'beats Embree' on the analytic scenes")
    v["rec_gl_r32"] = duration(g32)
    v["rec_gl_r256"] = duration(g256)
    v["rec_embree_r256"] = duration(t256)
    v["rec_gl_bunny"] = duration(mesh("bunny", "gl-egl-hemicube", 32)["seconds_per_vertex"])
    v["rec_gl_big"] = duration(mesh(big, "gl-egl-hemicube", 32)["seconds_per_vertex"])
    v["rec_embree_bunny_big"] = "%s and %s ms" % tuple(
        ms(mesh(m, "embree-hemicube", 32)["seconds_per_vertex"]) for m in ("bunny", big))
    # Robust mode: the time with it over the time without, per scene (geometric mean over R).
    robust_cost(rows, v)
    # Whole faces against the per-texel pipeline, R = 256.
    tx256, _ = at("gl-egl-hemicube-texel", 256)
    claim(tx256 > g256, "the GL whole-face path is faster than the per-texel pipeline")
    v["rec_whole_face_ratio"] = fixed(tx256 / g256, 1)
    v["rec_whole_face_times"] = "%s against %s" % (duration(g256), duration(tx256))
    claim(ge256 > 1e-4 and ge256 > e256, "below 1e-4 'only the ray tracers' get there")
    v["rec_gl_floor"] = sci(ge256)
    closed = exact_printed["closed_forms"]
    v["beam_quadric_order"] = sci(max(closed["disk"], closed["sphere"]), 1)

    # The ray origin: frames on surfaces.
    bunny = {b: hard.text(b, "explicit frames at ") for b in
             ("embree", "embree-fast", "objectlist", "gl", "gl-osmesa", "exact")}
    parsed = {b: match(r"at (\d+) bunny vertices \S+ R=(\d+): texels differing from meshshape "
                       r"frames (\d+)", t) for b, t in bunny.items()}
    claim(all(p[2] == "0" for p in parsed.values()),
          "'every texel is equal on all six back ends' at the bunny vertices")
    claim(parsed["objectlist"][:2] == parsed["exact"][:2], "object list and exact at one size")
    v["surface_bunny_vertices"] = parsed["embree"][0]
    v["surface_bunny_R"] = parsed["embree"][1]
    v["surface_bunny_few"] = parsed["exact"][0]
    v["surface_bunny_few_R"] = parsed["exact"][1]
    means = frames["means"]
    v["surface_frames"] = str(frames["vertices"])
    v["surface_mean"] = fixed(means["embree"], 4)
    claim(fixed(means["gl"], 4) == v["surface_mean"], "'on Embree and on GL' the same mean")
    v["surface_mean_off"] = fixed(means["embree, rule off"], 3)
    bias = {}
    for case in ("vgroove 90", "vgroove 120", "cube corner"):
        bias[case] = [float(x) for x in match(
            r"bias on the exact fractions: cosine (\S+), unweighted (\S+)",
            hard.text("exact", case + " positions: the offset's bias"))]
    claim(sci(bias["vgroove 90"][0]) == sci(bias["cube corner"][0]),
          "the bias is the same 'on the 90° groove and in the corner'")
    v["surface_bias_90"] = signed(bias["vgroove 90"][0], 2)
    v["surface_bias_120"] = signed(bias["vgroove 120"][0], 2)
    unweighted = [b[1] for b in bias.values()]
    v["surface_bias_unweighted"] = "%s to %s" % (signed(min(unweighted), 2),
                                                 signed(max(unweighted), 2))
    v["near_bias_corner_2_9"] = "+" + fixed(hardware["near_plane"]["corner"]["bias"]["2^-9"][0], 2)

    hard_table(hard, v)


def robust_cost(rows, v):
    """What robust mode costs, from accuracy.csv: per scene, the geometric mean over R of the
    time per vertex with it over the time without."""
    times = {(r["scene"], r["kind"], r["method"], r["size"]): r["seconds_per_vertex"] for r in rows}
    ratios = {"analytic": {}, "mesh": {}}
    for (scene, kind, method, size), t in times.items():
        off = times.get((scene, kind, "embree-hemicube-fast", size))
        if method == "embree-hemicube" and off:
            ratios[kind].setdefault(scene, []).append(t / off)
    per = {k: {s: geomean(r) for s, r in v.items()} for k, v in ratios.items()}
    a, m = per["analytic"], per["mesh"]

    def cost(ratio):
        pct = round(100 * (ratio - 1))
        return ("+%d%%" % pct) if pct >= 0 else ("−%d%%" % -pct)

    sizes = sorted({r["size"] for r in rows if r["method"] == "embree-hemicube"})
    v["rec_robust_sizes"] = "%d to %d" % (sizes[0], sizes[-1])
    v["rec_robust_analytic"] = "%s (%s to %s per scene)" % (
        cost(geomean(a.values())), cost(min(a.values())), cost(max(a.values())))
    faster = sorted(s for s, r in m.items() if r < 1)
    claim(faster, "on the meshes robust mode was faster than without it on some of them (the "
                  "template says so; with none, state its cost there)")
    v["rec_robust_faster"] = "%d of the %d" % (len(faster), len(m))
    v["rec_robust_meshes"] = "%s to %s" % (cost(min(m.values())), cost(max(m.values())))
    v["rec_robust_bunny"] = "%s robust against %s without" % tuple(
        duration(times[("bunny", "mesh", meth, 32)])
        for meth in ("embree-hemicube", "embree-hemicube-fast"))


def hard_table(hard, v):
    """The measured column of docs/accuracy.md's hard cases."""
    # Closed and convex meshes, from meshshape frames.
    convex = []
    for b in ALL_THREE:
        for solid in ("grid box", "slab", "tetrahedron"):
            for orientation in ("auto", "flip"):
                t = hard.text(b, "%s %s: " % (solid, orientation))
                n, wrong = match(r"(\d+) vertices, texels != \d: (\d+)$", t)
                convex.append(int(wrong))
                if solid == "grid box":
                    v["hard_grid_box_vertices"] = n
    v["hard_convex_wrong"] = str(sum(convex))

    def evaluation(backend, case, R=None):
        return hard.case(backend, case, R)

    def err(r):
        return "%s ≤ %s" % (sci(r["cos_err"]), sci(r["cos_bound"]))

    def wrong(records):
        return str(sum(r["wrong"] for r in records))

    # V-groove on the crease.
    creases = hard.where(lambda r: r.get("case", "").startswith("vgroove on crease"))
    for degrees in (10, 90, 178):
        v["hard_crease_%d" % degrees] = err(
            evaluation("embree", "vgroove on crease %ddeg" % degrees, 32))
    v["hard_crease_wrong"] = wrong(creases)
    # Inside cube corner.
    corners = [evaluation("embree", "cube corner on corner", R) for R in (16, 32, 64)]
    v["hard_corner_errors"] = " / ".join(sci(r["cos_err"]) for r in corners)
    v["hard_corner_bounds"] = " / ".join(sci(r["cos_bound"]) for r in corners)
    v["hard_corner_wrong"] = wrong(hard.where(lambda r: r.get("case") == "cube corner on corner"))
    # Grazing occluders.
    grazing = ["disk 2^-8 above the eye", "disk 2^-9 below the eye",
               "wall 1.8e-4 rad above the horizon"]
    v["hard_grazing_wrong"] = wrong(hard.where(lambda r: r.get("case") in grazing))
    v["hard_grazing_errors"] = ", ".join(sci(evaluation("embree", c)["cos_err"]) for c in grazing)
    # Frames placed on surfaces by hand.
    explicit = []
    for b in ("embree", "objectlist", "gl", "gl-osmesa", "exact"):
        for t in [r["text"] for r in hard.where(
                lambda r, b=b: r.get("backend") == b and
                r["text"].startswith("explicit frames on "))]:
            explicit.append(int(match(r"texels != \d: (\d+)$", t)[0]))
    placed = hard.where(lambda r: r.get("backend") in ("embree", "objectlist", "gl", "gl-osmesa",
                                                       "exact") and
                        r.get("case", "").endswith((" positions", " LookAt")))
    claim(len(placed) == 30, "30 frames placed on creases and corners by hand")
    v["hard_surface_wrong"] = str(sum(explicit) + sum(r["wrong"] for r in placed))
    # Embree without robust mode: the worst share of wrong texels.
    worst = (0, 0, 1)
    for r in hard.where(lambda r: r.get("backend") == "embree-fast"):
        if r["text"].startswith("explicit frames on "):
            n, w = (int(x) for x in match(r"(\d+) vertices, texels != \d: (\d+)$", r["text"]))
            total = n * 3 * 16 * 16  # R = 16: the computed texels of a local map
        elif "wrong" in r:
            w, total = r["wrong"], r["decided"]
        else:
            continue
        if w / total > worst[0]:
            worst = (w / total, w, total)
    claim(0 < worst[0] < 0.01, "Embree without robust mode leaks, 'within 1%'")
    v["hard_fast_leak"] = "%s of %s texels, %s%%" % (count(worst[1]), count(worst[2]),
                                                   fixed(100 * worst[0], 1))
    v["hard_fast_leak_share"] = fixed(100 * worst[0], 1) + "%"
    for b, key in (("embree", "embree"), ("gl", "gl")):
        v["hard_surface_errors_" + key] = " / ".join(
            sci(evaluation(b, c, 32)["cos_err"]) for c in
            ("vgroove 90 positions", "vgroove 120 positions", "cube corner positions"))
    # Far from the origin.
    far = hard.where(lambda r: " at T=" in r.get("case", ""))
    per_backend = defaultdict(int)
    for r in far:
        per_backend[r["backend"]] += 1
    claim(len(set(per_backend.values())) == 1, "as many far runs on each back end")
    v["hard_far_runs"] = str(next(iter(per_backend.values())))
    v["hard_far_wrong"] = wrong(far)
    v["hard_far_errors"] = "%s to %s" % (sci(min(r["cos_err"] for r in far)),
                                         sci(max(r["cos_err"] for r in far)))
    boxes = []
    for b in ("embree", "gl"):
        for r in hard.where(lambda r, b=b: r.get("backend") == b and
                            r["text"].startswith("grid box at T=")):
            boxes += [int(x) for x in match(r"!= 0: (\d+); vertices outwards, != 1: (\d+); "
                                            r"inwards, != 0: (\d+)$", r["text"])]
    v["hard_far_box_wrong"] = str(sum(boxes))
    # Scale, degenerate input.
    scaled = []
    for t in hard.texts(ALL_THREE, "powers of two, texels differing from scale 1: "):
        scaled += [int(x) for x in re.findall(r"2\^-?\d+:(\d+)", t)]
    for t in hard.texts(ALL_THREE, "scale 2^100 (beyond 1e30)"):
        scaled.append(int(match(r": (\d+)$", t)[0]))
    v["hard_scale_differ"] = str(max(scaled))
    v["hard_zero_area"] = str(max(int(match(r"texels changed (\d+),", t)[0]) for t in
                                  hard.texts(ALL_THREE, "zero-area and collinear")))
    v["hard_skinny_wrong"] = str(sum(int(match(r"wrong (\d+) of", t)[0]) for t in
                                     hard.texts(ALL_THREE, "skinny near-parallel")))
    v["hard_duplicates"] = str(max(max(int(x) for x in match(
        r"texels changed (\d+) (\d+) (\d+) (\d+);", t)) for t in
        hard.texts(ALL_THREE, "duplicate coplanar faces")))
    v["hard_t_junctions"] = str(sum(int(match(r"!= 0: (\d+)$", t)[0]) for t in
                                    hard.texts(ALL_THREE, "T-junctions")))
    v["hard_unreferenced"] = str(max(max(int(x) for x in match(r"texels changed (\d+) (\d+)$", t))
                                     for t in hard.texts(ALL_THREE, "unreferenced vertices")))
    refused = {match(r"(\d+ of \d+) refused", t)[0] for t in
               hard.texts(("embree", "gl"), "bad explicit frames")}
    claim(len(refused) == 1, "the same bad frames refused on every back end")
    v["hard_bad_frames"] = refused.pop()
    v["hard_orthonormality"] = sci(float(match(r"worst orthonormality (\S+)$", hard.text(
        "core", "nearly parallel up"))[0]), 2)
    v["hard_scene_errors"] = match(r"^non-finite or degenerate input: (\d+) cases", hard.text(
        "core", "non-finite or degenerate input"))[0]
    resolutions = [r["text"] for r in hard.where(lambda r: r.get("backend") == "core" and
                                                 "bad resolutions refused" in r["text"])]
    claim(len(resolutions) == 1, "one line of bad resolutions")
    v["hard_resolutions"] = match(r"^(\d+) bad resolutions", resolutions[0])[0]
    v["hard_memory"] = "needs %s, the machine has %s" % match(
        r"needs (.+?), this machine (.+?): refused", hard.text("core", "65536^2 image film"))


MESH_LABELS = {"killeroo L0": "killeroo, Loop level 0", "killeroo L1": "killeroo, level 1",
               "killeroo L2": "killeroo, level 2", "killeroo L3": "killeroo, level 3",
               "bunny": "bunny"}
DEFAULT_SEGMENTS = 4096  # exact_visibility's "integer quadricsegments"


def exact_values(curves, rows, exact_printed, v):
    """The figures of docs/exact.md."""
    closed = exact_printed["closed_forms"]
    for key, name in (("disk", "disk"), ("sphere", "sphere"), ("wall", "low wall"),
                      ("groove", "v-groove")):
        v["exact_closed_" + key] = sci(closed[name])
    lines = ["| sides | disk | tilted sphere (its solid angle is exact at any n) |",
             "|---|---|---|"]
    for o in exact_printed["quadric_outlines"]:
        lines.append("| %d%s | %s | %s |" % (o["segments"], " (default)" if o["segments"] ==
                                             DEFAULT_SEGMENTS else "", sci(o["disk"]),
                                             sci(o["sphere"])))
    v["exact_outline_table"] = "\n".join(lines)
    outlines = exact_printed["quadric_outlines"]
    claim(all(a["disk"] / b["disk"] > 100 for a, b in zip(outlines, outlines[1:])
              if b["segments"] <= 1024), "the outline error falls as segments^-4")
    # The point-sampled back ends against the exact map: R = 48, local, three frames.
    printed = Printed(exact_printed["lines"])
    for backend in ("embree", "objectlist", "gl"):
        frames = printed.where(lambda r, b=backend: r.get("backend") == b and
                               r.get("camera") == "hemicube_camera" and r.get("R") == 48)
        claim(len(frames) == 3, "three frames at R = 48")
        v["exact_cross_%s" % backend] = "%s of %s" % (
            count(sum(r["differ"] for r in frames)), count(sum(r["decided"] for r in frames)))
        v["exact_cross_partly_%s" % backend] = count(sum(r["partly"] for r in frames))
    # Cost, from accuracy.csv.
    meshes = [r for r in rows if r["kind"] == "mesh"]

    def row(scene, method, size):
        found = [r for r in meshes if r["scene"] == scene and r["method"] == method and
                 r["size"] == size]
        claim(len(found) == 1, "one accuracy.csv row for %s %s %d" % (scene, method, size))
        return found[0]

    sizes, t, e, u = curves["exact"]
    et32, et128 = t[sizes.index(32)], t[sizes.index(128)]
    hs, ht, he, hu = curves["embree-hemicube"]
    scenes = sorted(set(r["scene"] for r in rows if r["kind"] == "analytic"))
    lines = ["| scene | triangles | exact, R = 32 | exact, R = 128 | Embree hemicube R = 32 (its "
             "cosine error against exact) |", "|---|---|---|---|---|",
             "| analytic occluders (mean of %d) | 2 to 4 or a quadric | %s | %s | %s (%s against "
             "the closed forms) |" % (len(scenes), table_ms(et32), table_ms(et128),
                                      table_ms(ht[hs.index(32)]), sci(he[hs.index(32)]))]
    ratios, growth = [], []
    for scene, triangles in sorted({(r["scene"], r["triangles"]) for r in meshes},
                                   key=lambda s: s[1]):
        x32, x128 = row(scene, "exact", 32), row(scene, "exact", 128)
        em = row(scene, "embree-hemicube", 32)
        lines.append("| %s | %s | %s | %s | %s (%s) |" % (
            MESH_LABELS.get(scene, scene), count(triangles), table_ms(x32["seconds_per_vertex"]),
            table_ms(x128["seconds_per_vertex"]), table_ms(em["seconds_per_vertex"]),
            sci(em["cosine_error"])))
        claim(em["cosine_error"] < 1e-3, "Embree at R = 32 is good to 'a few 1e-4' on meshes")
        ratios.append(x32["seconds_per_vertex"] / em["seconds_per_vertex"])
        growth.append(x128["seconds_per_vertex"] / x32["seconds_per_vertex"])
    v["exact_cost_table"] = "\n".join(lines)
    claim(all(0.67 < g < 1.5 for g in growth),
          "on real meshes the exact cost 'hardly' grows with R")
    v["exact_r128_over_r32"] = fixed(et128 / et32, 1)
    claim(max(t[sizes.index(s)] for s in sizes if s <= 32) < ht[hs.index(128)],
          "the exact method at R <= 32 'costs less than Embree at R = 128' on the analytic scenes")
    v["exact_speedup"] = "%s to %s" % (sig(min(ratios)), sig(max(ratios)))
    v["exact_header_difference"] = sci(max(max(r["cosine_error"], r["solid_error"])
                                           for r in meshes if r["method"] == "exact"))


HW_SCENES = {"default.pbrt": "default", "hemicube.pbrt": "seed", "bunny-vertices.pbrt": "bunny",
             "killeroo-vertices.pbrt": "killeroo"}


def hardware_values(hw, v):
    """The figures of docs/hardware.md."""
    v["hw_renderer"] = hw["machine"]["gl_renderer"]
    # Near plane.
    near = hw["near_plane"]
    for case in ("corner", "groove90"):
        claim(near[case]["bias"]["0"] == near[case]["bias"]["embree"],
              "with no near plane the GL maps equal Embree's (%s)" % case)
    rows = ["| near | inside cube corner (√3/4, 1/4) | V-groove 90° (sin 45°, 1/2) |",
            "|---|---|---|"]
    for label, name in (("embree", "Embree (reference)"), ("0", "0 (default)"),
                        ("2^-12", "2^-12"), ("2^-9", "2^-9"), ("2^-6", "2^-6"),
                        ("2^-3", "2^-3")):
        rows.append("| %s | %s |" % (name, " | ".join(
            "%s / %s" % tuple(signed(x) for x in near[case]["bias"][label])
            for case in ("corner", "groove90"))))
    v["hw_near_table"] = "\n".join(rows)
    # Cross-check.
    for c in hw["cross_check"]:
        key = HW_SCENES[c["scene"]]
        v["hw_cc_%s_frames" % key] = count(c["frames"])
        v["hw_cc_%s_differing" % key] = "%s of %s (%s%%)" % (
            count(c["differing"]), count(c["texels"]), "%.4f" % c["percent"])
        v["hw_cc_%s_off" % key] = str(c["off_silhouette"])
        v["hw_cc_%s_cosine" % key] = sci(c["max_cosine"], 3)
    s = hw["seed_512"]
    per_frame = s["texels"] / s["frames"]
    v["hw_seed512_share"] = span([100 * d / per_frame for d in s["differing_per_frame"]],
                                 lambda x: fixed(x, 3)) + "%"
    # Speed.
    speed = {r["label"]: r for r in hw["speed"]}
    claim(all(r["maps_identical"] for r in hw["speed"]), "culled and unculled maps identical")
    for label, key in (("terrain", "terrain"), ("bunny", "bunny"), ("killeroo", "killeroo"),
                       ("seed scene", "seed")):
        r = speed[label]
        triangles = r["triangles_per_face_unculled"]
        claim(triangles == int(triangles), "every triangle drawn on every face, unculled")
        v["hw_speed_%s_triangles" % key] = count(triangles)
        v["hw_speed_%s_frames" % key] = count(r["frames"])
        v["hw_speed_%s_culled" % key] = span_sig(r["culled_seconds"]) + " s"
        v["hw_speed_%s_unculled" % key] = span_sig(r["unculled_seconds"]) + " s"
        v["hw_speed_%s_per_face" % key] = "%s / %s" % (count(round(r["triangles_per_face_culled"])),
                                                      count(triangles))
        v["hw_speed_%s_culled_ms" % key] = span_sig(
            [t / r["frames"] * 1e3 for t in r["culled_seconds"]]) + " ms"
        v["hw_speed_%s_unculled_ms" % key] = span_sig(
            [t / r["frames"] * 1e3 for t in r["unculled_seconds"]]) + " ms"
        gain = sum(r["unculled_seconds"]) / sum(r["culled_seconds"])
        v["hw_cull_gain_%s" % key] = fixed(gain, 1) + "x"
        if key in ("bunny", "killeroo"):
            claim(gain > 1.5, "culling pays where triangles dominate (%s)" % label)
        if key == "seed":
            claim(gain < 1.1, "culling does not pay on the fill-bound seed scene")
    gains = {k: float(v["hw_cull_gain_" + k][:-1]) for k in ("terrain", "bunny", "killeroo")}
    claim(gains["terrain"] < min(gains["bunny"], gains["killeroo"]),
          "culling pays less on the small terrain than on the meshes")
    v["hw_speed_seed_resolution"] = str(speed["seed scene"]["resolution"])
    # The fast integrator on the bunny.
    for frame in ("local", "global"):
        f = hw["fast"][frame]
        claim(f["maps_identical"], "culled and unculled fast maps identical (%s)" % frame)
        n = f["hemicubes"]
        p = "hw_fast_%s_" % frame
        v[p + "hemicubes"] = count(n)
        v[p + "files"] = count(f["files"])
        claim(f["files"] == n, "one file per hemicube")
        for key in ("culled", "unculled"):
            v[p + key] = span_sig(f[key + "_seconds"]) + " s"
            one = mean(f[key + "_one_frame_seconds"])
            v[p + key + "_ms"] = span_sig(
                [(t - one) / n * 1e3 for t in f[key + "_seconds"]]) + " ms"
        v[p + "one_frame"] = span_sig([mean(f["culled_one_frame_seconds"]),
                                       mean(f["unculled_one_frame_seconds"])]) + " s"
        v[p + "per_face"] = count(round(f["culled_triangles_per_face"]))
        v[p + "triangles"] = count(f["unculled_triangles_per_face"])
    e = hw["embree_bunny"]
    v["hw_embree_bunny_frames"] = count(e["frames"])
    v["hw_embree_bunny_seconds"] = span_sig(e["seconds"]) + " s"
    v["hw_embree_bunny_ms"] = sig(mean(e["seconds"]) / e["frames"] * 1e3, 1) + " ms"
    claim(mean(e["seconds"]) / e["frames"] < min(speed["bunny"]["culled_seconds"]) /
          speed["bunny"]["frames"], "on a CPU-only machine ray tracing wins on large meshes")


def fill(template_name, tables, v):
    with open(os.path.join(ROOT, "bench", template_name)) as f:
        text = f.read()
    for key, value in tables.items():
        text = text.replace(key, value)
    for key, value in v.items():
        text = text.replace("{{" + key + "}}", value)
    if "{{" in text:
        start = text.index("{{")
        raise Stale("unfilled placeholder %s in bench/%s" % (text[start:start + 40], template_name))
    return text


def main():
    args = sys.argv[1:]
    check = "--check" in args
    docs_only = check or "--docs-only" in args
    paths = [a for a in args if not a.startswith("--")]
    csv_path = paths[0] if paths else os.path.join(RESULTS, "accuracy.csv")
    rows = load(csv_path)
    analytic = [r for r in rows if r["kind"] == "analytic"]
    meshes = [r for r in rows if r["kind"] == "mesh"]
    curves = analytic_curves(analytic)
    if not docs_only:
        figures(curves, meshes)
    tables, slopes = accuracy_tables(curves, meshes, analytic)
    hard_json, exact_json = load_json("hard_cases.json"), load_json("exact.json")
    hardware = load_json("hardware.json")
    v = {}
    try:
        accuracy_values(curves, slopes, rows, Printed(hard_json["lines"]), exact_json,
                        hard_json["frames_on_surfaces"], hardware, v)
        exact_values(curves, rows, exact_json, v)
        hardware_values(hardware, v)
        texts = {doc: fill(template, tables, v) for template, doc in GENERATED}
    except Stale as e:
        sys.exit("report: %s. The results no longer bear out the templates (bench/*.md.in): "
                 "revise the prose, or the capture that wrote bench/results/" % e)
    if check:
        stale = []
        for doc, text in texts.items():
            with open(os.path.join(DOCS, doc)) as f:
                have = f.read()
            if have != text:
                import difflib

                diff = list(difflib.unified_diff(have.splitlines(), text.splitlines(),
                                                 "docs/" + doc, "generated", lineterm="", n=0))
                stale.append("docs/%s:\n%s" % (doc, "\n".join(diff[:12])))
        if stale:
            sys.exit("report: out of date with bench/results/ (rerun python3 bench/report.py "
                     "--docs-only; never edit a generated doc by hand):\n" + "\n".join(stale))
        print("report: %s match their templates and bench/results/" % ", ".join(
            "docs/" + d for d in texts))
        return
    for doc, text in texts.items():
        with open(os.path.join(DOCS, doc), "w") as f:
            f.write(text)
    print("report: wrote %s%s" % (", ".join("docs/" + d for d in texts),
                                  "" if docs_only else " and docs/images/accuracy-*.png"))


if __name__ == "__main__":
    main()
