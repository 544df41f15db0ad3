#!/usr/bin/env python3
"""Precomputed radiance transfer against the ray tracer: pbrt-v2's prt-teapot rendered by
`diffuseprt` (spherical harmonics of several orders and hemicube resolutions; Haar wavelets
with several lighting coefficient counts) and by `opengl_prt`, each compared with
`directlighting` on the same environment light and matte material (the reference).

usage: bench/prt_accuracy.py [--build build] [--size 200] [--reference-spp 64] [--quick]

Writes bench/results/prt_accuracy.json, the table into docs/prt.md (between its markers) and
docs/images/prt-*.png (the side-by-side renders)."""
import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.abspath(os.path.join(ROOT, "..", "shared", "scenes"))
SCENE = os.path.join(SHARED, "pbrt-v2", "prt-teapot.pbrt")


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("prt_accuracy: %s\n%s" % (" ".join(cmd), r.stderr))
    return r


def render(pbrt, d, name, integrator_line, size, spp, out, sampler=None):
    """The teapot with its SurfaceIntegrator line swapped: a copy in the temporary directory
    (the shared scenes are read-only), its environment map named by absolute path."""
    text = open(SCENE).read().splitlines()
    text = [integrator_line if l.startswith("SurfaceIntegrator") else l for l in text]
    text = [l.replace('"textures/grace_latlong.exr"',
                      '"%s"' % os.path.join(os.path.dirname(SCENE), "textures",
                                            "grace_latlong.exr")) for l in text]
    path = os.path.join(d, name + ".pbrt")
    with open(path, "w") as f:
        f.write("\n".join(text) + "\n")
    stats = os.path.join(d, name + ".json")
    cmd = [pbrt, "--quiet", "--resolution", "%dx%d" % (size, size), "--spp", str(spp),
           "--outfile", out, "--stats", stats, path]
    if sampler:
        cmd[1:1] = ["--sampler", sampler]
    run(cmd)
    with open(stats) as f:
        return json.load(f)


def diff(tool, a, b):
    # A measurement, not a check: exit 1 (RMSE above the default --max-rmse 0) is expected.
    r = subprocess.run([tool, "diff", "--json", a, b], capture_output=True, text=True)
    if r.returncode not in (0, 1) or not r.stdout:
        sys.exit("prt_accuracy: pbrt-image diff %s %s\n%s" % (a, b, r.stderr))
    return json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--size", type=int, default=200)
    ap.add_argument("--reference-spp", type=int, default=64)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    pbrt = os.path.join(args.build, "bin", "pbrt")
    tool = os.path.join(args.build, "bin", "pbrt-image")
    size = 96 if args.quick else args.size
    ref_spp = 8 if args.quick else args.reference_spp
    images = os.path.join(ROOT, "docs", "images")
    cases = []
    for order in ([3, 5] if args.quick else [3, 4, 6, 8, 10]):
        cases.append(("sh-l%d-r16" % (order - 1), 'SurfaceIntegrator "diffuseprt" "integer lmax" %d '
                      '"integer resolution" 16' % (order - 1), "SH order %d, R 16" % order,
                      dict(basis="sh", order=order, resolution=16)))
    for res in ([8, 16] if args.quick else [8, 16, 32, 64]):
        cases.append(("sh-l9-r%d" % res, 'SurfaceIntegrator "diffuseprt" "integer lmax" 9 '
                      '"integer resolution" %d' % res, "SH order 10, R %d" % res,
                      dict(basis="sh", order=10, resolution=res)))
    for n in ([16, 256] if args.quick else [16, 64, 256, 1024, 6144]):
        cases.append(("haar-n%d-r32" % n, 'SurfaceIntegrator "diffuseprt" "string basis" "haar" '
                      '"integer resolution" 32 "integer wavelets" %d' % n,
                      "Haar, %d coefficients, R 32" % n,
                      dict(basis="haar", wavelets=n, resolution=32)))
    cases.append(("gl-l9-r16", 'SurfaceIntegrator "opengl_prt" "integer lmax" 9 '
                  '"integer resolution" 16', "opengl_prt, SH order 10, R 16",
                  dict(basis="sh", order=10, resolution=16, gl=True)))
    # One GL texel a pixel (the default draws 4x4): docs/prt.md quotes what that costs at edges.
    cases.append(("gl-l9-r16-ss1", 'SurfaceIntegrator "opengl_prt" "integer lmax" 9 '
                  '"integer resolution" 16 "integer supersample" 1',
                  "opengl_prt, SH order 10, R 16, supersample 1",
                  dict(basis="sh", order=10, resolution=16, gl=True, supersample=1)))
    results = []
    with tempfile.TemporaryDirectory() as d:
        reference = os.path.join(d, "reference.exr")
        s = render(pbrt, d, "reference", 'SurfaceIntegrator "directlighting"', size, ref_spp,
                   reference, sampler="lowdiscrepancy")
        print("reference: directlighting, %d spp, %.1f s" % (ref_spp, s["seconds"]),
              file=sys.stderr)
        if not args.quick:
            run([tool, "topng", reference, os.path.join(images, "prt-reference.png")])
        for name, line, label, params in cases:
            out = os.path.join(d, name + ".exr")
            # The reference's sampler and samples: the same pixels and rays, so that the
            # background (the environment, identical in both) cancels and what remains is the
            # transfer's error.
            s = render(pbrt, d, name, line, size, ref_spp, out, sampler="lowdiscrepancy")
            e = diff(tool, reference, out)
            row = dict(name=name, label=label, seconds=s["seconds"], rmse=e["rmse"],
                       relative_rmse=e["relative_rmse"],
                       transfer_seconds=float(s.get("prt_transfer_seconds", 0)),
                       values_per_vertex=int(s.get("prt_transfer_values_per_vertex", 0)),
                       vertices=int(s.get("prt_vertices", 0)),
                       relight_ms=float(s.get("prt_relight_frame_ms", 0)), size=size,
                       spp=ref_spp, **params)
            results.append(row)
            print("%-32s rmse %.5f (%.2f%%)  %.2f s  %d values/vertex" % (
                label, row["rmse"], 100 * row["relative_rmse"], row["seconds"],
                row["values_per_vertex"]), file=sys.stderr)
            if not args.quick and name in ("sh-l2-r16", "sh-l9-r16", "haar-n256-r32",
                                           "gl-l9-r16"):
                run([tool, "topng", out, os.path.join(images, "prt-%s.png" % name)])
    os.makedirs(os.path.join(ROOT, "bench", "results"), exist_ok=True)
    with open(os.path.join(ROOT, "bench", "results", "prt_accuracy.json"), "w") as f:
        json.dump(results, f, indent=1)
    table = ["| method | RMSE | relative RMSE | values per vertex | transfer s | whole run s |",
             "|---|---|---|---|---|---|"]
    for r in results:
        table.append("| %s | %.5f | %.2f%% | %d | %.2f | %.2f |" % (
            r["label"], r["rmse"], 100 * r["relative_rmse"], r["values_per_vertex"],
            r["transfer_seconds"], r["seconds"]))
    table.append("")
    table.append("prt-teapot at %dx%d; reference `directlighting` at %d spp; %d threads; "
                 "measured by `bench/prt_accuracy.py` on %s." % (
                     size, size, ref_spp, os.cpu_count(), datetime.date.today().isoformat()))
    print("\n".join(table))
    if not args.quick:
        doc = os.path.join(ROOT, "docs", "prt.md")
        text = open(doc).read()
        begin = text.index("\n", text.index("<!-- prt-accuracy:begin")) + 1
        end = text.index("<!-- prt-accuracy:end -->")
        with open(doc, "w") as f:
            f.write(text[:begin] + "\n".join(table) + "\n" + text[end:])
        print("wrote the table into docs/prt.md", file=sys.stderr)


if __name__ == "__main__":
    main()
