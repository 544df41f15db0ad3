#!/usr/bin/env python3
"""The performance benchmarks: runs build/bin/pbrt-bench and build/bin/pbrt and writes
bench/results/performance.json; bench/performance_report.py turns it into docs/performance.md.

    bench/performance.py [--quick] [--full] [--only SECTION,...] [--out JSON]

Every figure is a ratio of two rates measured in the same process (or, for the command-line
comparisons, in back-to-back runs of this script), each the best of a few repetitions, so that
the noise of a shared machine cancels. --quick: fewer frames and repetitions (a smoke run);
--full: every vertex of the bunny and the killeroo. --only: rerun those sections (software, gl,
whole_face, load, rss, output, bundles) and keep the others of the existing JSON.
"""
import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "bin")
PBRT = os.path.join(BIN, "pbrt")
BENCH = os.path.join(BIN, "pbrt-bench")
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "scenes")
BUNNY = os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt")
BUNNY_SCENE = os.path.join(SHARED, "pbrt-v2", "bunny.pbrt")
KILLEROO = os.path.join(SHARED, "pbrt-v2", "geometry", "killeroo.pbrt")


def log(*args):
    print("performance:", *args, file=sys.stderr, flush=True)


def bench(*args):
    cmd = [BENCH] + [str(a) for a in args]
    log(" ".join(cmd[1:]))
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("pbrt-bench %s failed:\n%s" % (args[0], r.stderr[-3000:]))
    return json.loads(r.stdout)


def run_pbrt(scene, cwd, frames=None, extra=()):
    args = [PBRT, "--quiet", "--stats", "stats.json"] + list(extra)
    if frames is not None:
        args += ["--frames", frames]
    start = time.perf_counter()
    r = subprocess.run(args + [scene], cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if r.returncode != 0:
        raise RuntimeError("pbrt failed on %s:\n%s" % (scene, r.stderr[-3000:]))
    with open(os.path.join(cwd, "stats.json")) as f:
        stats = json.load(f)
    stats.pop("files_written", None)
    stats["wall_seconds"] = wall
    return stats


def killeroo_levels(tmp, levels):
    """The killeroo's control mesh at Loop levels 0..3: geometry files for the sweeps."""
    with open(KILLEROO) as f:
        text = f.read()
    out = []
    for level in levels:
        path = os.path.join(tmp, "killeroo-L%d.pbrt" % level)
        with open(path, "w") as f:
            f.write(text.replace('"integer nlevels" [1 ]', '"integer nlevels" [%d ]' % level))
        out.append((level, path))
    return out


def grid_ply(path, n):
    """An n x n heightfield as binary PLY: 2 (n-1)^2 triangles."""
    import math
    with open(path, "wb") as f:
        header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                  "property float x\nproperty float y\nproperty float z\n"
                  "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
                  % (n * n, 2 * (n - 1) ** 2))
        f.write(header.encode())
        rows = []
        for j in range(n):
            z = -1 + 2 * j / (n - 1)
            row = bytearray()
            for i in range(n):
                x = -1 + 2 * i / (n - 1)
                y = 0.15 * math.sin(7 * x) * math.cos(5 * z) + 0.3 * math.exp(-(x * x + z * z) * 4)
                row += struct.pack("<fff", x, y, z)
            rows.append(bytes(row))
        f.write(b"".join(rows))
        faces = bytearray()
        for j in range(n - 1):
            for i in range(n - 1):
                a = j * n + i
                faces += struct.pack("<Biii", 3, a, a + n, a + 1)
                faces += struct.pack("<Biii", 3, a + 1, a + n, a + n + 1)
        f.write(bytes(faces))


def vismap_scene(geometry, integrator, film, resolution=32, camera="hemicube_camera",
                 sampler_resolution=None):
    s = film + "\n"
    if sampler_resolution:
        s += 'Sampler "hemicube_sampler" "integer xresolution" %d "integer yresolution" %d\n' % (
            sampler_resolution, sampler_resolution)
    else:
        s += 'Sampler "hemicube_sampler"\n'
    s += 'Camera "%s"\n%s\n' % (camera, integrator)
    s += 'Renderer "sequence_renderer" "integer meshshape" 0\n'
    s += 'WorldBegin\nInclude "%s"\nWorldEnd\n' % geometry
    return s


def per_frame_seconds(scene_path, cwd, frames, repeat):
    """(run of `frames` frames - run of 1 frame) / (frames - 1): no start-up, no BVH build."""
    best_n = best_1 = 1e300
    for _ in range(repeat):
        best_1 = min(best_1, run_pbrt(scene_path, cwd, "0:1")["seconds"])
        best_n = min(best_n, run_pbrt(scene_path, cwd, "0:%d" % frames)["seconds"])
    return (best_n - best_1) / (frames - 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--only", default="",
                    help="comma-separated sections to rerun; the rest is kept from --out")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "performance.json"))
    args = ap.parse_args()
    sections = ("software", "gl", "whole_face", "load", "rss", "output", "bundles", "bake",
                "culling")
    only = [x for x in args.only.split(",") if x]
    for x in only:
        if x not in sections:
            sys.exit("performance: unknown section '%s' (sections: %s)" % (x, ", ".join(sections)))
    wanted = lambda section: not only or section in only  # noqa: E731
    started = time.perf_counter()

    def save():  # after each section, so that a failure later keeps what was measured
        os.makedirs(os.path.dirname(args.out), exist_ok=True)
        with open(args.out, "w") as f:
            json.dump(results, f, indent=1)
    for path in (BENCH, PBRT, BUNNY, KILLEROO):
        if not os.path.exists(path):
            sys.exit("performance: missing %s (build first: scripts/build.sh; scenes in "
                     "../shared/scenes)" % path)
    repeat = 1 if args.quick else 3
    frames = 800 if args.quick else (100000 if args.full else 8000)
    gl_frames = 64 if args.quick else 320
    tmp = tempfile.mkdtemp(prefix="pbrt-perf-")
    results = {}
    if only:
        with open(args.out) as f:
            results = json.load(f)
    results.update({"machine": machine(), "quick": args.quick, "full": args.full})
    try:
        levels = killeroo_levels(tmp, [0, 1, 2, 3])
        killeroo1 = dict(levels)[1]

        if wanted("software"):
            results["software"] = []
        # 1, 2, 5. The software path against the bare loop and the closest-hit baker; threads;
        # the sequence's overhead (stage times of the full pipeline run).
        if wanted("software"):
            for label, geometry in (("bunny", BUNNY), ("killeroo", killeroo1)):
                for global_ in (False, True):
                    r = bench("software", geometry, "--frames", frames, "--threads", "2,1",
                              "--repeat", repeat, "--out", os.path.join(tmp, "sw"),
                              *(["--global"] if global_ else []))
                    r["label"] = label
                    results["software"].append(r)

        save()
        # 3. The GL path: optimized against a plain per-face render and readback, against the
        # triangle count; and the Embree pipeline on the same frames for the crossover.
        if wanted("gl"):
            results["gl"] = []
            for label, geometry in [("killeroo L%d" % l, p) for l, p in levels] + [("bunny", BUNNY)]:
                r = bench("gl", geometry, "--frames", gl_frames, "--repeat", repeat)
                r["label"] = label
                results["gl"].append(r)
            results["gl_resolution"] = []
            for resolution in (16, 32, 64, 128, 256):
                r = bench("gl", BUNNY, "--frames", max(16, gl_frames // 4), "--repeat", repeat,
                          "--resolution", resolution, "--skip-plain")
                results["gl_resolution"].append(r)

        save()
        # 4. The whole-face GL integrator against the per-texel pipeline (same maps).
        if wanted("whole_face"):
            work = os.path.join(tmp, "wf")
            os.makedirs(work)
            fast = os.path.join(work, "fast.pbrt")
            with open(fast, "w") as f:
                f.write(vismap_scene(BUNNY, 'SurfaceIntegrator "opengl_hemicube_visibility_fast" '
                                     '"string filename" "f.vismap"', 'Film "film_noop"'))
            texel = os.path.join(work, "texel.pbrt")
            with open(texel, "w") as f:
                f.write(vismap_scene(BUNNY, 'SurfaceIntegrator "opengl_hemicube_visibility"',
                                     'Film "hemicube_vismap" "string filename" "t.vismap"'))
            n = 64 if args.quick else 256
            results["whole_face"] = {
                "frames": n,
                "fast_seconds_per_frame": per_frame_seconds(fast, work, n, repeat),
                "texel_seconds_per_frame": per_frame_seconds(texel, work, n, repeat),
            }
            shutil.rmtree(work)

        save()
        # 6. Scene loading, and peak memory of a per-vertex run over a million triangles.
        if wanted("load"):
            results["load"] = bench("load", BUNNY_SCENE, "--repeat", repeat)
        if wanted("rss"):
            work = os.path.join(tmp, "rss")
            os.makedirs(work)
            ply = os.path.join(work, "grid.ply")
            grid_ply(ply, 709)  # 2 * 708^2 = 1,002,528 triangles
            scene = os.path.join(work, "grid.pbrt")
            with open(scene, "w") as f:
                f.write(vismap_scene("grid-shape.pbrt", 'SurfaceIntegrator "visibility"',
                                     'Film "hemicube_vismap" "string filename" "g.vismap"'))
            with open(os.path.join(work, "grid-shape.pbrt"), "w") as f:
                f.write('Shape "plymesh" "string filename" "grid.ply"\n')
            rss = []
            for count in ((200, 2000) if not args.quick else (100, 400)):
                s = run_pbrt(scene, work, "0:%d" % count)
                rss.append({"frames": count, "peak_rss_bytes": s["peak_rss_bytes"],
                            "seconds": s["seconds"]})
            results["rss"] = {"triangles": 2 * 708 * 708, "ply_bytes": os.path.getsize(ply),
                              "runs": rss}
            shutil.rmtree(work)

        save()
        # 7. Output size and decoding rate, on maps written by pbrt.
        if wanted("output"):
            results["output"] = []
            for label, geometry in (("bunny", BUNNY), ("killeroo", killeroo1)):
                for camera in ("hemicube_camera", "hemicube_camera_global"):
                    work = os.path.join(tmp, "out-" + label + camera)
                    os.makedirs(work)
                    scene = os.path.join(work, "s.pbrt")
                    with open(scene, "w") as f:
                        f.write(vismap_scene(geometry, 'SurfaceIntegrator "visibility"',
                                             'Film "hemicube_vismap" "string filename" "m.vismap"',
                                             camera=camera))
                    run_pbrt(scene, work, "0:%d" % min(frames, 4000))
                    r = bench("decode", "--repeat", repeat, work)
                    r["label"] = label
                    results["output"].append(r)
                    shutil.rmtree(work)

        save()
        # 8. Bundles: every vertex of the bunny into a bundle and into per-frame files; the
        # files each layout takes, `pbrt-vismap stats` over each, the Python reader; a
        # million-vertex heightfield into one bundle, with its peak memory and open files.
        if wanted("bundles"):
            results["bundles"] = bundles(tmp, repeat)
        save()

        # 9. pbrt-bake: the bunny as a PLY file against pbrt over scenes/bunny-vertices.pbrt
        # writing nothing; its before and after pictures; a million triangles' peak memory.
        if wanted("bake"):
            results["bake"] = bake_benchmark(tmp)
        save()

        # 10. Culling in the visibility integrator: what it removes, what it could remove at
        # most (tiles whose every ray escapes) and what it costs, on one thread.
        if wanted("culling"):
            results["culling"] = culling_benchmark(tmp, killeroo1, repeat,
                                                   800 if args.quick else 8000)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    # The capture's own wall time (docs/performance.md says how long a run takes from it); a run
    # of some sections only keeps the whole capture's.
    if not only:
        results["capture_seconds"] = time.perf_counter() - started
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(results, f, indent=1)
    log("wrote", args.out)


def most_open_files(trace, prefix, cwd):
    """The most files under `prefix` (an absolute path; the log's relative paths are taken
    from cwd) that the traced process held open at once, from an
    `strace -f -e trace=openat,close` log (threads share one table of descriptors)."""
    import re
    opened = re.compile(r'^\d+ +openat\([^,]+, "([^"]*)".*\) = (\d+)$')
    unfinished = re.compile(r'^(\d+) +openat\([^,]+, "([^"]*)".*<unfinished \.\.\.>$')
    resumed = re.compile(r'^(\d+) +<\.\.\. openat resumed>.*\) = (\d+)$')
    closed = re.compile(r'^\d+ +close\((\d+)(\)| <unfinished)')
    open_now, pending, most = {}, {}, 0
    with open(trace) as f:
        for line in f:
            line = line.rstrip("\n")
            m = opened.match(line)
            if m:
                path, fd = m.group(1), int(m.group(2))
            else:
                m = unfinished.match(line)
                if m:
                    pending[m.group(1)] = m.group(2)
                    continue
                m = resumed.match(line)
                if m and m.group(1) in pending:
                    path, fd = pending.pop(m.group(1)), int(m.group(2))
                else:
                    m = closed.match(line)
                    if m:
                        open_now.pop(int(m.group(1)), None)
                    continue
            path = os.path.normpath(os.path.join(cwd, path))
            if path == prefix or path.startswith(prefix + os.sep):
                open_now[fd] = path
                most = max(most, len(open_now))
            else:
                open_now.pop(fd, None)
    return most


def watch_pbrt(args, cwd, bundle):
    """Runs pbrt under strace (openat and close only), and returns its --stats and the most
    files in `bundle` it held open at once."""
    trace = os.path.join(cwd, "trace.txt")
    r = subprocess.run(["strace", "-f", "-qq", "--seccomp-bpf", "-e", "trace=openat,close",
                        "-o", trace] + args, cwd=cwd, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise RuntimeError("pbrt failed:\n%s" % r.stderr[-3000:])
    most = most_open_files(trace, os.path.normpath(bundle), cwd)
    os.remove(trace)
    with open(os.path.join(cwd, "stats.json")) as f:
        stats = json.load(f)
    stats.pop("files_written", None)
    return stats, most


def best_time(cmd, repeat, cwd, **kw):
    best = 1e300
    for _ in range(repeat):
        start = time.perf_counter()
        r = subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                           text=True, **kw)
        if r.returncode != 0:
            raise RuntimeError("%s failed:\n%s" % (cmd, r.stderr[-3000:]))
        best = min(best, time.perf_counter() - start)
    return best


def bundles(tmp, repeat):
    import glob
    out = {}
    work = os.path.join(tmp, "bundles")
    os.makedirs(work)
    scene = os.path.join(work, "bunny.pbrt")
    with open(scene, "w") as f:
        f.write(vismap_scene(BUNNY, 'SurfaceIntegrator "visibility"',
                             'Film "hemicube_vismap" "string filename" "bunny.vismaps"'))
    bundle = os.path.join(work, "bunny.vismaps")
    stats = run_pbrt(scene, work)
    out["bunny_frames"] = stats["frames"]
    out["bunny_bundle_files"] = len(os.listdir(bundle))
    out["bunny_bundle_bytes"] = sum(os.path.getsize(os.path.join(bundle, n))
                                    for n in os.listdir(bundle))
    files = os.path.join(work, "files")
    os.makedirs(files)
    per_frame = os.path.join(files, "bunny.pbrt")
    with open(per_frame, "w") as f:
        f.write(vismap_scene(BUNNY, 'SurfaceIntegrator "visibility"',
                             'Film "hemicube_vismap" "string filename" "bunny.vismap"'))
    run_pbrt(per_frame, files)
    # Relative names: 34,834 absolute paths exceed the kernel's limit on a command line.
    names = sorted(os.path.basename(n) for n in glob.glob(os.path.join(files, "bunny.*.vismap")))
    out["bunny_per_frame_files"] = len(names)
    # One run each, interleaved, best of the repetitions: the ratio is what counts.
    vismap = os.path.join(BIN, "pbrt-vismap")
    stats_bundle = stats_files = 1e300
    for _ in range(repeat):
        stats_bundle = min(stats_bundle, best_time([vismap, "stats", "--json", bundle], 1, work))
        stats_files = min(stats_files, best_time([vismap, "stats", "--json"] + names, 1, files))
    out["stats_bundle_seconds"] = stats_bundle
    out["stats_per_frame_seconds"] = stats_files
    load = ("import sys, time; sys.path.insert(0, %r); import pbrt_vismap; "
            "t = time.perf_counter(); m = pbrt_vismap.load(%r); t1 = time.perf_counter(); "
            "m.visible_fraction(); print(t1 - t, time.perf_counter() - t1)"
            % (os.path.join(ROOT, "python"), bundle))
    seconds, fractions = [], []
    for _ in range(repeat):
        r = subprocess.run(["/usr/bin/python3", "-c", load], capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("the Python reader failed:\n%s" % r.stderr[-3000:])
        seconds.append(float(r.stdout.split()[0]))
        fractions.append(float(r.stdout.split()[1]))
    out["python_fractions_seconds"] = min(fractions)
    out["python_load_seconds"] = min(seconds)
    shutil.rmtree(work)

    # A million vertices (a 1000 x 1000 heightfield) into one bundle. 8x8 maps: memory and
    # files are what is measured, and they do not depend on the resolution.
    work = os.path.join(tmp, "million")
    os.makedirs(work)
    grid_ply(os.path.join(work, "grid.ply"), 1000)
    with open(os.path.join(work, "grid-shape.pbrt"), "w") as f:
        f.write('Shape "plymesh" "string filename" "grid.ply"\n')
    scene = os.path.join(work, "grid.pbrt")
    with open(scene, "w") as f:
        f.write(vismap_scene("grid-shape.pbrt", 'SurfaceIntegrator "visibility"',
                             'Film "hemicube_vismap" "string filename" "grid.vismaps" '
                             '"integer xresolution" 8 "integer yresolution" 8',
                             sampler_resolution=8))
    bundle = os.path.join(work, "grid.vismaps")
    stats, most_open = watch_pbrt(
        [PBRT, "--quiet", "--stats", "stats.json", "--threads", "2", scene], work, bundle)
    out["million"] = {"vertices": 1000 * 1000, "frames": stats["frames"],
                      "threads": 2, "resolution": 8,
                      "peak_rss_bytes": stats["peak_rss_bytes"],
                      "seconds": stats["seconds"], "chunk_files": len(os.listdir(bundle)),
                      "most_open_files": most_open}
    shutil.rmtree(work)
    return out


def culling_benchmark(tmp, killeroo1, repeat, frames):
    out = []
    terrain = os.path.join(ROOT, "scenes", "geometry", "terrain.pbrt")
    for label, geometry in (("bunny", BUNNY), ("killeroo", killeroo1), ("terrain", terrain)):
        for camera in ("hemicube_camera", "hemicube_camera_global"):
            row = {"label": label, "frame_type": "local" if camera == "hemicube_camera"
                   else "global", "resolution": 32}
            for cull in (False, True):
                work = os.path.join(tmp, "cull-%s-%s-%d" % (label, camera, cull))
                os.makedirs(work)
                scene = os.path.join(work, "s.pbrt")
                with open(scene, "w") as f:
                    f.write(vismap_scene(geometry, 'SurfaceIntegrator "visibility" "bool cull" '
                                         '"%s"' % ("true" if cull else "false"), 'Film "film_noop"',
                                         camera=camera, sampler_resolution=32))
                best = None
                for _ in range(repeat):
                    count = min(frames, 2304) if label == "terrain" else frames
                    s = run_pbrt(scene, work, "0:%d" % count, extra=("--threads", "1"))
                    if best is None or s["seconds"] < best["seconds"]:
                        best = s
                key = "culled" if cull else "traced"
                row[key + "_seconds"] = best["seconds"]
                row["frames"] = best["frames"]
                if cull:
                    row["rays_culled"] = best["rays_culled"]
                    row["rays_in_open_tiles"] = best["rays_in_open_tiles"]
                    row["rays_traced_culling"] = best["rays_traced"]
                else:
                    row["rays"] = best["rays_traced"]
                shutil.rmtree(work)
            out.append(row)
            log("culling", label, camera, row)
    return out


def bunny_ply(path):
    """The pbrt-v2 bunny (a trianglemesh under Translate 0 -.033 0) as a binary PLY, positions
    as pbrt computes them (the translation in double, stored as float)."""
    import re
    with open(BUNNY) as f:
        text = f.read()
    p = [float(x) for x in re.search(r'"point P"\s*\[([^\]]*)\]', text).group(1).split()]
    i = [int(x) for x in re.search(r'"integer indices"\s*\[([^\]]*)\]', text).group(1).split()]
    n, m = len(p) // 3, len(i) // 3
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                 "property float x\nproperty float y\nproperty float z\nelement face %d\n"
                 "property list uchar int vertex_indices\nend_header\n" % (n, m)).encode())
        f.write(b"".join(struct.pack("<fff", p[3 * k], p[3 * k + 1] - 0.033, p[3 * k + 2])
                         for k in range(n)))
        f.write(b"".join(struct.pack("<Biii", 3, i[3 * k], i[3 * k + 1], i[3 * k + 2])
                         for k in range(m)))


def bake_benchmark(tmp):
    out = {}
    work = os.path.join(tmp, "bake")
    os.makedirs(work)
    bake = os.path.join(BIN, "pbrt-bake")
    vismap = os.path.join(BIN, "pbrt-vismap")
    bunny = os.path.join(work, "bunny.ply")
    bunny_ply(bunny)
    # pbrt over the same vertices and maps as scenes/bunny-vertices.pbrt, writing no files.
    noop = os.path.join(work, "noop.pbrt")
    with open(noop, "w") as f:
        f.write('Film "film_noop"\nSampler "hemicube_sampler" "integer xresolution" 32 '
                '"integer yresolution" 32\nCamera "hemicube_camera"\n'
                'SurfaceIntegrator "visibility"\n'
                'Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "auto"\n'
                'WorldBegin\nInclude "%s"\nWorldEnd\n' % BUNNY)
    pbrt_seconds = bake_seconds = 1e300
    for _ in range(2):  # interleaved, best of two each
        start = time.perf_counter()
        r = subprocess.run([PBRT, "--quiet", "--stats", "noop.json", noop], cwd=work,
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("pbrt failed:\n" + r.stderr[-3000:])
        pbrt_seconds = min(pbrt_seconds, time.perf_counter() - start)
        shutil.rmtree(os.path.join(work, "bunny.vismaps"), ignore_errors=True)
        start = time.perf_counter()
        r = subprocess.run([bake, "--quiet", "--keep-maps", "bunny.vismaps", "--stats",
                            "bake.json", "bunny.ply", "-o", "bunny_ao.ply"], cwd=work,
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("pbrt-bake failed:\n" + r.stderr[-3000:])
        bake_seconds = min(bake_seconds, time.perf_counter() - start)
    with open(os.path.join(work, "bake.json")) as f:
        stats = json.load(f)
    with open(os.path.join(work, "noop.json")) as f:
        noop_rays = json.load(f)["rays_traced"]
    if noop_rays != stats["pbrt"]["rays_traced"]:  # the same work, or the ratio means nothing
        raise RuntimeError("pbrt traced %d rays, pbrt-bake's pbrt %d" %
                           (noop_rays, stats["pbrt"]["rays_traced"]))
    out["bunny_rays"] = noop_rays
    out["bunny_vertices"] = stats["bake"]["vertices"]
    out["bunny_without_frame"] = stats["bake"]["vertices_without_frame"]
    out["bunny_pbrt_noop_seconds"] = pbrt_seconds
    out["bunny_bake_seconds"] = bake_seconds
    # The pictures: the bunny plain, and with its ambient occlusion.
    images = os.path.join(ROOT, "docs", "images")
    for flag, name in (("--plain", "bake-bunny-before.png"), ("--grey", "bake-bunny-after.png")):
        r = subprocess.run([vismap, "render", "--size", "480x400", flag,
                            os.path.join(ROOT, "scenes", "bunny-vertices.pbrt"), "0",
                            os.path.join(work, "bunny.vismaps"), os.path.join(images, name)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("pbrt-vismap render failed:\n" + r.stderr[-3000:])
    shutil.rmtree(work)

    # A million triangles (the heightfield of section 6), 8x8 maps: memory is what is measured.
    work = os.path.join(tmp, "bake-grid")
    os.makedirs(work)
    grid_ply(os.path.join(work, "grid.ply"), 709)
    r = subprocess.run([bake, "--quiet", "--resolution", "8", "--stats", "bake.json",
                        "grid.ply", "-o", "grid_ao.ply"], cwd=work, capture_output=True,
                       text=True)
    if r.returncode != 0:
        raise RuntimeError("pbrt-bake failed:\n" + r.stderr[-3000:])
    with open(os.path.join(work, "bake.json")) as f:
        stats = json.load(f)
    out["grid"] = {"triangles": 2 * 708 * 708, "vertices": stats["bake"]["vertices"],
                   "resolution": 8, "seconds": stats["bake"]["seconds"],
                   "bake_peak_rss_bytes": stats["bake"]["peak_rss_bytes"],
                   "pbrt_peak_rss_bytes": stats["pbrt"]["peak_rss_bytes"]}
    shutil.rmtree(work)
    return out


def machine():
    info = {"cpus": os.cpu_count()}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    info["cpu"] = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return info


if __name__ == "__main__":
    main()
