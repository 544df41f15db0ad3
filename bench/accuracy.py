#!/usr/bin/env python3
"""What accuracy costs in time: sweeps the ways of computing per-vertex visibility and writes
bench/results/accuracy.csv (one row per method, resolution and scene).

    bench/accuracy.py [--quick] [--out DIR] [--methods A,B]

Methods (each the same per-vertex visibility, through the real `pbrt` and `pbrt-vismap`):
  embree-hemicube          ray-traced hemicube, Embree robust mode, R = 8 .. 256 per face side
  embree-hemicube-fast     the same with Embree's robust mode off
  gl-egl-hemicube          OpenGL hemicube on EGL, the whole-face path (fast integrator)
  gl-osmesa-hemicube       the same on OSMesa
  gl-egl-hemicube-texel    OpenGL on EGL through the per-texel pipeline and the film
  embree-hemisphere-grid   hemisphere_camera, one ray at each pixel centre, 64 .. 65,536 rays
  embree-hemisphere-jitter hemisphere_camera with one random ray in each pixel (stratified)
  exact                    exact_visibility: beam-traced hemicubes, the exact fractions (their
                           only error is rounding; R sets the size of the coverage map only)
Scenes: analytic occluders with closed forms (tests/support/references.h), at several distances and
tilts, some straddling the horizon; and real meshes from ../shared/scenes (the bunny; the
killeroo at Loop levels 0 to 3), against the exact method (exact_visibility).
Each point: |error| of the cosine-weighted and the unweighted visible fraction (mean over the
vertices of the point), and the time per vertex: (run time - time of the same run with one
frame) / (frames - 1), so loading, the BVH build and GL start-up are not counted.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PBRT = os.path.join(ROOT, "build", "bin", "pbrt")
VISMAP = os.path.join(ROOT, "build", "bin", "pbrt-vismap")
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "scenes")

GOLDEN = math.pi * (3 - math.sqrt(5))


def quad(a, b, c, d):
    pts = " ".join("%.9g" % v for p in (a, b, c, d) for v in p)
    return 'Shape "trianglemesh" "integer indices" [0 1 2 0 2 3] "point P" [%s]\n' % pts


def analytic_scenes():
    """(name, world text, eye offset along +z, cosine-weighted, unweighted) in the vertex's
    frame: the vertex at the origin, the normal +z."""
    scenes = []
    for r, h in [(1, 0.5), (1, 1), (1, 2)]:
        l = math.hypot(r, h)
        world = "AttributeBegin Translate 0 0 %g Shape \"disk\" \"float radius\" %g AttributeEnd\n" % (h, r)
        scenes.append(("disk r/h=%g" % (r / h), world, 0.0, (h / l) ** 2, h / l))
    for r, d, tilt in [(0.5, 1, 0), (0.5, 2, 0), (0.5, 1.5, 40)]:
        t = math.radians(tilt)
        c = (d * math.sin(t), 0, d * math.cos(t))
        q = r / d
        world = "AttributeBegin Translate %.17g %.17g %.17g Shape \"sphere\" \"float radius\" %.17g AttributeEnd\n" % (c + (r,))
        # A sphere wholly above the horizon blocks (r/d)^2 cos(tilt) of the cosine weight.
        scenes.append(("sphere r/d=%g tilt %d" % (q, tilt), world, 0.0, 1 - q * q * math.cos(t),
                       math.sqrt(1 - q * q)))
    L = 4096.0
    for dist, height in [(1, 0.5), (1, 1.5)]:
        # A wall x = d from z = -h to h: it straddles the horizon.
        world = quad((dist, -L, -height), (dist, L, -height), (dist, L, height), (dist, -L, height))
        cb = dist / math.hypot(dist, height)
        beta = math.atan2(height, dist)
        scenes.append(("low wall h/d=%g" % (height / dist), world, 0.0, (1 + cb) / 2, 1 - beta / math.pi))
    eps = 1.0 / 1024
    for deg in (60, 120):
        b = math.radians(deg)
        s, c = math.sin(b / 2), math.cos(b / 2)
        w1, w2 = (s, 0, c), (-s, 0, c)
        a, e = (0, -L, 0), (0, L, 0)
        add = lambda p, v, k: tuple(p[i] + k * v[i] for i in range(3))
        world = quad(a, e, add(e, w1, L), add(a, w1, L)) + quad(e, a, add(a, w2, L), add(e, w2, L))
        scenes.append(("v-groove %d" % deg, world, eps, math.sin(b / 2), b / math.pi))
    return scenes


def placements(n, eye_offset, hemisphere):
    """n frames at the origin (+ offset along +z), rotated about the normal by the golden angle
    so that texel alignment is averaged; the true fractions do not change."""
    pos, views, ups = [], [], []
    for k in range(n):
        a = k * GOLDEN
        tangent = (math.cos(a), math.sin(a), 0.0)
        pos += [0.0, 0.0, eye_offset]
        if hemisphere:   # the hemisphere camera looks around its +y (up)
            views += list(tangent)
            ups += [0.0, 0.0, 1.0]
        else:
            views += [0.0, 0.0, 1.0]
            ups += list(tangent)
    f = lambda v: " ".join("%.17g" % x for x in v)
    return ('Renderer "sequence_renderer" "point positions" [%s]\n  "vector views" [%s]\n'
            '  "vector ups" [%s]\n' % (f(pos), f(views), f(ups)))


def method_header(method, size):
    """The plugin lines of a method at a size (R per face side, or N rays)."""
    if method.startswith("embree-hemisphere"):
        h = max(2, int(round(math.sqrt(size / 2))))
        sampler = ('Sampler "stratified" "integer xsamples" 1 "integer ysamples" 1 "bool jitter" "false"'
                   if method.endswith("grid") else 'Sampler "random" "integer pixelsamples" 1')
        return ('Film "vismap" "string filename" "m.vismap" "integer xresolution" %d "integer yresolution" %d\n'
                '%s\nCamera "hemisphere_camera"\nSurfaceIntegrator "visibility"\n'
                'Accelerator "embree"\n' % (2 * h, h, sampler)), 2 * h * h
    R = size
    if method == "exact":
        return ('Film "film_noop"\nSampler "hemicube_sampler" "integer xresolution" 1 "integer yresolution" 1\n'
                'Camera "hemicube_camera"\n'
                'SurfaceIntegrator "exact_visibility" "string filename" "m.vismap"\n'
                '  "integer xresolution" %d "integer yresolution" %d\n' % (R, R)), R
    film = 'Film "hemicube_vismap" "string filename" "m.vismap" "integer xresolution" %d "integer yresolution" %d\n' % (R, R)
    if method in ("embree-hemicube", "embree-hemicube-fast"):
        robust = "true" if method == "embree-hemicube" else "false"
        return (film + 'Sampler "hemicube_sampler"\nCamera "hemicube_camera"\n'
                'SurfaceIntegrator "visibility"\nAccelerator "embree" "bool robust" "%s"\n' % robust), R
    if method == "gl-egl-hemicube-texel":
        return (film + 'Sampler "hemicube_sampler"\nCamera "hemicube_camera"\n'
                'SurfaceIntegrator "opengl_hemicube_visibility" "string glbackend" "egl"\n'), R
    backend = "egl" if "egl" in method else "osmesa"
    return ('Film "film_noop"\nSampler "hemicube_sampler" "integer xresolution" 1 "integer yresolution" 1\n'
            'Camera "hemicube_camera"\n'
            'SurfaceIntegrator "opengl_hemicube_visibility_fast" "string glbackend" "%s"\n'
            '  "string filename" "m.vismap" "integer xresolution" %d "integer yresolution" %d\n' % (backend, R, R)), R


def run_pbrt(scene_path, cwd, frames=None):
    args = [PBRT, "--quiet", "--stats", "stats.json"]
    if frames is not None:
        args += ["--frames", frames]
    r = subprocess.run(args + [scene_path], cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("pbrt failed on %s:\n%s" % (scene_path, r.stderr[-2000:]))
    with open(os.path.join(cwd, "stats.json")) as f:
        return json.load(f)


def fractions(directory):
    files = sorted(os.path.join(directory, f) for f in os.listdir(directory) if f.endswith(".vismap"))
    r = subprocess.run([VISMAP, "stats", "--json"] + files, capture_output=True, text=True, check=True)
    out = {}
    for line in r.stdout.splitlines():
        d = json.loads(line)
        if d.get("exact_visible_fraction") is not None:  # exact_visibility's coverage maps
            out[d["frame_index"]] = (d["exact_cosine_weighted_visible_fraction"],
                                     d["exact_visible_fraction"])
        else:
            out[d["frame_index"]] = (d["cosine_weighted_visible_fraction"], d["visible_fraction"])
    return out


def measure(header, world, frames_text, tmp, count):
    """Time per frame and per-frame fractions of one method on one scene."""
    directory = tempfile.mkdtemp(dir=tmp)
    scene = os.path.join(directory, "scene.pbrt")
    with open(scene, "w") as f:
        f.write(header + frames_text + "WorldBegin\n" + world + "WorldEnd\n")
    # Best of two runs of each, to keep the machine's noise out of small timings. The baseline
    # renders one frame, so that it too builds the BVH (or starts GL and uploads the scene):
    # what remains is the cost of the other frames.
    one = min(run_pbrt(scene, directory, "0:1")["seconds"] for _ in range(2))
    full = min(run_pbrt(scene, directory)["seconds"] for _ in range(2))
    per_frame = max(0.0, full - one) / (count - 1)
    return per_frame, fractions(directory)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer sizes and frames (a smoke run)")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--methods", default="",
                    help="comma-separated methods to (re)measure; their rows replace those in "
                         "the existing accuracy.csv, the other rows are kept")
    args = ap.parse_args()
    only = [m for m in args.methods.split(",") if m]
    os.makedirs(args.out, exist_ok=True)
    resolutions = [8, 16, 32, 64] if args.quick else [8, 16, 32, 64, 128, 256]
    rays = [64, 1024, 16384] if args.quick else [64, 256, 1024, 4096, 16384, 65536]
    frames = 16 if args.quick else 128
    methods = [("embree-hemicube", resolutions), ("embree-hemicube-fast", resolutions),
               ("gl-egl-hemicube", resolutions), ("gl-osmesa-hemicube", resolutions),
               ("gl-egl-hemicube-texel", resolutions),
               ("embree-hemisphere-grid", rays), ("embree-hemisphere-jitter", rays),
               ("exact", [8, 32, 128] if not args.quick else [8, 32])]
    if only:
        unknown = [m for m in only if m not in dict(methods)]
        if unknown:
            sys.exit("accuracy.py: unknown method(s) %s" % ", ".join(unknown))
        methods = [(m, sizes) for m, sizes in methods if m in only]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, world, offset, cos_ref, solid_ref in analytic_scenes():
            for method, sizes in methods:
                hemisphere = method.startswith("embree-hemisphere")
                text = placements(frames, offset, hemisphere)
                for size in sizes:
                    header, actual = method_header(method, size)
                    t, fr = measure(header, world, text, tmp, frames)
                    ecos = sum(abs(c - cos_ref) for c, _ in fr.values()) / len(fr)
                    esol = sum(abs(s - solid_ref) for _, s in fr.values()) / len(fr)
                    rows.append(dict(scene=name, kind="analytic", triangles="", method=method,
                                     size=actual, seconds_per_vertex=t, cosine_error=ecos,
                                     solid_error=esol))
                    print("%-22s %-26s %6d  %.3e s/vertex  cos err %.2e  solid err %.2e" %
                          (name, method, actual, t, ecos, esol), flush=True)
        for name, world, tris in real_meshes():
            # Vertex frames of the mesh itself; the reference is the exact method (its
            # fractions do not depend on the map's resolution).
            vertices = 8 if args.quick else 48
            ref_header, _ = method_header("exact", 32)
            reference = mesh_fractions(ref_header, world, tmp, vertices)
            for method, sizes in methods:
                if method.startswith("embree-hemisphere"):
                    continue  # the hemisphere camera's pole convention differs per vertex frame
                for size in sizes:
                    header, actual = method_header(method, size)
                    t, fr = mesh_measure(header, world, tmp, vertices)
                    common = [k for k in fr if k in reference]
                    ecos = sum(abs(fr[k][0] - reference[k][0]) for k in common) / len(common)
                    esol = sum(abs(fr[k][1] - reference[k][1]) for k in common) / len(common)
                    rows.append(dict(scene=name, kind="mesh", triangles=tris, method=method,
                                     size=actual, seconds_per_vertex=t, cosine_error=ecos,
                                     solid_error=esol))
                    print("%-22s %-26s %6d  %.3e s/vertex  cos err %.2e  solid err %.2e" %
                          (name, method, actual, t, ecos, esol), flush=True)
    path = os.path.join(args.out, "accuracy.csv")
    if only and os.path.exists(path):
        with open(path) as f:
            kept = [r for r in csv.DictReader(f) if r["method"] not in only]
        rows = kept + rows
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print("wrote", path)


def real_meshes():
    meshes = []
    bunny = os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt")
    if os.path.exists(bunny):
        meshes.append(("bunny", 'Include "%s"\n' % bunny, None))
    killeroo = os.path.join(SHARED, "pbrt-v2", "geometry", "killeroo.pbrt")
    if os.path.exists(killeroo):
        with open(killeroo) as f:
            text = f.read()
        for level in range(4):
            world = text.replace('"integer nlevels" [1 ]', '"integer nlevels" [%d ]' % level)
            meshes.append(("killeroo L%d" % level, world, None))
    return [(name, world, tris if tris else triangle_count(world)) for name, world, tris in meshes]


def triangle_count(world):
    with tempfile.TemporaryDirectory() as tmp:
        scene = os.path.join(tmp, "count.pbrt")
        with open(scene, "w") as f:
            f.write("WorldBegin\n" + world + "WorldEnd\n")
        r = subprocess.run([PBRT, "--check", scene], capture_output=True, text=True, check=True)
        import re
        return int(re.search(r"(\d+) triangles", r.stdout).group(1))


def mesh_scene(header, world, frames):
    return (header + 'Renderer "sequence_renderer" "integer meshshape" 0 "integer frames" [0 %d]\n'
            % frames + "WorldBegin\n" + world + "WorldEnd\n")


def mesh_fractions(header, world, tmp, frames):
    directory = tempfile.mkdtemp(dir=tmp)
    scene = os.path.join(directory, "scene.pbrt")
    with open(scene, "w") as f:
        f.write(mesh_scene(header, world, frames))
    run_pbrt(scene, directory)
    return fractions(directory)


def mesh_measure(header, world, tmp, frames):
    directory = tempfile.mkdtemp(dir=tmp)
    scene = os.path.join(directory, "scene.pbrt")
    with open(scene, "w") as f:
        f.write(mesh_scene(header, world, frames))
    one = min(run_pbrt(scene, directory, "0:1")["seconds"] for _ in range(2))
    full = min(run_pbrt(scene, directory)["seconds"] for _ in range(2))
    stats_frames = len([n for n in os.listdir(directory) if n.endswith(".vismap")])
    return max(0.0, full - one) / max(1, stats_frames - 1), fractions(directory)


if __name__ == "__main__":
    sys.exit(main())
