#!/usr/bin/env python3
"""Turns bench/results/performance.json into docs/performance.md and its figures.

    /usr/bin/python3 bench/performance_report.py [JSON]   (Debian's python3 with matplotlib)
    python3 bench/performance_report.py --docs-only [JSON]  the docs only, not the figures
    python3 bench/performance_report.py --check [JSON]      exit 1 if a doc differs (ctest
                                                            docs_generated)
"""
import json
import math
import os
import sys

CHECK = "--check" in sys.argv[1:]
DOCS_ONLY = CHECK or "--docs-only" in sys.argv[1:]


class _NoFigures:
    """Stands in for matplotlib with --check, which compares the text only."""

    def __getattr__(self, name):
        return self

    def __call__(self, *args, **kwargs):
        return self

    def __iter__(self):
        return iter((self, self))


if DOCS_ONLY:
    plt = _NoFigures()
else:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = os.path.join(ROOT, "docs")
IMAGES = os.path.join(DOCS, "images")
TEMPLATE = os.path.join(ROOT, "bench", "performance.md.in")
BAKE_TEMPLATE = os.path.join(ROOT, "bench", "bake.md.in")


def verdict(value, target, higher=True):
    ok = value >= target if higher else value <= target
    if ok:
        return "met"
    if higher:
        return "missed by %.0f%%" % (100 * (1 - value / target))
    return "missed by %.1f points" % (100 * (value - target))


def software_table(runs):
    lines = ["| mesh | frame | threads | Mrays/s: pipeline (files) | pipeline (no output) | "
             "bare Embree loop | closest hit per ray | pipeline / bare | pipeline / closest "
             "hit | blocked rays equal |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        for run in r["runs"]:
            best_bare = best_bare_seconds(run)
            equal = (run["blocked_pipeline"] == run["blocked_bare"] ==
                     run["blocked_closest_hit"] == run["blocked_packet16"])
            lines.append("| %s (%d tri) | %s %d² | %d | %.1f | %.1f | %.1f | %.1f | %.0f%% (%.0f%% "
                         "with files) | %.2fx (%.2fx) | %s |" % (
                             r["label"], r["triangles"], r["frame_type"], r["resolution"],
                             run["threads"], run["pipeline_mrays_per_s"],
                             run["pipeline_noop_mrays_per_s"], run["rays"] / best_bare * 1e-6,
                             run["closest_hit_mrays_per_s"],
                             100 * best_bare / run["pipeline_noop_seconds"],
                             100 * best_bare / run["pipeline_seconds"],
                             run["closest_hit_seconds"] / run["pipeline_noop_seconds"],
                             run["closest_hit_seconds"] / run["pipeline_seconds"],
                             "yes" if equal else "no (%d, %d, %d)" % (
                                 run["blocked_pipeline"], run["blocked_bare"],
                                 run["blocked_closest_hit"])))
    return "\n".join(lines)


def span(values, scale, fmt):
    """'a to b' of the values times scale in fmt, or one figure where they print alike."""
    lo, hi = fmt % (scale * min(values)), fmt % (scale * max(values))
    return lo if lo == hi else "%s to %s" % (lo, hi)


def best_bare_seconds(run):
    return min(run["bare_seconds"], run["bare_incoherent_seconds"], run["packet16_seconds"])


def by_threads(r, threads):
    for run in r["runs"]:
        if run["threads"] == threads:
            return run
    return None


def overhead(run):
    s = run["pipeline_stage_seconds"]
    total = sum(s.values())
    work = s["ray_generation"] + s["visibility"]
    return {k: v / total for k, v in s.items()}, 1 - work / total


def main():
    args = [a for a in sys.argv[1:] if a not in ("--check", "--docs-only")]
    path = args[0] if args else os.path.join(ROOT, "bench", "results", "performance.json")
    with open(path) as f:
        res = json.load(f)
    os.makedirs(IMAGES, exist_ok=True)
    v = {}
    v["machine"] = "%s, %d logical CPUs" % (res["machine"].get("cpu", "unknown CPU"),
                                             res["machine"]["cpus"])
    sw = res["software"]
    v["software_table"] = software_table(sw)
    frames = sw[0]["frames"]
    v["software_frames"] = "{:,}".format(frames)

    # Targets over every mesh and frame type, two threads.
    two = [by_threads(r, max(x["threads"] for x in r["runs"])) for r in sw]
    one = [by_threads(r, 1) for r in sw]
    bare_ratio = min(best_bare_seconds(t) / t["pipeline_noop_seconds"] for t in two)
    bare_ratio_files = min(best_bare_seconds(t) / t["pipeline_seconds"] for t in two)
    ao_ratio = min(t["closest_hit_seconds"] / t["pipeline_noop_seconds"] for t in two)
    ao_ratio_files = min(t["closest_hit_seconds"] / t["pipeline_seconds"] for t in two)
    v["bare_ratio"] = "%.0f%%" % (100 * bare_ratio)
    v["bare_ratio_files"] = "%.0f%%" % (100 * bare_ratio_files)
    v["bare_verdict"] = verdict(bare_ratio, 0.85)
    v["ao_ratio"] = "%.2fx" % ao_ratio
    v["ao_ratio_files"] = "%.2fx" % ao_ratio_files
    v["ao_verdict"] = verdict(ao_ratio, 2.0)
    coherent = [t["bare_seconds"] / t["bare_incoherent_seconds"] for t in two]
    v["coherent_ratio"] = "%.2f to %.2f" % (min(coherent), max(coherent))
    packets = [t["packet16_seconds"] / t["bare_incoherent_seconds"] for t in two]
    v["packet_ratio"] = "%.2f to %.2f" % (min(packets), max(packets))
    blocked = [t["blocked_pipeline"] / t["rays"] for t in two]
    v["blocked_share"] = "%.0f%% to %.0f%%" % (100 * min(blocked), 100 * max(blocked))
    speedups = [o["pipeline_seconds"] / t["pipeline_seconds"] for o, t in zip(one, two) if o]
    speedups_noop = [o["pipeline_noop_seconds"] / t["pipeline_noop_seconds"]
                     for o, t in zip(one, two) if o]
    v["thread_speedup"] = "%.2fx to %.2fx" % (min(speedups), max(speedups))
    v["thread_speedup_noop"] = "%.2fx to %.2fx" % (min(speedups_noop), max(speedups_noop))
    v["thread_verdict"] = verdict(min(speedups), 1.8)

    # Sequence overhead, 32x32, two threads.
    rows = ["| mesh | frame | placement | ray generation | visibility | film (accumulate, "
            "build, encode) | file system | overhead |", "|---|---|---|---|---|---|---|---|"]
    worst = 0
    worst_cpu = 0
    for r, t in zip(sw, two):
        shares, total = overhead(t)
        worst = max(worst, total)
        worst_cpu = max(worst_cpu, total - shares["file_io"])
        rows.append("| %s | %s | %.2f%% | %.1f%% | %.1f%% | %.1f%% | %.1f%% | **%.1f%%** |" % (
            r["label"], r["frame_type"], 100 * shares["placement"],
            100 * shares["ray_generation"], 100 * shares["visibility"], 100 * shares["film"],
            100 * shares["file_io"], 100 * total))
    v["overhead_table"] = "\n".join(rows)
    # The same stage times in the prose: shares over the two-thread runs, and per frame on one
    # thread for the local frames.
    shares = [overhead(t)[0] for t in two]
    v["stage_visibility_share"] = span([x["visibility"] for x in shares], 100, "%.0f") + "%"
    v["stage_rays_share"] = span([x["ray_generation"] for x in shares], 100, "%.0f") + "%"
    v["stage_file_share"] = span([x["file_io"] for x in shares], 100, "%.1f") + "%"
    v["stage_film_share"] = span([x["film"] for x in shares], 100, "%.1f") + "%"
    per_file = [t["pipeline_stage_seconds"]["file_io"] / r["frames"] for r, t in zip(sw, two)]
    v["stage_file_us"] = span(per_file, 1e6, "%.0f")
    v["stage_file_of_tracing"] = span(
        [t["pipeline_stage_seconds"]["file_io"] / (t["pipeline_stage_seconds"]["ray_generation"] +
                                                   t["pipeline_stage_seconds"]["visibility"])
         for t in two], 100, "%.0f") + "%"
    local = [(r, o) for r, o in zip(sw, one) if o and r["frame_type"] == "local"]
    st = [(r["frames"], o["pipeline_stage_seconds"]) for r, o in local]
    v["stage_local_trace_ms"] = span([(s["ray_generation"] + s["visibility"]) / n
                                      for n, s in st], 1e3, "%.2f")
    v["stage_local_file_us"] = span([s["file_io"] / n for n, s in st], 1e6, "%.0f")
    v["stage_local_film_us"] = span([s["film"] / n for n, s in st], 1e6, "%.0f")
    v["stage_local_file_film_share"] = span([(s["file_io"] + s["film"]) / sum(s.values())
                                             for n, s in st], 100, "%.0f") + "%"
    v["overhead_worst"] = "%.1f%%" % (100 * worst)
    v["overhead_cpu_worst"] = "%.1f%%" % (100 * worst_cpu)
    v["overhead_verdict"] = verdict(worst, 0.05, higher=False)

    # GL.
    gl = res["gl"]
    rows = ["| mesh | triangles | plain per-face readback (ms) | batched, no culling (ms) | "
            "optimized (ms) | optimized / plain | triangles drawn per hemicube (of 5x) | "
            "Embree, 1 thread (ms) | culled = unculled | per-face texels differing |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for g in gl:
        rows.append("| %s | %s | %.2f | %.2f | %.2f | %.1fx | %s (%s) | %.3f | %s | %d of %s |" % (
            g["label"], "{:,}".format(g["triangles"]), g["plain_ms_per_hemicube"],
            g["unculled_ms_per_hemicube"], g["optimized_ms_per_hemicube"],
            g["plain_ms_per_hemicube"] / g["optimized_ms_per_hemicube"],
            "{:,.0f}".format(g["optimized_triangles_per_hemicube"]),
            "{:,.0f}".format(g["unculled_triangles_per_hemicube"]),
            g["embree_ms_per_hemicube"], "yes" if g["maps_identical"] == "true" else "NO",
            g["plain_texels_differing"], "{:,}".format(g["texels_compared"])))
    v["gl_table"] = "\n".join(rows)
    gl_ratio = min(g["plain_ms_per_hemicube"] / g["optimized_ms_per_hemicube"] for g in gl)
    v["gl_ratio"] = "%.1fx" % gl_ratio
    v["gl_ratio_max"] = "%.1fx" % max(g["plain_ms_per_hemicube"] / g["optimized_ms_per_hemicube"]
                                      for g in gl)
    v["gl_verdict"] = verdict(gl_ratio, 3.0)
    v["gl_renderer"] = gl[0]["gl_renderer"]
    v["gl_frames"] = str(gl[0]["frames"])

    # Crossover: GL and Embree cost against triangles (per hemicube, one thread each).
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    tri = [g["triangles"] for g in gl]
    for key, label, style in (("plain_ms_per_hemicube", "GL, plain per-face readback", "s--"),
                              ("unculled_ms_per_hemicube", "GL, batched, no culling", "^--"),
                              ("optimized_ms_per_hemicube", "GL, optimized (culling, batched)",
                               "o-"),
                              ("embree_ms_per_hemicube", "Embree, 1 thread", "d-")):
        ax.loglog(tri, [g[key] for g in gl], style, label=label)
    ax.set_xlabel("triangles in the scene")
    ax.set_ylabel("ms per local 32x32 hemicube")
    ax.set_title("Cost per hemicube on llvmpipe and Embree (this machine)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(IMAGES, "performance-gl-vs-triangles.png"), dpi=110)
    plt.close(fig)

    gr = res["gl_resolution"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    rs = [g["resolution"] for g in gr]
    ax.loglog(rs, [g["optimized_ms_per_hemicube"] for g in gr], "o-", label="GL, optimized")
    ax.loglog(rs, [g["embree_ms_per_hemicube"] for g in gr], "d-", label="Embree, 1 thread")
    ax.set_xlabel("texels per face side R")
    ax.set_ylabel("ms per local hemicube (bunny)")
    ax.set_title("Cost per hemicube against resolution")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(IMAGES, "performance-gl-vs-resolution.png"), dpi=110)
    plt.close(fig)
    rows = ["| R | GL optimized (ms) | Embree, 1 thread (ms) | GL / Embree |", "|---|---|---|---|"]
    cross = None
    for g in gr:
        ratio = g["optimized_ms_per_hemicube"] / g["embree_ms_per_hemicube"]
        rows.append("| %d | %.2f | %.2f | %.2f |" % (g["resolution"],
                                                    g["optimized_ms_per_hemicube"],
                                                    g["embree_ms_per_hemicube"], ratio))
        if cross is None and ratio < 1:
            cross = g["resolution"]
    v["gl_resolution_table"] = "\n".join(rows)
    # Extrapolate in resolution: both costs as power laws through the two largest R.
    a, b = gr[-2], gr[-1]
    def slope(k):
        return math.log(b[k] / a[k]) / math.log(b["resolution"] / a["resolution"])
    sg, se = slope("optimized_ms_per_hemicube"), slope("embree_ms_per_hemicube")
    ratio_last = b["optimized_ms_per_hemicube"] / b["embree_ms_per_hemicube"]
    if cross is not None:
        v["crossover"] = ("at R = %d on the bunny, GL on llvmpipe already costs less per "
                          "hemicube than Embree on one core" % cross)
    elif se > sg:
        r_cross = b["resolution"] * ratio_last ** (1 / (se - sg))
        v["crossover"] = ("on the bunny, GL on llvmpipe would overtake Embree (one core each) "
                          "near R = %.0f per face side (extrapolated from R = %d and %d: GL "
                          "grows as R^%.2f, Embree as R^%.2f)" % (
                              r_cross, a["resolution"], b["resolution"], sg, se))
    else:
        v["crossover"] = ("GL on llvmpipe does not overtake Embree at any resolution measured "
                          "(GL grows as R^%.2f, Embree as R^%.2f)" % (sg, se))
    # Against triangles, at R = 32.
    big = gl[-1]
    v["gl_embree_ratio_bunny"] = "%.0f" % (big["optimized_ms_per_hemicube"] /
                                           big["embree_ms_per_hemicube"])

    wf = res["whole_face"]
    v["wf_fast_ms"] = "%.2f" % (wf["fast_seconds_per_frame"] * 1e3)
    v["wf_texel_ms"] = "%.2f" % (wf["texel_seconds_per_frame"] * 1e3)
    v["wf_ratio"] = "%.1fx" % (wf["texel_seconds_per_frame"] / wf["fast_seconds_per_frame"])
    v["wf_frames"] = str(wf["frames"])

    ld = res["load"]
    v["load_mb"] = "%.1f" % (ld["bytes"] / 1e6)
    v["load_parse_s"] = "%.3f" % ld["parse_seconds"]
    v["load_rate"] = "%.0f" % ld["parse_mb_per_s"]
    v["load_build_s"] = "%.3f" % ld["load_seconds"]
    v["load_bvh_s"] = "%.3f" % ld["bvh_seconds"]
    v["load_triangles"] = "{:,}".format(ld["triangles"])
    # Bundles: the output's cost against no output, in the same process (two threads).
    bundle_cost = [(t["pipeline_bundle_seconds"] - t["pipeline_noop_seconds"]) /
                   t["pipeline_noop_seconds"] for t in two]
    files_cost = [(t["pipeline_seconds"] - t["pipeline_noop_seconds"]) /
                  t["pipeline_noop_seconds"] for t in two]
    v["bundle_overhead_worst"] = "%.1f%%" % (100 * max(bundle_cost))
    v["files_overhead_worst"] = "%.1f%%" % (100 * max(files_cost))
    v["bundle_overhead_verdict"] = verdict(max(bundle_cost), 0.02, higher=False)
    rows = ["| mesh | frame | no output (s) | bundle (s) | per-frame files (s) | bundle cost | "
            "per-frame files cost |", "|---|---|---|---|---|---|---|"]
    for r, t, b, f in zip(sw, two, bundle_cost, files_cost):
        rows.append("| %s | %s | %.3f | %.3f | %.3f | %+.1f%% | %+.1f%% |" % (
            r["label"], r["frame_type"], t["pipeline_noop_seconds"],
            t["pipeline_bundle_seconds"], t["pipeline_seconds"], 100 * b, 100 * f))
    v["bundle_overhead_table"] = "\n".join(rows)
    # Run-to-run noise: the per-frame files do strictly more file system work than the bundle,
    # so a row where they cost less shows how far two runs of the same work can differ.
    gaps = [(b - f, "%s (%s)" % (r["label"], r["frame_type"])) for r, b, f in
            zip(sw, bundle_cost, files_cost)]
    gap, row = max(gaps)
    if gap <= 0:
        sys.exit("performance_report: no row has the per-frame files cheaper than the bundle: "
                 "revise the noise sentence of %s" % TEMPLATE)
    v["bundle_noise"] = "%.1f points" % (100 * gap)
    v["bundle_noise_row"] = row
    # How long the capture took (performance.py records it from now on).
    if "capture_seconds" in res:
        v["capture_time"] = ("\nThe capture in `bench/results/performance.json` took %.0f minutes "
                             "(`bench/performance.py`'s wall time%s).\n" % (
                                 res["capture_seconds"] / 60, ", --quick" if res.get("quick")
                                 else ", --full" if res.get("full") else ""))
    else:
        v["capture_time"] = ""
    b = res["bundles"]
    v["bundle_frames"] = "{:,}".format(b["bunny_frames"])
    v["bundle_files"] = "{:,}".format(b["bunny_bundle_files"])
    v["bundle_per_frame_files"] = "{:,}".format(b["bunny_per_frame_files"])
    v["bundle_mb"] = "%.1f" % (b["bunny_bundle_bytes"] / 1e6)
    v["bundle_files_verdict"] = "met" if b["bunny_bundle_files"] <= 64 else "missed"
    ratio = b["stats_per_frame_seconds"] / b["stats_bundle_seconds"]
    v["stats_bundle_s"] = "%.2f" % b["stats_bundle_seconds"]
    v["stats_per_frame_s"] = "%.2f" % b["stats_per_frame_seconds"]
    v["stats_ratio"] = "%.1fx" % ratio
    v["stats_verdict"] = verdict(ratio, 5.0)
    v["python_load_s"] = "%.2f" % b["python_load_seconds"]
    v["python_fractions_s"] = "%.2f" % b["python_fractions_seconds"]
    v["python_verdict"] = "met" if b["python_load_seconds"] < 2.0 else "missed"
    m = b["million"]
    v["million_vertices"] = "{:,}".format(m["vertices"])
    v["million_frames"] = "{:,}".format(m["frames"])
    v["million_rss"] = "%.0f MiB" % (m["peak_rss_bytes"] / 2 ** 20)
    v["million_seconds"] = "%.0f" % m["seconds"]
    v["million_chunks"] = "{:,}".format(m["chunk_files"])
    v["million_open"] = str(m["most_open_files"])
    v["million_threads"] = str(m["threads"])
    v["million_resolution"] = "%dx%d" % (m["resolution"], m["resolution"])
    v["million_verdict"] = "met" if (m["peak_rss_bytes"] < 512 * 2 ** 20 and
                                     m["most_open_files"] <= m["threads"] + 1) else "missed"

    rss = res["rss"]
    v["rss_triangles"] = "{:,}".format(rss["triangles"])
    v["rss_ply_mb"] = "%.1f" % (rss["ply_bytes"] / 1e6)
    v["rss_rows"] = "\n".join("| %s | %.0f MiB | %.2f s |" % (
        "{:,}".format(r["frames"]), r["peak_rss_bytes"] / 2 ** 20, r["seconds"])
        for r in rss["runs"])

    rows = ["| mesh | frame | maps | bytes per map (file) | RLE payload | one bit per texel | "
            "file / one bit | decode: maps/s | MB/s | Mtexels/s |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for o in res["output"]:
        rows.append("| %s | %s %d² | %s | %.0f | %.0f | %.0f | %.2f | %s | %.0f | %.0f |" % (
            o["label"], o["frame_type"], o["resolution"], "{:,}".format(o["maps"]),
            o["bytes_per_map"], o["payload_bytes_per_map"], o["one_bit_per_texel_bytes"],
            o["bytes_per_map"] / o["one_bit_per_texel_bytes"],
            "{:,.0f}".format(o["decode_maps_per_s"]), o["decode_mb_per_s"],
            o["decode_mtexels_per_s"]))
    v["output_table"] = "\n".join(rows)

    # pbrt-bake (docs/bake.md, and two targets above).
    k = res["bake"]
    bake_ratio = k["bunny_bake_seconds"] / k["bunny_pbrt_noop_seconds"]
    v["bake_vertices"] = "{:,}".format(k["bunny_vertices"])
    v["bake_without_frame"] = "{:,}".format(k["bunny_without_frame"])
    v["bake_pbrt_s"] = "%.2f" % k["bunny_pbrt_noop_seconds"]
    v["bake_s"] = "%.2f" % k["bunny_bake_seconds"]
    v["bake_ratio"] = "%.2f" % bake_ratio
    v["bake_verdict"] = "met" if bake_ratio <= 1.10 else "missed"
    g = k["grid"]
    total = g["bake_peak_rss_bytes"] + g["pbrt_peak_rss_bytes"]
    v["grid_triangles"] = "{:,}".format(g["triangles"])
    v["grid_vertices"] = "{:,}".format(g["vertices"])
    v["grid_s"] = "%.0f" % g["seconds"]
    v["grid_bake_mib"] = "%.0f MiB" % (g["bake_peak_rss_bytes"] / 2 ** 20)
    v["grid_pbrt_mib"] = "%.0f MiB" % (g["pbrt_peak_rss_bytes"] / 2 ** 20)
    v["grid_total_mib"] = "%.0f MiB" % (total / 2 ** 20)
    v["grid_verdict"] = "met" if total < 2 ** 30 else "missed"

    # Culling (section 10).
    rows = ["| mesh | frame | frames | rays | culled | in open tiles | traced | with culling | "
            "culling / traced |", "|---|---|---|---|---|---|---|---|---|"]
    removed, open_share, slowdown = [], [], []
    for c in res["culling"]:
        removed.append(c["rays_culled"] / c["rays"])
        open_share.append(c["rays_in_open_tiles"] / c["rays"])
        slowdown.append(c["culled_seconds"] / c["traced_seconds"])
        rows.append("| %s | %s | %s | %s | %.1f%% | %.1f%% | %.2f s | %.2f s | %.2fx |" % (
            c["label"], c["frame_type"], "{:,}".format(c["frames"]), "{:,}".format(c["rays"]),
            100 * removed[-1], 100 * open_share[-1], c["traced_seconds"], c["culled_seconds"],
            slowdown[-1]))
    v["culling_table"] = "\n".join(rows)
    v["culling_removed_min"] = "%.0f%%" % (100 * min(removed))
    v["culling_removed_max"] = "%.0f%%" % (100 * max(removed))
    v["culling_open_min"] = "%.0f%%" % (100 * min(open_share))
    v["culling_open_max"] = "%.0f%%" % (100 * max(open_share))
    v["culling_slowdown_min"] = "%.2fx" % min(slowdown)
    v["culling_slowdown_max"] = "%.2fx" % max(slowdown)
    if min(slowdown) < 1:
        sys.exit("performance_report: culling is now faster than tracing on some mesh; section "
                 "10 of bench/performance.md.in says it is off because it is slower: revise it")

    stale = []
    for template, name in ((TEMPLATE, "performance.md"), (BAKE_TEMPLATE, "bake.md")):
        with open(template) as f:
            text = f.read()
        for key, val in v.items():
            text = text.replace("{{" + key + "}}", val)
        if "{{" in text:
            start = text.index("{{")
            sys.exit("performance_report: unfilled placeholder %s in %s"
                     % (text[start:start + 40], template))
        out = os.path.join(DOCS, name)
        if CHECK:
            with open(out) as f:
                if f.read() != text:
                    stale.append("docs/" + name)
            continue
        with open(out, "w") as f:
            f.write(text)
    if CHECK:
        if stale:
            sys.exit("performance_report: %s out of date with %s: rerun "
                     "/usr/bin/python3 bench/performance_report.py" % (", ".join(stale), path))
        print("performance_report: docs/performance.md and docs/bake.md match %s" % path)
        return
    print("performance_report: wrote docs/performance.md, docs/bake.md%s" % (
        "" if DOCS_ONLY else " and docs/images/performance-*.png"))


if __name__ == "__main__":
    main()
