#!/usr/bin/env python3
"""The pbrt command line: options, exit statuses, error format, --check on the real scenes,
--stats, the progress bar, and that docs/plugins.md matches the plugin tables.

Run by ctest with PBRT (the executable), PBRT_SOURCE_DIR and PBRT_SHARED_SCENES_DIR set."""
import json
import os
import pty
import re
import subprocess
import sys
import tempfile
import unittest

PBRT = os.environ["PBRT"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
SHARED = os.environ["PBRT_SHARED_SCENES_DIR"]

REAL_SCENES = [
    "pbrt-v2/killeroo-simple.pbrt",
    "pbrt-v2/bunny.pbrt",
    "pbrt-v2/prt-teapot.pbrt",
    "pbrt-v2/anim-moving-reflection.pbrt",
    "pbrt-v3/killeroo-simple.pbrt",
    "pbrt-v4/killeroos/killeroo-simple.pbrt",
]

SMALL_SCENE = """LookAt 0 0 0  0 0 1  0 1 0
Camera "perspective" "float fov" 90
Film "image" "integer xresolution" 16 "integer yresolution" 16 "string filename" "out.exr"
Sampler "stratified" "integer xsamples" 1 "integer ysamples" 1
WorldBegin
Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-1 -1 3  1 -1 3  0 1 3]
WorldEnd
"""


def run(args, cwd=None, env=None):
    return subprocess.run([PBRT] + args, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=120)


class Options(unittest.TestCase):
    def test_help_and_version(self):
        r = run(["--help"])
        self.assertEqual(r.returncode, 0)
        self.assertIn("usage: pbrt", r.stdout)
        for option in ["--check", "--list-plugins", "--describe", "--threads", "--quiet",
                       "--stats"]:
            self.assertIn(option, r.stdout)
        r = run(["--version"])
        self.assertEqual(r.returncode, 0)
        self.assertRegex(r.stdout, r"pbrt \d+\.\d+\.\d+ \(plugin ABI \d+\)")

    def test_usage_errors_exit_2(self):
        for args in [[], ["--bogus"], ["--threads"], ["--threads", "0"], ["--threads", "x"],
                     ["--stats"]]:
            r = run(args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn("pbrt: error:", r.stderr)

    def test_list_and_describe(self):
        r = run(["--list-plugins"])
        self.assertEqual(r.returncode, 0)
        for name in ["random", "stratified", "perspective", "orthographic", "environment",
                     "image", "objectlist", "embree", "visibility", "still_renderer"]:
            self.assertRegex(r.stdout, r"(?m)^  " + name + r"\s")
        r = run(["--describe", "image"])
        self.assertEqual(r.returncode, 0)
        self.assertIn('"integer xresolution"  default 640', r.stdout)
        r = run(["--describe", "embre"])
        self.assertEqual(r.returncode, 2)
        self.assertIn("did you mean 'embree'", r.stderr)

    def test_plugin_reference_is_current(self):
        r = run(["--plugin-reference"])
        self.assertEqual(r.returncode, 0)
        with open(os.path.join(SOURCE, "docs", "plugins.md")) as f:
            self.assertEqual(f.read(), r.stdout,
                             "docs/plugins.md is stale: run scripts/update-plugin-docs.sh")


class RealScenes(unittest.TestCase):
    def test_check_every_real_scene(self):
        for scene in REAL_SCENES:
            with self.subTest(scene=scene):
                with tempfile.TemporaryDirectory() as tmp:
                    stats = os.path.join(tmp, "stats.json")
                    r = run(["--check", "--stats", stats, os.path.join(SHARED, scene)], cwd=tmp)
                    self.assertEqual(r.returncode, 0, r.stderr[-2000:])
                    self.assertIn(": OK (", r.stdout)
                    with open(stats) as f:
                        s = json.load(f)
                    self.assertFalse(s["accelerator_built"])
                    self.assertEqual(s["rays_traced"], 0)
                    self.assertEqual(s["frames"], 0)
                    self.assertEqual(os.listdir(tmp), ["stats.json"], "--check wrote output")

    def test_killeroo_reads_its_include_and_reports_files(self):
        with tempfile.TemporaryDirectory() as tmp:
            stats = os.path.join(tmp, "s.json")
            scene = os.path.join(SHARED, "pbrt-v2/killeroo-simple.pbrt")
            r = run(["--check", "--quiet", "--stats", stats, scene], cwd=tmp)
            self.assertEqual(r.returncode, 0)
            with open(stats) as f:
                s = json.load(f)
            self.assertEqual(s["files_read"][0], os.path.normpath(scene))
            self.assertTrue(s["files_read"][1].endswith("geometry/killeroo.pbrt"))
            # A visibility check never opens texture or BRDF files.
            self.assertEqual(len(s["files_read"]), 2)


class Rendering(unittest.TestCase):
    def write_scene(self, tmp, text, name="scene.pbrt"):
        path = os.path.join(tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_render_writes_output_and_stats(self):
        with tempfile.TemporaryDirectory() as tmp:
            scene = self.write_scene(tmp, SMALL_SCENE)
            stats = os.path.join(tmp, "stats.json")
            r = run(["--stats", stats, "--threads", "2", scene], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("pbrt: wrote out.exr", r.stdout)
            self.assertTrue(os.path.getsize(os.path.join(tmp, "out.exr")) > 0)
            with open(stats) as f:
                s = json.load(f)
            for key in ["plugins_loaded", "rays_traced", "texels_computed", "faces_rendered",
                        "accelerator_built", "frames", "files_read", "seconds"]:
                self.assertIn(key, s)
            self.assertEqual(s["rays_traced"], 256)
            self.assertEqual(s["texels_computed"], 256)
            self.assertEqual(s["frames"], 1)
            self.assertTrue(s["accelerator_built"])
            self.assertEqual(sorted(s["plugins_loaded"]),
                             sorted(["image", "stratified", "perspective", "visibility",
                                     "still_renderer", "embree"]))
            # Nothing on stderr: no warnings, and no progress bar without a terminal.
            self.assertEqual(r.stderr, "")

    def test_progress_bar_on_a_terminal(self):
        with tempfile.TemporaryDirectory() as tmp:
            scene = self.write_scene(tmp, SMALL_SCENE)
            master, slave = pty.openpty()
            p = subprocess.Popen([PBRT, scene], cwd=tmp, stdout=subprocess.PIPE, stderr=slave)
            os.close(slave)
            out = b""
            while True:
                try:
                    chunk = os.read(master, 4096)
                except OSError:
                    break
                if not chunk:
                    break
                out += chunk
            p.wait(timeout=60)
            os.close(master)
            self.assertEqual(p.returncode, 0)
            text = out.decode()
            self.assertIn("Rendering [", text)
            self.assertIn("100%", text)
            self.assertRegex(text, r"/s (ETA|took) ")
            # --quiet draws nothing even on a terminal.
            master, slave = pty.openpty()
            p = subprocess.Popen([PBRT, "--quiet", scene], cwd=tmp, stdout=subprocess.PIPE,
                                 stderr=slave)
            os.close(slave)
            p.wait(timeout=60)
            try:
                rest = os.read(master, 4096)
            except OSError:
                rest = b""
            os.close(master)
            self.assertNotIn(b"Rendering", rest)

    def test_scene_errors_exit_1_with_location_and_caret(self):
        cases = [
            ("Camera \"perspective\"\nWorlBegin\n", 2, 1, "unknown directive 'WorlBegin'"),
            ("Film \"image\" \"integer xresolution\" [1.5]\n", 1, None, "integer"),
            ("Film \"image\" \"string filename\" \"abc\n", 1, 32, "unterminated string"),
            ("Include \"missing.pbrt\"\n", 1, 1, "missing.pbrt"),
            ("Film \"still_renderer\"\n", 1, 1, "Renderer directive"),
            ("WorldBegin\nShape \"trianglemesh\" \"integer indices\" [0 1 5] "
             "\"point P\" [0 0 0 1 0 0 0 1 0]\n", 2, None, "only 3 vertices"),
            ("WorldBegin\nShape \"trianglemesh\" \"point P\" [0 0 0 1 0 0 0 1e999 0]\n", 2, 22,
             "not finite"),
            ("Translate 1e999 0 0\n", 1, 1, "non-finite"),
        ]
        with tempfile.TemporaryDirectory() as tmp:
            for text, line, col, words in cases:
                with self.subTest(text=text):
                    scene = self.write_scene(tmp, text, "bad.pbrt")
                    r = run([scene], cwd=tmp)
                    self.assertEqual(r.returncode, 1, r.stderr)
                    first = r.stderr.splitlines()[0]
                    pattern = re.escape(scene) + ":" + str(line) + ":" + (
                        str(col) if col else r"\d+") + ": error: "
                    self.assertRegex(first, pattern)
                    self.assertIn(words, r.stderr)
                    lines = r.stderr.splitlines()
                    self.assertGreaterEqual(len(lines), 3, r.stderr)
                    caret = lines[2]
                    self.assertEqual(caret.strip(), "^")
            r = run([os.path.join(tmp, "does-not-exist.pbrt")], cwd=tmp)
            self.assertEqual(r.returncode, 1)
            self.assertIn("does-not-exist.pbrt", r.stderr)

    def test_unused_parameter_is_warned(self):
        with tempfile.TemporaryDirectory() as tmp:
            scene = self.write_scene(tmp, SMALL_SCENE.replace(
                'Camera "perspective"', 'Camera "perspective" "float fob" 3'))
            r = run([scene], cwd=tmp)
            self.assertEqual(r.returncode, 0)
            self.assertIn(":2:22: warning: parameter 'float fob' is not used by camera "
                          "'perspective'; did you mean 'fov'?", r.stderr)


# A whole-face integrator (it writes the vismaps itself) with film_noop, as the seed's
# fastHemicube.pbrt: @INTEGRATOR@ and @PARAMS@ are filled in.
WHOLE_FACE_SCENE = """Film "film_noop"
Sampler "hemicube_sampler" "integer xresolution" 1 "integer yresolution" 1
Camera "hemicube_camera"
SurfaceIntegrator "@INTEGRATOR@" @PARAMS@
WorldBegin
Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-1 -1 1  1 -1 1  0 1 1]
WorldEnd
"""
WHOLE_FACE_INTEGRATORS = ["exact_visibility", "opengl_hemicube_visibility_fast",
                          "opengl_hemicube_visibility_fast_global"]


def whole_face_scene(integrator, params=""):
    camera = "hemicube_camera_global" if integrator.endswith("_global") else "hemicube_camera"
    return (WHOLE_FACE_SCENE.replace("@INTEGRATOR@", integrator).replace("@PARAMS@", params)
            .replace('"hemicube_camera"', '"%s"' % camera))


class NothingSilentlyIgnored(unittest.TestCase):
    """Issue 17: a misspelt shape, an output setting nothing uses and an output file that cannot
    be written stop the run (and --check) with a message, instead of a run that exits 0 having
    done something else."""

    def write_scene(self, tmp, text, name="scene.pbrt"):
        path = os.path.join(tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def assertRefused(self, args, tmp, status, pattern, words):
        """The run and --check both exit with status, the first line matching pattern, words
        in the message, and nothing written."""
        for check in ([], ["--check"]):
            with self.subTest(args=args, check=check):
                before = sorted(os.listdir(tmp))
                r = run(check + args, cwd=tmp)
                self.assertEqual(r.returncode, status, r.stderr)
                self.assertRegex(r.stderr.splitlines()[0], pattern)
                self.assertIn(words, r.stderr)
                self.assertEqual(sorted(os.listdir(tmp)), before)

    def test_unknown_shape_is_an_error_with_a_suggestion(self):
        with tempfile.TemporaryDirectory() as tmp:
            scene = self.write_scene(tmp, SMALL_SCENE.replace('"trianglemesh"', '"trianglemsh"'))
            self.assertRefused([scene], tmp, 1, re.escape(scene) + r":6:1: error: ",
                               "unknown shape 'trianglemsh'; did you mean 'trianglemesh'?")
            # A pbrt shape this build does not render stays a warning that says so.
            scene = self.write_scene(tmp, SMALL_SCENE.replace(
                "WorldEnd", 'Shape "hyperboloid"\nWorldEnd'), "hyperboloid.pbrt")
            r = run(["--check", scene], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn(":7:1: warning: shape 'hyperboloid' is not supported by this build; "
                          "it is kept as a description and not rendered", r.stderr)

    def test_outfile_and_resolution_take_effect_with_whole_face_integrators(self):
        for integrator in WHOLE_FACE_INTEGRATORS:
            with self.subTest(integrator=integrator), tempfile.TemporaryDirectory() as tmp:
                given = self.write_scene(tmp, whole_face_scene(
                    integrator, '"string filename" "given.vismap" "integer xresolution" 16 '
                    '"integer yresolution" 16'), "given.pbrt")
                r = run(["--quiet", given], cwd=tmp)
                self.assertEqual(r.returncode, 0, r.stderr)
                # The same maps, named and sized from the command line instead: byte-identical.
                plain = self.write_scene(tmp, whole_face_scene(integrator), "plain.pbrt")
                r = run(["--outfile", "cli.vismap", "--resolution", "16x16", plain], cwd=tmp)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIn("pbrt: wrote cli.vismap", r.stdout)
                self.assertEqual(sorted(f for f in os.listdir(tmp) if f.endswith(".vismap")),
                                 ["cli.vismap", "given.vismap"])
                with open(os.path.join(tmp, "given.vismap"), "rb") as a, \
                        open(os.path.join(tmp, "cli.vismap"), "rb") as b:
                    self.assertEqual(a.read(), b.read())
                # Faces are square: the integrator's own check, pointing at the option.
                r = run(["--check", "--resolution", "16x8", plain], cwd=tmp)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertRegex(r.stderr, r"^command line:1:\d+: error: --resolution 16x8: hemicube faces are "
                                           r"square")
                shown, caret = r.stderr.splitlines()[1:3]  # the command line, a caret under
                self.assertEqual(caret.index("^"), shown.index("--resolution"), r.stderr)

    def test_film_noop_refuses_output_parameters_naming_the_integrators(self):
        with tempfile.TemporaryDirectory() as tmp:
            for name, value in [("string filename", '"out.vismap"'),
                                ("integer xresolution", "64"), ("integer yresolution", "64")]:
                text = whole_face_scene("exact_visibility").replace(
                    'Film "film_noop"', 'Film "film_noop" "%s" %s' % (name, value))
                scene = self.write_scene(tmp, text)
                self.assertRefused(
                    [scene], tmp, 1, re.escape(scene) + r":1:18: error: ",
                    "film 'film_noop' writes nothing, so its '%s' would be ignored; surface "
                    "integrator 'exact_visibility' names the files: give it \"%s\"" %
                    (name, name))

    def test_outfile_and_resolution_that_nothing_would_use_are_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            # film_noop with an integrator that writes no file of its own.
            scene = self.write_scene(tmp, whole_face_scene("exact_visibility").replace(
                '"exact_visibility"', '"visibility"'))
            for flag, value in [("--outfile", "x.vismap"), ("--resolution", "16x16")]:
                self.assertRefused([flag, value, scene], tmp, 2, r"^pbrt: error: ",
                                   flag + " would be ignored: film 'film_noop' writes no file, "
                                   "and surface integrator 'visibility' names none itself")

    def test_image_extension_chooses_the_format_or_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            scene = self.write_scene(tmp, SMALL_SCENE)
            for name, magic in [("k.png", b"\x89PNG"), ("k.PNG", b"\x89PNG"),
                                ("k.exr", b"\x76\x2f\x31\x01")]:
                r = run(["--quiet", "--outfile", name, scene], cwd=tmp)
                self.assertEqual(r.returncode, 0, r.stderr)
                with open(os.path.join(tmp, name), "rb") as f:
                    self.assertEqual(f.read(4), magic, name)
                os.remove(os.path.join(tmp, name))
            for name, why in [("k.jpg", "it ends in '.jpg'"), ("k", "it has no extension")]:
                self.assertRefused(
                    ["--outfile", name, scene], tmp, 2, r"^command line:1:\d+: error: ",
                    "cannot write '%s': %s; images are written as OpenEXR (.exr) or PNG (.png)"
                    % (name, why))
            # The film's own filename: a scene error at the parameter.
            scene = self.write_scene(tmp, SMALL_SCENE.replace('"out.exr"', '"out.tga"'))
            self.assertRefused([scene], tmp, 1, re.escape(scene) + r":3:64: error: ",
                               "cannot write 'out.tga': it ends in '.tga'")

    def test_unwritable_image_directory_is_found_before_rendering(self):
        with tempfile.TemporaryDirectory() as tmp:
            big = SMALL_SCENE.replace("16", "2048")  # seconds of rendering, were it rendered
            scene = self.write_scene(tmp, big.replace('"out.exr"', '"no/such/dir/out.exr"'))
            stats = os.path.join(tmp, "stats.json")
            r = run(["--stats", stats, scene], cwd=tmp)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn(":3:68: error: cannot write 'no/such/dir/out.exr': the directory "
                          "'no/such/dir' does not exist", r.stderr)
            with open(stats) as f:
                self.assertEqual(json.load(f)["rays_traced"], 0)  # nothing was rendered
            os.remove(stats)
            self.assertRefused([scene], tmp, 1, re.escape(scene) + r":3:68: error: ",
                               "the directory 'no/such/dir' does not exist")
            # A file where the directory should be, and --outfile into a missing directory.
            self.write_scene(tmp, "", "afile")
            self.assertRefused(["--outfile", "afile/out.png", scene], tmp, 2,
                               r"^command line:1:\d+: error: ", "'afile' is not a directory")
            self.assertRefused(["--outfile", "gone/out.png", scene], tmp, 2,
                               r"^command line:1:\d+: error: ",
                               "the directory 'gone' does not exist")

if __name__ == "__main__":
    unittest.main(verbosity=2)
