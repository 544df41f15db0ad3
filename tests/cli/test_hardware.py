#!/usr/bin/env python3
"""The hardware path, cross-checked: the OpenGL hemicube integrators (EGL and OSMesa; Mesa
llvmpipe on the project's machines, the card's driver on a GPU machine) against Embree on every per-vertex scene of scenes/ and on the shared bunny and
killeroo, at 32x32 per face: at least 99.9% of texels identical, the cosine-weighted visible
fraction within 2e-3 at every vertex, and every differing texel on an occluder silhouette.

Run by ctest with PBRT, PBRT_VISMAP and PBRT_SOURCE_DIR set."""
import json
import os
import re
import subprocess
import tempfile
import unittest

PBRT = os.environ["PBRT"]
VISMAP = os.environ["PBRT_VISMAP"]
SCENES = os.path.join(os.environ["PBRT_SOURCE_DIR"], "scenes")


def run(cmd, cwd=None, env=None):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=900,
                          env=env)


def variant(scene, tmp, name, gl, resolution=None):
    """A copy of scenes/<scene> (beside the original, so its Includes resolve) using the
    OpenGL integrator (gl) or Embree ray tracing, optionally at another resolution."""
    with open(os.path.join(SCENES, scene)) as f:
        text = f.read()
    integrator = 'SurfaceIntegrator "opengl_hemicube_visibility"' if gl else \
        'SurfaceIntegrator "visibility"'
    text = re.sub(r'SurfaceIntegrator "[a-z_]+"', integrator, text)
    text = re.sub(r'Accelerator "[a-z]+"', 'Accelerator "embree"', text)
    if resolution:
        text = re.sub(r'"integer xresolution" \[?[ \t]*512[ \t]*\]?', '"integer xresolution" %d' %
                      resolution, text)
        text = re.sub(r'"integer yresolution" \[?[ \t]*512[ \t]*\]?', '"integer yresolution" %d' %
                      resolution, text)
    path = os.path.join(SCENES, ".test-%d-%s-%s" % (os.getpid(), name, scene))
    with open(path, "w") as f:
        f.write(text)
    return path


class CrossCheck(unittest.TestCase):
    def cross_check(self, scene, frames=None, resolution=None):
        with tempfile.TemporaryDirectory() as tmp:
            out = {}
            for gl in (True, False):
                name = "gl" if gl else "rt"
                path = variant(scene, tmp, name, gl, resolution)
                try:
                    os.mkdir(os.path.join(tmp, name))
                    args = [PBRT, "--quiet", "--stats", "stats.json"]
                    if frames:
                        args += ["--frames", frames]
                    r = run(args + [path], cwd=os.path.join(tmp, name))
                    self.assertEqual(r.returncode, 0, r.stderr[-3000:])
                    with open(os.path.join(tmp, name, "stats.json")) as f:
                        out[name] = json.load(f)
                    os.remove(os.path.join(tmp, name, "stats.json"))
                finally:
                    os.remove(path)
            # The GL run traced no ray and built no accelerator; it names its renderer.
            self.assertEqual(out["gl"]["rays_traced"], 0)
            self.assertFalse(out["gl"]["accelerator_built"])
            # Whatever card renders it (llvmpipe on the project's machines, a GPU's driver where
            # one is lent) must pass the same checks; the report names it.
            renderer = out["gl"]["gl_renderer"]
            self.assertTrue(renderer.strip(), out["gl"])
            print("%s: GL renderer %s" % (os.path.basename(scene), renderer))
            self.assertEqual(out["gl"]["texels_computed"], out["rt"]["texels_computed"])
            r = run([VISMAP, "diff", "--max-texels", "1000000000", "--max-fraction-diff",
                     "2e-3", os.path.join(tmp, "gl"), os.path.join(tmp, "rt")])
            self.assertEqual(r.returncode, 0, "a vertex differs by more than 2e-3:\n" +
                             r.stdout[-3000:])
            summary = [l for l in r.stdout.splitlines() if re.match(r"\d+ frame\(s\): ", l)][-1]
            m = re.search(r"(\d+) frame\(s\): (\d+) of (\d+) texels differ \(([\d.]+)%\), "
                          r"(\d+) of them off any silhouette", summary)
            self.assertIsNotNone(m, summary)
            frames_compared, differing, total, percent, off = m.groups()
            self.assertEqual(int(frames_compared), out["rt"]["frames"])
            self.assertLessEqual(int(differing), int(total) // 1000, summary)  # >= 99.9% equal
            self.assertEqual(int(off), 0, summary)  # differences only on silhouettes
            print("[ cross-check ] %s: %s" % (scene, summary))

    def test_default_terrain(self):
        self.cross_check("default.pbrt")

    def test_seed_scene_at_32(self):
        self.cross_check("hemicube.pbrt", resolution=32)

    def test_bunny(self):
        self.cross_check("bunny-vertices.pbrt", frames="0:300")

    def test_killeroo(self):
        self.cross_check("killeroo-vertices.pbrt", frames="0:300")


class BackEnds(unittest.TestCase):
    def test_egl_and_osmesa_give_identical_maps(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = variant("default.pbrt", tmp, "backends", True)
            try:
                for backend in ("egl", "osmesa"):
                    d = os.path.join(tmp, backend)
                    os.mkdir(d)
                    env = dict(os.environ, PBRT_GL_BACKEND=backend)
                    r = run([PBRT, "--quiet", "--stats", "s.json", "--frames", "0:600", path],
                            cwd=d, env=env)
                    self.assertEqual(r.returncode, 0, r.stderr)
                    with open(os.path.join(d, "s.json")) as f:
                        self.assertTrue(json.load(f)["gl_renderer"].startswith(backend))
                    os.remove(os.path.join(d, "s.json"))
            finally:
                os.remove(path)
            r = run([VISMAP, "diff", os.path.join(tmp, "egl"), os.path.join(tmp, "osmesa")])
            self.assertEqual(r.returncode, 0, r.stdout)
            self.assertIn("600 frame(s): 0 of", r.stdout)

    def test_no_back_end_says_what_was_tried(self):
        with tempfile.TemporaryDirectory() as tmp:
            env = dict(os.environ, PBRT_GL_TEST_HIDE_EGL="1", PBRT_GL_TEST_HIDE_OSMESA="1")
            r = run([PBRT, "--quiet", os.path.join(SCENES, "hemicube.pbrt")], cwd=tmp, env=env)
            self.assertEqual(r.returncode, 1)
            self.assertIn("no OpenGL back end could start", r.stderr)
            self.assertIn("EGL", r.stderr)
            self.assertIn("OSMesa", r.stderr)
            self.assertIn("the 'visibility' integrator computes the same maps without GL",
                          r.stderr)
            self.assertEqual([f for f in os.listdir(tmp) if f.endswith(".dat")], [])

    def test_bad_backend_and_wrong_pairings(self):
        base = 'Sampler "hemicube_sampler"\nWorldBegin\nShape "sphere"\nWorldEnd\n'
        local = 'Camera "hemicube_camera"\n'
        cases = [
            (local + 'Film "hemicube_vismap"\nSurfaceIntegrator "opengl_hemicube_visibility" '
             '"string glbackend" "vulkan"\n', "'string glbackend' must be"),
            (local + 'Film "image"\n'
             'SurfaceIntegrator "opengl_hemicube_visibility_fast"\n',
             'use Film "hemicube_vismap", or "film_noop" to write the vismaps this '
             "integrator's filename and resolution name"),
            ('Camera "hemisphere_camera"\nFilm "vismap"\n'
             'SurfaceIntegrator "opengl_hemicube_visibility"\n',
             'use Camera "hemicube_camera" (a local hemicube) or "hemicube_camera_global"'),
        ]
        with tempfile.TemporaryDirectory() as tmp:
            for text, words in cases:
                with self.subTest(words=words):
                    path = os.path.join(tmp, "s.pbrt")
                    with open(path, "w") as f:
                        f.write(text + base)
                    r = run([PBRT, "--check", path], cwd=tmp)
                    self.assertEqual(r.returncode, 1, r.stderr)
                    self.assertIn(words, r.stderr)

    def test_the_frame_follows_the_camera_whatever_the_name(self):
        """The four seed names are one integrator: with a global camera the plain name renders
        the cube maps the _global name renders, and the _global name with a local camera the
        local hemicubes, byte for byte; a warning says that the camera chose."""
        terrain = os.path.join(SCENES, "geometry", "terrain.pbrt")

        def render(tmp, name, integrator, camera, fast):
            out = os.path.join(tmp, name)
            os.mkdir(out)
            film = ('Film "film_noop"\nSampler "hemicube_sampler" "integer xresolution" 1 '
                    '"integer yresolution" 1\n' if fast else
                    'Film "hemicube_vismap" "string filename" "m.vismap" '
                    '"integer xresolution" 16 "integer yresolution" 16\n'
                    'Sampler "hemicube_sampler"\n')
            params = ' "string filename" "m.vismap" "integer xresolution" 16 ' \
                     '"integer yresolution" 16' if fast else ''
            with open(os.path.join(out, "s.pbrt"), "w") as f:
                f.write(film + 'Camera "%s"\nSurfaceIntegrator "%s"%s\n'
                        'Renderer "sequence_renderer" "integer meshshape" 0 '
                        '"string orientation" "file" "integer frames" [ 0 6 ]\n'
                        'WorldBegin\nInclude "%s"\nWorldEnd\n'
                        % (camera, integrator, params, terrain))
            r = run([PBRT, "--quiet", "s.pbrt"], cwd=out)
            self.assertEqual(r.returncode, 0, r.stderr)
            maps = {}
            for f in sorted(os.listdir(out)):
                if f.endswith(".vismap"):
                    with open(os.path.join(out, f), "rb") as data:
                        maps[f] = data.read()
            self.assertEqual(len(maps), 6)
            return maps, r.stderr

        with tempfile.TemporaryDirectory() as tmp:
            for fast in (False, True):
                base = "opengl_hemicube_visibility" + ("_fast" if fast else "")
                for camera, named, other in [("hemicube_camera_global", base + "_global", base),
                                             ("hemicube_camera", base, base + "_global")]:
                    with self.subTest(camera=camera, name=other):
                        want, quiet = render(tmp, "a-%s-%s" % (fast, camera), named, camera, fast)
                        got, said = render(tmp, "b-%s-%s" % (fast, camera), other, camera, fast)
                        self.assertEqual(got, want)
                        self.assertNotIn("the frame follows the camera", quiet)
                        self.assertIn("the frame follows the camera", said)


if __name__ == "__main__":
    unittest.main(verbosity=2)
