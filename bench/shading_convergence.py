#!/usr/bin/env python3
"""What image accuracy costs in time, for the shading plugins: error of a render against a
high-sample reference, as samples per pixel (and so time) grow, for the independent sampler
(`random`) and the low-discrepancy one (`lowdiscrepancy`), on real scenes.

usage: bench/shading_convergence.py [--build build] [--size 128] [--quick]

Writes bench/results/shading_convergence.json, docs/images/shading-convergence.png (plotted by
/usr/bin/python3 with Debian's matplotlib, if present) and prints a Markdown table. The error
is pbrt-image diff --clamp 1 (values clamped to [0, 1], what a PNG shows) against the
reference, which is rendered with the low-discrepancy sampler at a high count and another
seed (so that it shares no samples with the renders it judges)."""
import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.abspath(os.path.join(ROOT, "..", "shared", "scenes"))

# name, scene, sample counts swept, reference count, crop window, integrator (None: the
# scene's; prt-teapot names diffuseprt, and this compares direct lighting). The killeroo's light is a
# sphere of radius 3 and radiance 2000 seen directly: its few pixels would be all the error
# (0 or 2000 per sample, whatever the sampler), so the crop leaves it out.
CASES = [
    ("killeroo-v3 (path)", "pbrt-v3/killeroo-simple.pbrt", [1, 4, 16, 64], 1024,
     [0.3, 1, 0.25, 1], None),
    ("prt-teapot (directlighting, environment map)", "pbrt-v2/prt-teapot.pbrt", [1, 2, 4, 8],
     64, None, "directlighting"),
    ("bunny (directlighting, area + point light)", "pbrt-v2/bunny.pbrt", [1, 4, 16, 64], 1024,
     None, None),
]


def render(pbrt, scene, size, sampler, spp, out, directory, crop, integrator, seed=None):
    stats = os.path.join(directory, "stats.json")
    cmd = [pbrt, "--quiet", "--resolution", "%dx%d" % (size, size), "--spp", str(spp),
           "--sampler", sampler, "--outfile", out, "--stats", stats, scene]
    if seed is not None:
        cmd[1:1] = ["--seed", str(seed)]
    if crop:
        cmd[1:1] = ["--cropwindow"] + [str(c) for c in crop]
    if integrator:
        cmd[1:1] = ["--integrator", integrator]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("shading_convergence: %s\n%s" % (" ".join(cmd), r.stderr))
    with open(stats) as f:
        return json.load(f)["seconds"]


def diff(tool, reference, image):
    # A measurement, not a check: exit 1 (RMSE above the default --max-rmse 0) is expected.
    r = subprocess.run([tool, "diff", "--json", "--clamp", "1", reference, image],
                       capture_output=True, text=True)
    if r.returncode not in (0, 1) or not r.stdout:
        sys.exit("shading_convergence: pbrt-image diff failed\n" + r.stderr)
    return json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--quick", action="store_true", help="64x64 and a 4x smaller reference")
    args = ap.parse_args()
    pbrt = os.path.join(args.build, "bin", "pbrt")
    tool = os.path.join(args.build, "bin", "pbrt-image")
    size = 64 if args.quick else args.size
    results = []
    with tempfile.TemporaryDirectory() as d:
        for name, rel, counts, reference_spp, crop, integrator in CASES:
            scene = os.path.join(SHARED, rel)
            if args.quick:
                reference_spp //= 4
            reference = os.path.join(d, "reference.exr")
            # Another seed: the reference shares no samples with the renders it judges.
            ref_seconds = render(pbrt, scene, size, "lowdiscrepancy", reference_spp, reference,
                                 d, crop, integrator, seed=7919)
            print("%s: reference %d spp in %.1f s" % (name, reference_spp, ref_seconds),
                  file=sys.stderr)
            for sampler in ["random", "lowdiscrepancy"]:
                for spp in counts:
                    image = os.path.join(d, "image.exr")
                    seconds = render(pbrt, scene, size, sampler, spp, image, d, crop, integrator)
                    e = diff(tool, reference, image)
                    results.append(dict(case=name, scene=rel, sampler=sampler, spp=spp,
                                        seconds=seconds, rmse=e["rmse"],
                                        relative_rmse=e["relative_rmse"],
                                        reference_spp=reference_spp, size=size))
                    print("  %-15s %5d spp  %7.2f s  rmse %.5f" % (sampler, spp, seconds,
                                                                   e["rmse"]), file=sys.stderr)
    os.makedirs(os.path.join(ROOT, "bench", "results"), exist_ok=True)
    path = os.path.join(ROOT, "bench", "results", "shading_convergence.json")
    with open(path, "w") as f:
        json.dump(results, f, indent=1)
    print("wrote %s" % path, file=sys.stderr)
    table = ["| scene | sampler | spp | seconds | RMSE | relative RMSE |",
             "|---|---|---|---|---|---|"]
    for r in results:
        table.append("| %s | `%s` | %d | %.2f | %.5f | %.2f%% |" % (
            r["case"], r["sampler"], r["spp"], r["seconds"], r["rmse"],
            100 * r["relative_rmse"]))
    table.append("")
    table.append("%dx%d pixels, %d threads; seconds are whole runs (parse, BVH, render, write), "
                 "measured by `bench/shading_convergence.py` on %s." % (
                     size, size, os.cpu_count(), datetime.date.today().isoformat()))
    print("\n".join(table))
    if not args.quick:
        doc = os.path.join(ROOT, "docs", "shading.md")
        text = open(doc).read()
        begin = text.index("<!-- convergence:begin")
        begin = text.index("\n", begin) + 1
        end = text.index("<!-- convergence:end -->")
        with open(doc, "w") as f:
            f.write(text[:begin] + "\n".join(table) + "\n" + text[end:])
        print("wrote the table into docs/shading.md", file=sys.stderr)
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "bench", "shading_plot.py"), path,
                    os.path.join(ROOT, "docs", "images", "shading-convergence.png")])


if __name__ == "__main__":
    main()
