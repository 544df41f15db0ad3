#!/usr/bin/env python3
"""Measures the figures of docs/hardware.md (the OpenGL hemicube path) into
bench/results/hardware.json.

    python3 bench/hardware.py [--build DIR] [--runs N]   (about 3 minutes on 2 cores; any python3)

Uses the built build/bin/pbrt and build/bin/pbrt-vismap (nothing is rebuilt) and the shared
scenes that scenes/*-vertices.pbrt include. What it runs:

- the cross-check of tests/cli/test_hardware.py (`CrossCheck`: each per-vertex scene on GL and on
  Embree at 32x32 per face, `pbrt-vismap diff` of the two), whose `[ cross-check ]` lines it
  parses, and the seed scene at its own 512x512 the same way (texels differing per frame);
- the near-plane bias: an inside cube corner and a 90-degree V-groove (walls of size 4, the
  vertex 2^-10 from the corner or crease, as in tests/integration/vismap_references_test.cpp),
  64x64 per face, on Embree and on GL with `float near` 0, 2^-12, 2^-9, 2^-6 and 2^-3, against
  the closed forms;
- the speed table: `pbrt --quiet [--frames 0:500]` on the vertex scenes of scenes/ with
  `SurfaceIntegrator "opengl_hemicube_visibility" "bool cull" "true"/"false"`, N runs each
  (default 3), wall time, `gl_triangles_drawn` per face, and culled against unculled maps byte
  for byte;
- the fast integrator on the bunny (frames 0-639, local and `_fast_global`, culled and not, and a
  one-frame run for the start-up), and Embree over every vertex of the bunny and the killeroo
  (scenes/bunny-vertices.pbrt, killeroo-vertices.pbrt; docs/vismaps.md quotes these).

The timings are of this machine as it is (other work on the same cores shows up in them).
bench/report.py writes docs/hardware.md (and docs/vismaps.md's timing) from the file: after a
capture, run `python3 bench/report.py --docs-only` and commit both.
"""
import argparse
import filecmp
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

from results_json import dumps

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "scenes")
RESULTS = os.path.join(ROOT, "bench", "results")
BUNNY = os.path.join(ROOT, "..", "shared", "scenes", "pbrt-v2", "geometry", "bunny.pbrt")

SUMMARY = re.compile(
    r"(?P<frames>\d+) frame\(s\): (?P<differing>\d+) of (?P<texels>\d+) texels differ "
    r"\((?P<percent>[\d.]+)%\), (?P<off_silhouette>\d+) of them off any silhouette; visible "
    r"fraction differs by at most (?P<max_visible>\S+) \(mean (?P<mean_visible>\S+)\), "
    r"cosine-weighted by at most (?P<max_cosine>\S+) \(mean (?P<mean_cosine>\S+)\)")


def number(text):
    return int(text) if re.fullmatch(r"\d+", text) else float(text)


class Tools:
    def __init__(self, build):
        self.pbrt = os.path.join(build, "bin", "pbrt")
        self.vismap = os.path.join(build, "bin", "pbrt-vismap")
        for tool in (self.pbrt, self.vismap):
            if not os.access(tool, os.X_OK):
                sys.exit("hardware: %s is not built" % tool)

    def render(self, scene, cwd, frames=None):
        """Runs pbrt on scene in cwd; returns (wall seconds, the --stats object)."""
        args = [self.pbrt, "--quiet", "--stats", "stats.json"]
        if frames:
            args += ["--frames", frames]
        start = time.perf_counter()
        r = subprocess.run(args + [scene], cwd=cwd, capture_output=True, text=True, timeout=900)
        seconds = time.perf_counter() - start
        if r.returncode != 0:
            sys.exit("hardware: pbrt %s failed:\n%s" % (scene, r.stderr[-3000:]))
        with open(os.path.join(cwd, "stats.json")) as f:
            stats = json.load(f)
        os.remove(os.path.join(cwd, "stats.json"))
        return seconds, stats

    def diff(self, a, b):
        r = subprocess.run([self.vismap, "diff", "--max-texels", "1000000000",
                            "--max-fraction-diff", "1", a, b], capture_output=True, text=True,
                           timeout=900)
        if r.returncode != 0:
            sys.exit("hardware: pbrt-vismap diff failed:\n" + (r.stdout + r.stderr)[-3000:])
        return r.stdout

    def fractions(self, directory):
        """(cosine-weighted, unweighted) visible fraction of the one vismap in directory."""
        files = [f for f in os.listdir(directory) if f.endswith(".vismap")]
        if len(files) != 1:
            sys.exit("hardware: expected one vismap in %s, found %d" % (directory, len(files)))
        r = subprocess.run([self.vismap, "stats", "--json", files[0]], cwd=directory,
                           capture_output=True, text=True, timeout=60)
        if r.returncode != 0:
            sys.exit("hardware: pbrt-vismap stats failed:\n" + r.stderr)
        s = json.loads(r.stdout.splitlines()[0])
        return s["cosine_weighted_visible_fraction"], s["visible_fraction"]


class Variant:
    """A copy of scenes/<scene> beside the original (so that its Includes resolve) with the
    SurfaceIntegrator (and for ray tracing the Accelerator) replaced; removed on exit."""

    def __init__(self, scene, integrator, accelerator=None):
        with open(os.path.join(SCENES, scene)) as f:
            text = f.read()
        text = re.sub(r'SurfaceIntegrator "[a-z_]+"', lambda m: integrator, text)
        if accelerator:
            text = re.sub(r'Accelerator "[a-z]+"', 'Accelerator "%s"' % accelerator, text)
        self.path = os.path.join(SCENES, ".bench-%d-%s" % (os.getpid(), scene))
        with open(self.path, "w") as f:
            f.write(text)

    def __enter__(self):
        return self.path

    def __exit__(self, *exc):
        os.remove(self.path)


def same_files(a, b):
    names = sorted(f for f in os.listdir(a) if f != "stats.json")
    if names != sorted(f for f in os.listdir(b) if f != "stats.json"):
        return False
    return all(filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False)
               for n in names)


def cross_check(build):
    """The [ cross-check ] lines of tests/cli/test_hardware.py's CrossCheck."""
    env = dict(os.environ, PBRT=os.path.join(build, "bin", "pbrt"),
               PBRT_VISMAP=os.path.join(build, "bin", "pbrt-vismap"), PBRT_SOURCE_DIR=ROOT)
    r = subprocess.run([sys.executable, os.path.join(ROOT, "tests", "cli", "test_hardware.py"),
                        "CrossCheck"], capture_output=True, text=True, env=env, timeout=1800)
    if r.returncode != 0:
        sys.exit("hardware: tests/cli/test_hardware.py CrossCheck failed:\n" + r.stderr[-4000:])
    rows, renderer = [], None
    for line in r.stdout.splitlines():
        m = re.match(r"^\[ cross-check \] (\S+): (.*)$", line)
        if m:
            s = SUMMARY.match(m.group(2))
            if not s:
                sys.exit("hardware: cannot read the cross-check line " + line)
            rows.append(dict({"scene": m.group(1), "line": line},
                             **{k: number(v) for k, v in s.groupdict().items()}))
        m = re.match(r"^\S+: GL renderer (.*)$", line)
        if m:
            renderer = m.group(1)
    if len(rows) != 4:
        sys.exit("hardware: expected 4 cross-check lines:\n" + r.stdout)
    return rows, renderer


def seed_at_512(tools):
    """The seed scene at its own 512x512, GL against Embree: texels differing per frame."""
    with tempfile.TemporaryDirectory() as tmp:
        for name, integrator, accel in (("gl", 'SurfaceIntegrator "opengl_hemicube_visibility"',
                                         None),
                                        ("rt", 'SurfaceIntegrator "visibility"', "embree")):
            os.mkdir(os.path.join(tmp, name))
            with Variant("hemicube.pbrt", integrator, accel) as scene:
                tools.render(scene, os.path.join(tmp, name))
        out = tools.diff(os.path.join(tmp, "gl"), os.path.join(tmp, "rt"))
    per_frame = [int(m.group(1)) for m in re.finditer(r": (\d+) texels differ, ", out)]
    s = SUMMARY.search(out)
    return {"resolution": 512, "frames": int(s.group("frames")),
            "texels": int(s.group("texels")), "differing_per_frame": per_frame}


def near_plane(tools):
    """Cosine-weighted and unweighted visible fraction minus the closed form, 64x64 per face,
    walls of size 4, the vertex 2^-10 from the corner or crease."""
    L, eps = 4.0, 2.0 ** -10

    def quad(a, b, c, d):
        return ('Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point P" [ %s ]\n'
                % " ".join(repr(float(x)) for p in (a, b, c, d) for x in p))

    def add(a, b, k=1.0):
        return tuple(x + k * y for x, y in zip(a, b))

    o, x, y, z = (0, 0, 0), (L, 0, 0), (0, L, 0), (0, 0, L)
    s = math.sin(math.pi / 4)
    w1, w2, a, e = (s, 0, s), (-s, 0, s), (0, -L, 0), (0, L, 0)
    cases = {
        "corner": (quad(o, y, add(y, z), z) + quad(o, z, add(z, x), x) + quad(o, x, add(x, y), y),
                   (eps, eps, eps), (1, 1, 1), (0, 0, 1), (math.sqrt(3) / 4, 0.25)),
        "groove90": (quad(a, e, add(e, w1, L), add(a, w1, L)) +
                     quad(e, a, add(a, w2, L), add(e, w2, L)),
                     (0, 0, eps), (0, 0, 1), (0, 1, 0), (s, 0.5)),
    }
    nears = [("embree", None), ("0", 0.0), ("2^-12", 2.0 ** -12), ("2^-9", 2.0 ** -9),
             ("2^-6", 2.0 ** -6), ("2^-3", 2.0 ** -3)]
    result = {}
    with tempfile.TemporaryDirectory() as tmp:
        for case, (world, p, v, u, want) in cases.items():
            result[case] = {"closed_form": list(want), "bias": {}}
            for label, near in nears:
                integrator = ('"visibility"' if near is None else
                              '"opengl_hemicube_visibility" "float near" %r' % near)
                vec = lambda t: " ".join(repr(float(c)) for c in t)  # noqa: E731
                text = ('Film "hemicube_vismap" "string filename" "m.vismap" '
                        '"integer xresolution" 64 "integer yresolution" 64\n'
                        'Sampler "hemicube_sampler"\nCamera "hemicube_camera"\n'
                        'SurfaceIntegrator %s\nAccelerator "embree"\n'
                        'Renderer "sequence_renderer" "point3 positions" [ %s ] '
                        '"vector3 views" [ %s ] "vector3 ups" [ %s ]\n'
                        'WorldBegin\n%sWorldEnd\n' % (integrator, vec(p), vec(v), vec(u), world))
                d = os.path.join(tmp, "%s-%s" % (case, label.replace("^", "")))
                os.mkdir(d)
                with open(os.path.join(d, "scene.pbrt"), "w") as f:
                    f.write(text)
                tools.render("scene.pbrt", d)
                os.remove(os.path.join(d, "scene.pbrt"))
                cosine, unweighted = tools.fractions(d)
                result[case]["bias"][label] = [cosine - want[0], unweighted - want[1]]
    return result


def speed(tools, runs):
    """Wall time of pbrt on the vertex scenes with the GL integrator, culled and not."""
    rows = []
    for label, scene, frames in (("terrain", "default.pbrt", None),
                                 ("bunny", "bunny-vertices.pbrt", "0:500"),
                                 ("killeroo", "killeroo-vertices.pbrt", "0:500"),
                                 ("seed scene", "hemicube.pbrt", None)):
        with open(os.path.join(SCENES, scene)) as f:
            resolution = int(re.search(r'"integer xresolution" \[?\s*(\d+)', f.read()).group(1))
        row = {"label": label, "scene": scene, "frames_arg": frames, "resolution": resolution}
        with tempfile.TemporaryDirectory() as tmp:
            for cull in ("true", "false"):
                times = []
                integrator = ('SurfaceIntegrator "opengl_hemicube_visibility" "bool cull" "%s"'
                              % cull)
                with Variant(scene, integrator) as path:
                    for k in range(runs):
                        d = os.path.join(tmp, "%s-%d" % (cull, k))
                        os.mkdir(d)
                        seconds, stats = tools.render(path, d, frames)
                        times.append(seconds)
                row["culled_seconds" if cull == "true" else "unculled_seconds"] = times
                row["frames"] = stats["frames"]
                row["triangles_per_face_culled" if cull == "true" else
                    "triangles_per_face_unculled"] = (stats["gl_triangles_drawn"] /
                                                      stats["faces_rendered"])
                row["gl_renderer"] = stats["gl_renderer"]
            row["maps_identical"] = same_files(os.path.join(tmp, "true-0"),
                                               os.path.join(tmp, "false-0"))
        rows.append(row)
        print("hardware: speed %s: culled %s s, unculled %s s" % (
            label, " ".join("%.2f" % t for t in row["culled_seconds"]),
            " ".join("%.2f" % t for t in row["unculled_seconds"])))
    return rows


def fast_integrator(tools, runs):
    """opengl_hemicube_visibility_fast on the bunny, frames 0-639, local and global."""
    result = {}
    with tempfile.TemporaryDirectory() as tmp:
        for frame in ("local", "global"):
            suffix = "_global" if frame == "global" else ""
            camera = "hemicube_camera" + suffix
            entry = {"frames_arg": "0:640"}
            for cull in ("true", "false"):
                scene = os.path.join(tmp, "gl-%s-%s.pbrt" % (frame, cull))
                with open(scene, "w") as f:
                    f.write('Film "film_noop"\nSampler "hemicube_sampler"\nCamera "%s"\n'
                            'SurfaceIntegrator "opengl_hemicube_visibility_fast%s" '
                            '"string filename" "g.vismap" "bool cull" "%s"\n'
                            'Renderer "sequence_renderer" "integer meshshape" 0 '
                            '"string orientation" "auto"\nWorldBegin\nInclude "%s"\nWorldEnd\n'
                            % (camera, suffix, cull, os.path.abspath(BUNNY)))
                times = []
                for k in range(runs):
                    d = os.path.join(tmp, "%s-%s-%d" % (frame, cull, k))
                    os.mkdir(d)
                    seconds, stats = tools.render(scene, d, "0:640")
                    times.append(seconds)
                key = "culled" if cull == "true" else "unculled"
                entry[key + "_seconds"] = times
                entry[key + "_triangles_per_face"] = (stats["gl_triangles_drawn"] /
                                                      stats["faces_rendered"])
                entry["hemicubes"] = stats["frames"]
                d = os.path.join(tmp, "%s-%s-one" % (frame, cull))
                os.mkdir(d)
                one = [tools.render(scene, d, "0:1")[0] for _ in range(runs)]
                entry[key + "_one_frame_seconds"] = one
            entry["files"] = len([n for n in os.listdir(os.path.join(tmp, frame + "-true-0"))
                                  if n.endswith(".vismap")])
            entry["maps_identical"] = same_files(os.path.join(tmp, frame + "-true-0"),
                                                 os.path.join(tmp, frame + "-false-0"))
            result[frame] = entry
            print("hardware: fast %s: culled %s s, unculled %s s" % (
                frame, " ".join("%.2f" % t for t in entry["culled_seconds"]),
                " ".join("%.2f" % t for t in entry["unculled_seconds"])))
    return result


def embree_vertices(tools, runs, scene):
    """scenes/<scene> as it is (Embree, every vertex): wall time, frames and rays."""
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(runs):
            d = os.path.join(tmp, str(k))
            os.mkdir(d)
            seconds, stats = tools.render(os.path.join(SCENES, scene), d)
            times.append(seconds)
            for name in os.listdir(d):
                os.remove(os.path.join(d, name))
    return {"scene": scene, "frames": stats["frames"], "rays": stats["rays_traced"],
            "resolution": 32, "seconds": times}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--runs", type=int, default=3, help="timed runs of each (default 3)")
    args = parser.parse_args()
    build = os.path.abspath(args.build)
    tools = Tools(build)
    start = time.perf_counter()
    rows, renderer = cross_check(build)
    print("hardware: cross-check done")
    data = {
        "machine": {"cpus": os.cpu_count(), "gl_renderer": renderer, "runs": args.runs},
        "cross_check": rows,
        "seed_512": seed_at_512(tools),
        "near_plane": near_plane(tools),
        "speed": speed(tools, args.runs),
        "fast": fast_integrator(tools, args.runs),
        "embree_bunny": embree_vertices(tools, args.runs, "bunny-vertices.pbrt"),
        "embree_killeroo": embree_vertices(tools, args.runs, "killeroo-vertices.pbrt"),
    }
    os.makedirs(RESULTS, exist_ok=True)
    with open(os.path.join(RESULTS, "hardware.json"), "w") as f:
        f.write(dumps(data))
    print("hardware: wrote bench/results/hardware.json in %.0f s" % (time.perf_counter() - start))


if __name__ == "__main__":
    main()
