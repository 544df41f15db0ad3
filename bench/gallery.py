#!/usr/bin/env python3
"""Renders the real pbrt scenes of ../shared/scenes with the shading plugins and writes
docs/gallery.md and docs/images/gallery-*.png, with the time and rays of each render.

usage: bench/gallery.py [--build build] [--size 400] [--max-spp 64] [--threads N]

Each scene renders at --size pixels on its longer side (the scene's aspect kept) with its own
samples per pixel, capped at --max-spp. Times are wall-clock seconds of the whole pbrt run
(parse, load, BVH, render, write) as --stats reports them; run it on a quiet machine."""
import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.abspath(os.path.join(ROOT, "..", "shared", "scenes"))

# name, scene, caption
SCENES = [
    ("killeroo-v2", "pbrt-v2/killeroo-simple.pbrt",
     "pbrt-v2 killeroo-simple: spherical area light, matte floor and wall, two plastic "
     "killeroos (loopsubdiv, 1 level); `directlighting`, `lowdiscrepancy`."),
    ("killeroo-v3", "pbrt-v3/killeroo-simple.pbrt",
     "pbrt-v3 killeroo-simple: the same scene through `Integrator \"path\"` and `halton`: the "
     "floor lights the killeroos' undersides."),
    ("killeroo-v4", "pbrt-v4/killeroos/killeroo-simple.pbrt",
     "pbrt-v4 killeroo-simple: v4 syntax (`diffuse`, `coateddiffuse` approximated by plastic, "
     "`rgb` film, `levels`); no integrator named, so `path`, pbrt-v4's default."),
    ("prt-teapot", "pbrt-v2/prt-teapot.pbrt",
     "pbrt-v2 prt-teapot: `diffuseprt` (order 11 spherical harmonics, per-vertex transfer "
     "from 14x14 hemicubes) relit by grace_latlong.exr; see prt.md for it against "
     "`directlighting`."),
    ("bunny", "pbrt-v2/bunny.pbrt",
     "pbrt-v2 bunny: a point light at the camera and a disk area light; its `measured` "
     "material has no .brdf file here, so it is matte (warning)."),
    ("anim-moving-reflection", "pbrt-v2/anim-moving-reflection.pbrt",
     "pbrt-v2 anim-moving-reflection: plastic sphere textured with lines.exr, a mirror "
     "triangle, the grace environment; `ActiveTransform` is parsed, motion blur is not "
     "simulated (warning): the sphere is at its start transform."),
]


def scene_text(scene_path):
    return "\n".join(line.split("#", 1)[0] for line in open(scene_path))


def film_size(scene_path):
    text = scene_text(scene_path)
    def value(name, default):
        m = re.search(r'"integer %s"\s*\[?\s*(\d+)' % name, text)
        return int(m.group(1)) if m else default
    return value("xresolution", 640), value("yresolution", 480)


def samples(scene_path):
    text = scene_text(scene_path)
    m = re.search(r'"integer pixelsamples"\s*\[?\s*(\d+)', text)
    if m:
        return int(m.group(1))
    xs = re.search(r'"integer xsamples"\s*\[?\s*(\d+)', text)
    ys = re.search(r'"integer ysamples"\s*\[?\s*(\d+)', text)
    return (int(xs.group(1)) if xs else 2) * (int(ys.group(1)) if ys else 2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--size", type=int, default=400)
    ap.add_argument("--max-spp", type=int, default=64)
    ap.add_argument("--threads", type=int, default=0)
    args = ap.parse_args()
    pbrt = os.path.join(args.build, "bin", "pbrt")
    images = os.path.join(ROOT, "docs", "images")
    os.makedirs(images, exist_ok=True)
    rows = []
    for name, rel, caption in SCENES:
        path = os.path.join(SHARED, rel)
        w, h = film_size(path)
        scale = args.size / max(w, h)
        w, h = max(1, round(w * scale)), max(1, round(h * scale))
        spp = min(samples(path), args.max_spp)
        out = os.path.join(images, "gallery-%s.png" % name)
        stats = os.path.join(args.build, "gallery-%s.json" % name)
        cmd = [pbrt, "--quiet", "--resolution", "%dx%d" % (w, h), "--spp", str(spp),
               "--outfile", out, "--stats", stats]
        if args.threads:
            cmd += ["--threads", str(args.threads)]
        cmd.append(path)
        print(" ".join(cmd), file=sys.stderr)
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("gallery: %s failed:\n%s" % (rel, r.stderr))
        s = json.load(open(stats))
        warnings = [re.sub(r"^.*?warning: ", "", l) for l in r.stderr.splitlines()
                    if "warning:" in l]
        integrator = s["plugins_loaded"][3] if len(s["plugins_loaded"]) > 3 else "?"
        rows.append(dict(name=name, rel=rel, caption=caption, w=w, h=h, spp=spp,
                         seconds=s["seconds"], rays=s["rays_traced"], integrator=integrator,
                         sampler=s["plugins_loaded"][1], warnings=warnings,
                         shading=s["stage_seconds"]["visibility"]))
    write_markdown(rows, args)


def write_markdown(rows, args):
    cpu = platform.processor() or platform.machine()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    threads = args.threads or os.cpu_count()
    lines = [
        "# Gallery: the real pbrt scenes through the shading plugins",
        "",
        "The scenes of `../shared/scenes` (pbrt-v2, v3 and v4 distributions), unchanged, rendered "
        "by `bench/gallery.py` (`pbrt --resolution WxH --spp N --outfile ... scene.pbrt`): %d "
        "pixels on the longer side, each scene's own samples per pixel capped at %d. Times are "
        "the whole run (parse, geometry, BVH, render, PNG) on %s with %d threads, %s." %
        (args.size, args.max_spp, cpu, threads, datetime.date.today().isoformat()),
        "",
        "| scene | integrator | sampler | pixels | spp | seconds | rays | Mrays/s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append("| %s | `%s` | `%s` | %dx%d | %d | %.2f | %s | %.1f |" % (
            r["rel"], r["integrator"], r["sampler"], r["w"], r["h"], r["spp"], r["seconds"],
            "{:,}".format(r["rays"]), r["rays"] / max(r["seconds"], 1e-9) / 1e6))
    lines.append("")
    for r in rows:
        lines += ["## %s" % r["rel"], "", r["caption"], "",
                  "![%s](images/gallery-%s.png)" % (r["name"], r["name"]), ""]
        if r["warnings"]:
            lines.append("What pbrt said it does not simulate here:")
            lines.append("")
            for w in r["warnings"]:
                lines.append("- " + w.replace("|", "\\|"))
            lines.append("")
    lines += [
        "Regenerate with `bench/gallery.py` after a build (`scripts/build.sh`); it overwrites "
        "this file and the images.",
        "",
    ]
    with open(os.path.join(ROOT, "docs", "gallery.md"), "w") as f:
        f.write("\n".join(lines))
    print("wrote docs/gallery.md", file=sys.stderr)


if __name__ == "__main__":
    main()
