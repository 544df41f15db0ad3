#!/usr/bin/env python3
"""Measures the figures of the hand-written docs' generated regions into
bench/results/doc_figures.json.

    /usr/bin/python3 bench/doc_figures.py [--build DIR] [--only SECTION,...]
                                          (about 5 minutes on 2 cores; Debian's python3, with
                                          numpy and mpmath)

Uses what is built (nothing is rebuilt): build/bin/pbrt, pbrt-image, pipeline_tests,
build/lib/libpbrt_core.so, the fuzz targets under build-fuzz/bin/ and the shared scenes. Each
section is one measurement; --only re-measures those named and keeps the others as they were.

- hemicube_weights (docs/hemicube.md): HemicubeWeights(R) built through ctypes from
  libpbrt_core.so (the constructor and the free functions texelSolidAngle/texelCosineWeight,
  by their exported names): the time to build the tables at R = 512 and 1024 (best of three),
  their size (the lengths of the vectors it holds), their sums over all texels against 4 pi,
  2 pi and 1 (math.fsum, so the sum adds no error of its own), and single texels against a
  50-digit mpmath evaluation of the same closed forms (corners, edges, the centre and random
  texels of each face at R = 2 to 8192);
- bunny_closure (docs/vismaps.md): the bunny's vector sum of triangle areas against their total,
  as src/core/geometry/vertex_frames.cpp computes it (from the float positions);
- resume (docs/reliability.md): scenes/bunny-vertices.pbrt rendered once, then `pbrt --resume
  --stats` with nothing left to do, three times (wall time);
- prt (docs/prt.md): prt-teapot with its own integrator line and `"string orientation"` "file"
  or "auto" against `directlighting` at 100x100 and 16 samples (pbrt-image diff), the warning's
  count of turned normals; `pbrt --integrator diffuseprt` and `--integrator opengl_prt --stats`
  (best of three: transfer, projection, relight and draw times); the line
  PrtRender.HardwareAndSoftwareAgree prints;
- exact_killeroo (docs/exact.md): the killeroo at Loop level 3 with exact_visibility at R = 32,
  each of the 48 vertex frames bench/accuracy.py measures run alone (`pbrt --frames k:k+1
  --stats`: candidate triangles, union contour vertices, the visibility stage's seconds);
- fuzz_growth (docs/reliability.md): one process of build-fuzz/bin/fuzz_scene_parser as
  scripts/fuzz.sh runs it (200,000 inputs, its flags) on a fresh corpus beside the working one:
  its memory once the corpora are loaded and at the end (libFuzzer's INITED line, peak_rss_mb);
- cluster_slurm (docs/cluster.md): tests/cluster/test_slurm.sh as ctest runs it (wall time).

bench/report.py fills the marked regions of docs/hemicube.md, prt.md, reliability.md,
cluster.md and vismaps.md (and a figure of docs/exact.md) from this file: after a capture, run
`/usr/bin/python3 bench/report.py --docs-only` and commit both. Timings are of this machine as
it is (other work on the same cores shows up in them).
"""
import argparse
import ctypes
import datetime
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import time

from results_json import dumps

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, "bench", "results")
OUT = os.path.join(RESULTS, "doc_figures.json")
SHARED = os.path.abspath(os.environ.get("PBRT_SHARED_SCENES_DIR",
                                        os.path.join(ROOT, "..", "shared", "scenes")))
TEAPOT = os.path.join(SHARED, "pbrt-v2", "prt-teapot.pbrt")
BUNNY = os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt")
KILLEROO = os.path.join(SHARED, "pbrt-v2", "geometry", "killeroo.pbrt")


def fail(message):
    sys.exit("doc_figures: " + message)


def run(args, cwd=None, env=None, timeout=900, ok=(0,)):
    r = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    if r.returncode not in ok:
        fail("%s failed (exit %d):\n%s" % (" ".join(args), r.returncode,
                                           (r.stdout + r.stderr)[-3000:]))
    return r


# --- hemicube weights ---------------------------------------------------------------------------

FACES = {"PosX": 0, "NegX": 1, "PosY": 2, "NegY": 3, "PosZ": 4, "NegZ": 5}
SYMBOLS = {
    "ctor": "_ZN4pbrt15HemicubeWeightsC1Ei",
    "solidAngles": "_ZNK4pbrt15HemicubeWeights11solidAnglesENS_8CubeFaceE",
    "cosineWeights": "_ZNK4pbrt15HemicubeWeights13cosineWeightsENS_8CubeFaceE",
    "texelSolidAngle": "_ZN4pbrt15texelSolidAngleEiii",
    "texelCosineWeight": "_ZN4pbrt17texelCosineWeightENS_8CubeFaceEiii",
}


class Core:
    """The hemicube weights of libpbrt_core.so, through their exported names."""

    def __init__(self, build):
        path = os.path.join(build, "lib", "libpbrt_core.so")
        lib = ctypes.CDLL(path)
        f = {}
        for key, name in SYMBOLS.items():
            try:
                f[key] = getattr(lib, name)
            except AttributeError:
                fail("%s exports no %s (pbrt's hemicube API changed: update SYMBOLS)" % (path, name))
        f["ctor"].argtypes, f["ctor"].restype = [ctypes.c_void_p, ctypes.c_int], None
        for key in ("solidAngles", "cosineWeights"):
            f[key].argtypes, f[key].restype = [ctypes.c_void_p, ctypes.c_int], ctypes.c_void_p
        f["texelSolidAngle"].argtypes = [ctypes.c_int] * 3
        f["texelSolidAngle"].restype = ctypes.c_double
        f["texelCosineWeight"].argtypes = [ctypes.c_int] * 4
        f["texelCosineWeight"].restype = ctypes.c_double
        self.f = f
        self.kept = []  # the tables are never destroyed (no exported destructor): kept alive

    def build(self, resolution):
        """A HemicubeWeights(resolution) and the seconds its constructor took."""
        buf = ctypes.create_string_buffer(1 << 16)  # larger than the object
        start = time.perf_counter()
        self.f["ctor"](ctypes.addressof(buf), resolution)
        seconds = time.perf_counter() - start
        self.kept.append(buf)
        return ctypes.addressof(buf), seconds

    def vector(self, table, accessor, face, length):
        """The doubles of a std::vector<double> the table returns by reference (libstdc++: begin,
        end, capacity pointers)."""
        v = self.f[accessor](table, FACES[face])
        begin, end = (ctypes.c_void_p * 2).from_address(v)
        n = (end - begin) // 8
        if n != length:
            fail("%s(%s) holds %d doubles, not %d (the vector layout is not libstdc++'s?)" % (
                accessor, face, n, length))
        return list((ctypes.c_double * n).from_address(begin)), n

    def solid(self, i, j, r):
        return self.f["texelSolidAngle"](i, j, r)

    def cosine(self, face, i, j, r):
        return self.f["texelCosineWeight"](FACES[face], i, j, r)


def reference_weights(mp, face, i, j, r):
    """(solid angle, cosine weight) of texel (i, j) in closed form, at mpmath's precision: the
    antiderivatives of docs/hemicube.md at the exact corner coordinates (2k - R) / R."""
    def c(k):
        return mp.mpf(2 * k - r) / r

    def rect(F, x0, y0, x1, y1):
        return (F(x1, y1) - F(x0, y1)) - (F(x1, y0) - F(x0, y0))

    def solid_corner(x, y):
        return mp.atan(x * y / mp.sqrt(1 + x * x + y * y))

    def top_corner(x, y):
        px, py = mp.sqrt(1 + x * x), mp.sqrt(1 + y * y)
        return (x / px * mp.atan(y / px) + y / py * mp.atan(x / py)) / 2

    def side_corner(u, a):
        p = mp.sqrt(1 + u * u)
        return -mp.atan(a / p) / (2 * p)

    solid = rect(solid_corner, c(i), c(j), c(i + 1), c(j + 1))
    h = r // 2
    if face == "PosZ":
        return solid, rect(top_corner, c(i), c(j), c(i + 1), c(j + 1)) / mp.pi
    # The side faces: (k from the horizon, m) as hemicube.cpp's sideTexel maps them.
    k, m = {"PosX": (h - 1 - i, r - 1 - j), "NegX": (i - h, r - 1 - j),
            "PosY": (j - h, i), "NegY": (h - 1 - j, i)}[face]
    if k < 0:
        return solid, mp.mpf(0)
    return solid, rect(side_corner, c(h + k), c(m), c(h + k + 1), c(m + 1)) / mp.pi


def texel_sample(r, rng):
    picks = sorted({0, 1, r // 4, r // 2 - 1, r // 2, (3 * r) // 4, r - 2, r - 1} &
                   set(range(r)))
    texels = {(i, j) for i in picks for j in picks}
    texels |= {(rng.randrange(r), rng.randrange(r)) for _ in range(24)}
    return sorted(texels)


def hemicube_weights(build):
    import mpmath

    mp = mpmath.mp
    mp.dps = 50
    core = Core(build)
    out = {"command": "ctypes: pbrt::HemicubeWeights(R), texelSolidAngle, texelCosineWeight of "
                      "build/lib/libpbrt_core.so; mpmath at 50 digits"}
    # Build time and size.
    builds = {}
    for r in (512, 1024):
        times = []
        for _ in range(3):
            table, seconds = core.build(r)
            times.append(seconds)
        doubles = core.vector(table, "solidAngles", "PosZ", r * r)[1]
        doubles += sum(core.vector(table, "cosineWeights", f, r * r)[1] for f in FACES)
        builds[str(r)] = {"seconds": times, "doubles_kept": doubles, "bytes_kept": 8 * doubles}
    out["build"] = builds
    # Sums over all texels (the tables), each against its closed form.
    sums = {}
    for r in (2, 8, 64, 512):
        table, _ = core.build(r)
        solid = core.vector(table, "solidAngles", "PosZ", r * r)[0]
        every, local, cosine = [], [], []
        for face in FACES:
            cw = core.vector(table, "cosineWeights", face, r * r)[0]
            every += solid
            local += [s for s, c in zip(solid, cw) if c > 0]
            cosine += cw
        sums[str(r)] = {"all_minus_4pi": math.fsum(every) - 4 * math.pi,
                        "local_minus_2pi": math.fsum(local) - 2 * math.pi,
                        "cosine_minus_1": math.fsum(cosine) - 1.0}
    out["sums"] = sums
    # Single texels against mpmath.
    rng = random.Random(21)
    texels = {}
    for r in (2, 8, 64, 512, 8192):
        worst = {"solid": [0.0, 0.0], "top_cosine": [0.0, 0.0], "side_cosine": [0.0, 0.0]}
        count = 0
        for face in ("PosZ", "PosX", "NegX", "PosY", "NegY"):
            for i, j in texel_sample(r, rng):
                want_solid, want_cos = reference_weights(mp, face, i, j, r)
                got_cos = core.cosine(face, i, j, r)
                pairs = [("top_cosine" if face == "PosZ" else "side_cosine", got_cos, want_cos)]
                if face == "PosZ":
                    pairs.append(("solid", core.solid(i, j, r), want_solid))
                for key, got, want in pairs:
                    if want == 0:
                        if got != 0:
                            fail("texel %s (%d, %d) R=%d: %r where the closed form is 0" % (
                                face, i, j, r, got))
                        continue
                    absolute = abs(mp.mpf(got) - want)
                    relative = float(absolute / abs(want))
                    worst[key][0] = max(worst[key][0], relative)
                    worst[key][1] = max(worst[key][1], float(absolute))
                    count += 1
        texels[str(r)] = {"texels_compared": count,
                          **{k: {"relative": v[0], "absolute": v[1]} for k, v in worst.items()}}
    out["texels"] = texels
    return out


# --- the bunny's closure ------------------------------------------------------------------------

def mesh_arrays(path):
    import numpy as np

    with open(path) as f:
        text = f.read()

    def numbers(name, kind):
        body = text.split('"%s"' % name, 1)[1].split("[", 1)[1].split("]", 1)[0]
        return np.array(body.split(), dtype=kind)

    return numbers("point P", np.float32).reshape(-1, 3), numbers("integer indices",
                                                                  np.int64).reshape(-1, 3)


def bunny_closure():
    import numpy as np

    p, tri = mesh_arrays(BUNNY)
    p = p.astype(np.float64)
    p -= p.mean(axis=0)
    a, b, c = p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]]
    cross = np.cross(b - a, c - a)
    total = float(np.linalg.norm(cross, axis=1).sum())
    vector = float(np.linalg.norm(cross.sum(axis=0)))
    return {"mesh": os.path.relpath(BUNNY, os.path.dirname(ROOT)), "triangles": int(len(tri)),
            "vector_area_over_area": vector / total}


# --- resume -------------------------------------------------------------------------------------

def resume(build):
    pbrt = os.path.join(build, "bin", "pbrt")
    scene = os.path.join(ROOT, "scenes", "bunny-vertices.pbrt")
    with tempfile.TemporaryDirectory() as d:
        run([pbrt, "--quiet", "--stats", "run.json", scene], cwd=d)
        files = len([n for n in os.listdir(d) if n.endswith(".vismap")])
        times, stats = [], None
        for _ in range(3):
            start = time.perf_counter()
            run([pbrt, "--quiet", "--resume", "--stats", "run.json", scene], cwd=d)
            times.append(time.perf_counter() - start)
            with open(os.path.join(d, "run.json")) as f:
                stats = json.load(f)
    return {"command": "pbrt --resume --stats run.json scenes/bunny-vertices.pbrt (after a full "
                       "run), wall time", "files": files, "frames_rendered": stats.get("frames"),
            "seconds": times}


# --- PRT ----------------------------------------------------------------------------------------

def teapot_copy(d, name, integrator_line=None):
    """prt-teapot in d, its environment map by absolute path, its SurfaceIntegrator line
    replaced when one is given."""
    with open(TEAPOT) as f:
        lines = f.read().splitlines()
    if integrator_line:
        lines = [integrator_line if l.startswith("SurfaceIntegrator") else l for l in lines]
    texture = os.path.join(os.path.dirname(TEAPOT), "textures", "grace_latlong.exr")
    lines = [l.replace('"textures/grace_latlong.exr"', '"%s"' % texture) for l in lines]
    path = os.path.join(d, name + ".pbrt")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def scene_integrator_line():
    with open(TEAPOT) as f:
        return next(l for l in f.read().splitlines() if l.startswith("SurfaceIntegrator"))


def prt(build):
    pbrt = os.path.join(build, "bin", "pbrt")
    tool = os.path.join(build, "bin", "pbrt-image")
    out = {}
    line = scene_integrator_line()
    size, spp = 100, 16
    with tempfile.TemporaryDirectory() as d:
        def render(name, integrator_line, extra=()):
            scene = teapot_copy(d, name, integrator_line)
            image = os.path.join(d, name + ".exr")
            stats = os.path.join(d, name + ".json")
            r = run([pbrt, "--quiet", "--resolution", "%dx%d" % (size, size), "--spp", str(spp),
                     "--outfile", image, "--stats", stats] + list(extra) + [scene])
            with open(stats) as f:
                return image, json.load(f), r.stderr

        reference, _, _ = render("reference", 'SurfaceIntegrator "directlighting"')
        orientation = {"integrator_line": line, "resolution": size, "spp": spp}
        for mode in ("file", "auto"):
            image, stats, stderr = render(mode, line + ' "string orientation" "%s"' % mode)
            r = run([tool, "diff", "--json", reference, image], ok=(0, 1))
            e = json.loads(r.stdout)
            orientation[mode] = {"relative_rmse": e["relative_rmse"], "rmse": e["rmse"],
                                 "vertices": stats.get("prt_vertices"),
                                 "flipped": stats.get("prt_vertices_flipped", 0)}
            m = re.search(r"(\d+) of (\d+) vertex normals saw under half of the sky", stderr)
            orientation[mode]["warning"] = m.group(0) if m else None
        out["orientation"] = orientation

        # Transfer and relighting at the integrators' defaults (--integrator drops the scene's
        # parameters), 200x200, the scene's own sampler: best of three.
        for integrator in ("diffuseprt", "opengl_prt"):
            scene = teapot_copy(d, "as-written")
            runs = []
            for k in range(3):
                stats = os.path.join(d, "%s-%d.json" % (integrator, k))
                run([pbrt, "--quiet", "--integrator", integrator, "--stats", stats, "--outfile",
                     os.path.join(d, integrator + ".exr"), scene])
                with open(stats) as f:
                    runs.append(json.load(f))
            keys = ["prt_transfer_seconds", "prt_lighting_projection_seconds",
                    "prt_relight_seconds", "prt_relight_frame_ms", "gl_render_seconds", "seconds"]
            entry = {"command": "pbrt --integrator %s --stats prt-teapot.pbrt" % integrator,
                     "values_per_vertex": runs[0]["prt_transfer_values_per_vertex"],
                     "vertices": runs[0]["prt_vertices"]}
            for key in keys:
                if key in runs[0]:
                    entry[key] = [float(r[key]) for r in runs]
            if "gl_renderer" in runs[0]:
                entry["gl_renderer"] = runs[0]["gl_renderer"]
            out[integrator] = entry
    # What PrtRender.HardwareAndSoftwareAgree prints.
    r = run([os.path.join(build, "bin", "pipeline_tests"),
             "--gtest_filter=PrtRender.HardwareAndSoftwareAgree"])
    m = re.search(r"^prt-teapot (\d+)x\d+: GL against ray traced: max \|d\| (\S+), (\d+) pixels "
                  r"over 1e-4$", r.stdout, re.M)
    if not m:
        fail("PrtRender.HardwareAndSoftwareAgree printed no agreement line:\n" + r.stdout[-2000:])
    out["hardware_software"] = {"line": m.group(0), "size": int(m.group(1)),
                                "max_difference": float(m.group(2)),
                                "pixels_over_1e-4": int(m.group(3))}
    return out


# --- the exact method on the killeroo -----------------------------------------------------------

def exact_killeroo(build, vertices=48):
    pbrt = os.path.join(build, "bin", "pbrt")
    with open(KILLEROO) as f:
        world = f.read().replace('"integer nlevels" [1 ]', '"integer nlevels" [3 ]')
    header = ('Film "film_noop"\nSampler "hemicube_sampler" "integer xresolution" 1 '
              '"integer yresolution" 1\nCamera "hemicube_camera"\n'
              'SurfaceIntegrator "exact_visibility" "string filename" "m.vismap"\n'
              '  "integer xresolution" 32 "integer yresolution" 32\n')
    frames = []
    with tempfile.TemporaryDirectory() as d:
        scene = os.path.join(d, "killeroo-exact.pbrt")
        with open(scene, "w") as f:
            f.write(header + 'Renderer "sequence_renderer" "integer meshshape" 0 '
                    '"integer frames" [0 %d]\nWorldBegin\n%sWorldEnd\n' % (vertices, world))
        # The same scene with occlusion culling off: the union of every occluder.
        whole = os.path.join(d, "killeroo-exact-whole.pbrt")
        with open(scene) as f, open(whole, "w") as g:
            g.write(f.read().replace('"integer xresolution" 32 "integer yresolution" 32\n',
                                     '"integer xresolution" 32 "integer yresolution" 32 '
                                     '"bool cull" "false"\n'))
        for k in range(vertices):
            record = {"frame": k}
            for name, path in (("", scene), ("_without_culling", whole)):
                run([pbrt, "--quiet", "--stats", "s.json", "--frames", "%d:%d" % (k, k + 1),
                     path], cwd=d)
                with open(os.path.join(d, "s.json")) as f:
                    s = json.load(f)
                record.update({"candidates" + name: int(s["exact_candidate_triangles"]),
                               "culled" + name: int(s.get("exact_culled_triangles", 0)),
                               "union_vertices" + name: int(s["exact_union_vertices"]),
                               "partial_texels" + name: int(s["exact_partial_texels"]),
                               "visibility_seconds" + name: s["stage_seconds"]["visibility"],
                               "seconds" + name: s["seconds"]})
            frames.append(record)
    return {"command": "pbrt --stats --frames k:k+1 on the killeroo at Loop level 3 "
                       "(bench/accuracy.py's mesh scene), exact_visibility R = 32, with "
                       "occlusion culling (the default) and with \"bool cull\" \"false\"",
            "level": 3, "resolution": 32, "frames": frames}


# --- fuzzing memory -----------------------------------------------------------------------------

def fuzz_growth(runs=200000):
    """One process of fuzz_scene_parser as scripts/fuzz.sh runs it (PBRT_FUZZ_RUNS_PER_PROCESS
    inputs, its flags), on a fresh corpus beside the working one: its memory once the corpora
    are loaded (libFuzzer's INITED line, timed as the log shows it) and at the end."""
    build = os.path.join(ROOT, "build-fuzz")
    target = os.path.join(build, "bin", "fuzz_scene_parser")
    corpus = os.path.join(build, "corpus", "fuzz_scene_parser")
    if not os.access(target, os.X_OK):
        fail("%s is not built (scripts/fuzz.sh builds it)" % target)
    with tempfile.TemporaryDirectory() as d:
        fresh = os.path.join(d, "corpus")
        os.mkdir(fresh)
        args = [target, "-runs=%d" % runs, "-max_total_time=600", "-timeout=10",
                "-max_len=16384", "-dict=" + os.path.join(ROOT, "fuzz", "pbrt.dict"),
                "-rss_limit_mb=2048", "-print_final_stats=1", "-artifact_prefix=%s/" % d, fresh]
        if os.path.isdir(corpus):
            args.append(corpus)
        log_path = os.path.join(d, "log")
        with open(log_path, "w") as log:
            start = time.perf_counter()
            p = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)
            inited_at = None
            while p.poll() is None:
                if inited_at is None:
                    with open(log_path) as f:
                        if re.search(r"^#\d+\s+INITED ", f.read(), re.M):
                            inited_at = time.perf_counter() - start
                time.sleep(0.1)
            seconds = time.perf_counter() - start
        with open(log_path) as f:
            text = f.read()
    if p.returncode != 0:
        fail("%s stopped with status %d:\n%s" % (target, p.returncode, text[-3000:]))

    def stat(name):
        m = re.search(r"stat::%s: *(\d+)" % name, text)
        if not m:
            fail("%s printed no stat::%s" % (target, name))
        return int(m.group(1))

    inited = re.search(r"^#(\d+)\s+INITED .*?rss: (\d+)Mb", text, re.M)
    if not inited or inited_at is None:
        fail("%s printed no INITED line:\n%s" % (target, text[-3000:]))
    units, peak = stat("number_of_executed_units"), stat("peak_rss_mb")
    return {"command": "build-fuzz/bin/fuzz_scene_parser -runs=%d -timeout=10 -max_len=16384 "
                       "-dict=fuzz/pbrt.dict -rss_limit_mb=2048 FRESH "
                       "build-fuzz/corpus/fuzz_scene_parser" % runs,
            "runs": runs, "executed_units": units, "seconds": seconds,
            "inited_units": int(inited.group(1)), "inited_rss_mb": int(inited.group(2)),
            "inited_seconds": inited_at, "peak_rss_mb": peak, "rss_limit_mb": 2048}


# --- Slurm --------------------------------------------------------------------------------------

def cluster_slurm(build):
    env = dict(os.environ, PBRT_REQUIRE_ALL="1")
    start = time.perf_counter()
    r = subprocess.run(["bash", os.path.join(ROOT, "tests", "cluster", "test_slurm.sh"), build,
                        ROOT], capture_output=True, text=True, env=env, timeout=600)
    seconds = time.perf_counter() - start
    if r.returncode != 0:
        fail("tests/cluster/test_slurm.sh failed (exit %d):\n%s" % (
            r.returncode, (r.stdout + r.stderr)[-3000:]))
    return {"command": "bash tests/cluster/test_slurm.sh build . (ctest cluster_slurm)",
            "seconds": seconds}


# --- main ---------------------------------------------------------------------------------------

SECTIONS = ["hemicube_weights", "bunny_closure", "resume", "prt", "exact_killeroo", "fuzz_growth",
            "cluster_slurm"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--only", default=",".join(SECTIONS),
                        help="comma-separated sections (default: all): " + ", ".join(SECTIONS))
    args = parser.parse_args()
    build = os.path.abspath(args.build)
    only = [s for s in args.only.split(",") if s]
    unknown = [s for s in only if s not in SECTIONS]
    if unknown:
        fail("no section %s (there are %s)" % (", ".join(unknown), ", ".join(SECTIONS)))
    data = {}
    if os.path.exists(OUT):
        with open(OUT) as f:
            data = json.load(f)
    data["machine"] = {"cpus": os.cpu_count()}
    for section in SECTIONS:
        if section not in only:
            continue
        start = time.perf_counter()
        if section == "hemicube_weights":
            value = hemicube_weights(build)
        elif section == "bunny_closure":
            value = bunny_closure()
        elif section == "resume":
            value = resume(build)
        elif section == "prt":
            value = prt(build)
        elif section == "exact_killeroo":
            value = exact_killeroo(build)
        elif section == "fuzz_growth":
            value = fuzz_growth()
        else:
            value = cluster_slurm(build)
        value["date"] = datetime.date.today().isoformat()
        data[section] = value
        print("doc_figures: %s in %.0f s" % (section, time.perf_counter() - start), flush=True)
    ordered = {k: data[k] for k in ["machine"] + SECTIONS if k in data}
    os.makedirs(RESULTS, exist_ok=True)
    with open(OUT, "w") as f:
        f.write(dumps(ordered))
    print("doc_figures: wrote bench/results/doc_figures.json")


if __name__ == "__main__":
    main()
