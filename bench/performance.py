#!/usr/bin/env python3
"""The performance benchmarks: runs build/bin/pbrt-bench and build/bin/pbrt and writes
bench/results/performance.json; bench/performance_report.py turns it into docs/performance.md.

    bench/performance.py [--quick] [--full] [--out DIR]

Every figure is a ratio of two rates measured in the same process (or, for the command-line
comparisons, in back-to-back runs of this script), each the best of a few repetitions, so that
the noise of a shared machine cancels. --quick: fewer frames and repetitions (a smoke run);
--full: every vertex of the bunny and the killeroo.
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
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "performance.json"))
    args = ap.parse_args()
    for path in (BENCH, PBRT, BUNNY, KILLEROO):
        if not os.path.exists(path):
            sys.exit("performance: missing %s (build first: scripts/build.sh; scenes in "
                     "../shared/scenes)" % path)
    repeat = 1 if args.quick else 3
    frames = 800 if args.quick else (100000 if args.full else 8000)
    gl_frames = 64 if args.quick else 320
    tmp = tempfile.mkdtemp(prefix="pbrt-perf-")
    results = {"machine": machine(), "quick": args.quick, "full": args.full}
    try:
        levels = killeroo_levels(tmp, [0, 1, 2, 3])
        killeroo1 = dict(levels)[1]

        # 1, 2, 5. The software path against the bare loop and the closest-hit baker; threads;
        # the sequence's overhead (stage times of the full pipeline run).
        results["software"] = []
        for label, geometry in (("bunny", BUNNY), ("killeroo", killeroo1)):
            for global_ in (False, True):
                r = bench("software", geometry, "--frames", frames, "--threads", "2,1",
                          "--repeat", repeat, "--out", os.path.join(tmp, "sw"),
                          *(["--global"] if global_ else []))
                r["label"] = label
                results["software"].append(r)

        # 3. The GL path: optimized against a plain per-face render and readback, against the
        # triangle count; and the Embree pipeline on the same frames for the crossover.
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

        # 4. The whole-face GL integrator against the per-texel pipeline (same maps).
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

        # 6. Scene loading, and peak memory of a per-vertex run over a million triangles.
        results["load"] = bench("load", BUNNY_SCENE, "--repeat", repeat)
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

        # 7. Output size and decoding rate, on maps written by pbrt.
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
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(results, f, indent=1)
    log("wrote", args.out)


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
