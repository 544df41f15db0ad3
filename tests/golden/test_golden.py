#!/usr/bin/env python3
"""The maps a fixed set of runs writes, byte for byte, against the SHA-256 sums recorded in
tests/golden/maps.sha256: what a refactoring must keep identical (the default terrain, the bunny
and the killeroo in local and global frames, Embree robust and fast and the object list, the
seed's hemicube.pbrt and fastHemicube.pbrt, GL on EGL and OSMesa, exact_visibility, hemisphere
cameras, explicit frames).

    test_golden.py                 compare (ctest cli_golden); exit 1 naming what differs
    test_golden.py --record        rewrite maps.sha256 from this build's outputs
    test_golden.py --list          the runs, one a line
    test_golden.py --sums FILE     another sums file (to compare two builds)

An intended change of the maps is recorded with --record and says so in its commit. GL maps
are those of Mesa's llvmpipe (the project's machines); a GPU's driver may differ by a texel.

Environment: PBRT (the executable), PBRT_SOURCE_DIR, PBRT_SHARED_SCENES_DIR."""
import hashlib
import os
import subprocess
import sys
import tempfile

PBRT = os.environ["PBRT"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
SHARED = os.environ["PBRT_SHARED_SCENES_DIR"]
SUMS = os.path.join(SOURCE, "tests", "golden", "maps.sha256")


def vertex_scene(geometry, camera="hemicube_camera", integrator='"visibility"',
                 film='Film "hemicube_vismap" "string filename" "m.vismap" '
                      '"integer xresolution" 32 "integer yresolution" 32\n'
                      'Sampler "hemicube_sampler"\n',
                 accelerator="", orientation="auto"):
    return (film + 'Camera "%s"\nSurfaceIntegrator %s\n%s'
            'Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "%s"\n'
            'WorldBegin\nInclude "%s"\nWorldEnd\n'
            % (camera, integrator, accelerator, orientation, geometry))


TERRAIN = os.path.join(SOURCE, "scenes", "geometry", "terrain.pbrt")
BUNNY = os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt")
KILLEROO = os.path.join(SHARED, "pbrt-v2", "geometry", "killeroo.pbrt")
GL_FAST = ('Film "film_noop"\nSampler "hemicube_sampler" "integer xresolution" 1 '
           '"integer yresolution" 1\n')
HEMISPHERE = ('Film "vismap" "string filename" "m.vismap" "integer xresolution" 32 '
              '"integer yresolution" 16\nSampler "stratified" "integer xsamples" 1 '
              '"integer ysamples" 1 "bool jitter" "false"\n')

# name: (scene file or scene text, extra arguments, extra environment)
RUNS = {
    "default": ("scenes/default.pbrt", ["--frames", "0:300"], {}),
    "default-objectlist": (vertex_scene(TERRAIN, accelerator='Accelerator "objectlist"\n',
                                        orientation="file"), ["--frames", "0:30"], {}),
    "default-embree-fast": (vertex_scene(TERRAIN, orientation="file",
                                         accelerator='Accelerator "embree" "bool robust" '
                                                     '"false"\n'), ["--frames", "0:300"], {}),
    "bunny-local": ("scenes/bunny-vertices.pbrt", ["--frames", "0:200"], {}),
    "bunny-global": (vertex_scene(BUNNY, camera="hemicube_camera_global"),
                     ["--frames", "0:100"], {}),
    "killeroo-local": ("scenes/killeroo-vertices.pbrt", ["--frames", "0:200"], {}),
    "killeroo-global": (vertex_scene(KILLEROO, camera="hemicube_camera_global"),
                        ["--frames", "0:100"], {}),
    "seed-hemicube": ("scenes/hemicube.pbrt", [], {"PBRT_GL_BACKEND": "egl"}),
    "seed-fast-egl": ("scenes/fastHemicube.pbrt", [], {"PBRT_GL_BACKEND": "egl"}),
    "seed-fast-osmesa": ("scenes/fastHemicube.pbrt", [], {"PBRT_GL_BACKEND": "osmesa"}),
    "gl-bunny-local": (vertex_scene(BUNNY, film=GL_FAST,
                                    integrator='"opengl_hemicube_visibility_fast" '
                                               '"string filename" "m.vismap"'),
                       ["--frames", "0:40"], {"PBRT_GL_BACKEND": "egl"}),
    "gl-killeroo-global-osmesa": (vertex_scene(KILLEROO, film=GL_FAST,
                                               camera="hemicube_camera_global",
                                               integrator='"opengl_hemicube_visibility_fast_global" '
                                                          '"string filename" "m.vismap"'),
                                  ["--frames", "0:40"], {"PBRT_GL_BACKEND": "osmesa"}),
    "gl-terrain-per-texel": (vertex_scene(TERRAIN, integrator='"opengl_hemicube_visibility"',
                                          orientation="file"),
                             ["--frames", "0:20"], {"PBRT_GL_BACKEND": "egl"}),
    "exact-bunny": (vertex_scene(BUNNY, film=GL_FAST,
                                 integrator='"exact_visibility" "string filename" "m.vismap" '
                                            '"integer xresolution" 8 "integer yresolution" 8'),
                    ["--frames", "0:3"], {}),
    "exact-terrain-global": (vertex_scene(TERRAIN, film=GL_FAST, orientation="file",
                                          camera="hemicube_camera_global",
                                          integrator='"exact_visibility" "string filename" '
                                                     '"m.vismap" "integer xresolution" 8 '
                                                     '"integer yresolution" 8'),
                             ["--frames", "0:3"], {}),
    "hemisphere-terrain": (vertex_scene(TERRAIN, film=HEMISPHERE, camera="hemisphere_camera",
                                        orientation="file"), ["--frames", "0:50"], {}),
    "hemisphere-global-bunny": (vertex_scene(BUNNY, film=HEMISPHERE,
                                             camera="hemisphere_camera_global"),
                                ["--frames", "0:50"], {}),
}


def render(name, work):
    scene, args, env = RUNS[name]
    out = os.path.join(work, name)
    os.makedirs(out)
    if scene.endswith(".pbrt") and "\n" not in scene:
        path = os.path.join(SOURCE, scene)
    else:
        path = os.path.join(out, "scene.pbrt")
        with open(path, "w") as f:
            f.write(scene)
    r = subprocess.run([PBRT, "--quiet"] + args + [path], cwd=out, capture_output=True,
                       text=True, timeout=600, env=dict(os.environ, **env))
    if r.returncode != 0:
        raise RuntimeError("%s: pbrt exited %d: %s" % (name, r.returncode, r.stderr))
    sums = {}
    for f in sorted(os.listdir(out)):
        if f == "scene.pbrt":
            continue
        with open(os.path.join(out, f), "rb") as data:
            sums["%s/%s" % (name, f)] = hashlib.sha256(data.read()).hexdigest()
    if not sums:
        raise RuntimeError("%s: wrote no file" % name)
    return sums


def main(argv):
    global SUMS
    if "--sums" in argv:
        SUMS = argv[argv.index("--sums") + 1]
    if "--list" in argv:
        print("\n".join(RUNS))
        return 0
    sums = {}
    with tempfile.TemporaryDirectory() as work:
        for name in RUNS:
            sums.update(render(name, work))
    if "--record" in argv:
        with open(SUMS, "w") as f:
            for key in sorted(sums):
                f.write("%s  %s\n" % (sums[key], key))
        print("test_golden: recorded %d files of %d runs in %s" % (len(sums), len(RUNS), SUMS))
        return 0
    recorded = {}
    with open(SUMS) as f:
        for line in f:
            digest, key = line.split()
            recorded[key] = digest
    differing = sorted(k for k in sums if k in recorded and sums[k] != recorded[k])
    new = sorted(k for k in sums if k not in recorded)
    missing = sorted(k for k in recorded if k not in sums)
    for label, keys in [("differ", differing), ("not recorded", new), ("not written", missing)]:
        if keys:
            print("%d file(s) %s: %s%s" % (len(keys), label, ", ".join(keys[:10]),
                                          ", ..." if len(keys) > 10 else ""))
    passed = sum(1 for k in sums if recorded.get(k) == sums[k])
    failed = len(differing) + len(new) + len(missing)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
