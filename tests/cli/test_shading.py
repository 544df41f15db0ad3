#!/usr/bin/env python3
"""The shading plugins on the real pbrt scenes of ../shared/scenes, rendered small (--spp,
--resolution): each renders, says what it does not simulate, and its image is plausible; a
visibility run over a shaded scene opens none of its texture or light files.

Run by ctest with PBRT, PBRT_SOURCE_DIR and PBRT_SHARED_SCENES_DIR set."""
import json
import os
import re
import subprocess
import tempfile
import unittest

from png_reader import read_png

PBRT = os.environ["PBRT"]
PBRT_IMAGE = os.environ["PBRT_IMAGE"]
PBRT_PRT = os.environ["PBRT_PRT"]
SHARED = os.path.abspath(os.environ["PBRT_SHARED_SCENES_DIR"])


def mean_value(rows):
    total = sum(sum(r) for r in rows)
    return total / (len(rows) * len(rows[0]))


# scene, warnings it must give, lowest plausible mean 8-bit value
SCENES = [
    ("pbrt-v2/killeroo-simple.pbrt", [], 15),
    ("pbrt-v3/killeroo-simple.pbrt", [], 15),
    ("pbrt-v4/killeroos/killeroo-simple.pbrt",
     ["material 'coateddiffuse' is approximated by 'plastic'"], 15),
    ("pbrt-v2/prt-teapot.pbrt", ["accelerator 'kdtree' is not in this build"], 15),
    ("pbrt-v2/bunny.pbrt", ["material 'measured' is not simulated; it is rendered as matte"], 40),
    ("pbrt-v2/anim-moving-reflection.pbrt",
     ["motion (ActiveTransform / TransformTimes) is not simulated"], 10),
]


def render(scene, out_dir, extra=()):
    out = os.path.join(out_dir, "out.png")
    stats = os.path.join(out_dir, "stats.json")
    args = [PBRT, "--quiet", "--spp", "4", "--resolution", "48x48", "--outfile", out,
            "--stats", stats] + list(extra) + [scene]
    r = subprocess.run(args, capture_output=True, text=True, timeout=300)
    with open(stats) as f:
        return r, out, json.load(f)


class RealScenes(unittest.TestCase):
    def test_each_renders_and_says_what_it_leaves_out(self):
        for scene, warnings, low in SCENES:
            with self.subTest(scene=scene), tempfile.TemporaryDirectory() as d:
                r, out, stats = render(os.path.join(SHARED, scene), d)
                self.assertEqual(r.returncode, 0, r.stderr)
                for w in warnings:
                    self.assertIn(w, r.stderr)
                self.assertNotIn("error", r.stderr)
                self.assertEqual(stats["shading_samples_dropped"], 0)
                width, height, rows = read_png(out)
                self.assertEqual((width, height), (48, 48))
                m = mean_value(rows)
                self.assertGreater(m, low, scene)
                self.assertLess(m, 250, scene)

    def test_directlighting_reads_the_maps_a_visibility_run_does_not(self):
        scene = os.path.join(SHARED, "pbrt-v2/anim-moving-reflection.pbrt")
        maps = ["textures/lines.exr", "textures/grace_latlong.exr"]
        with tempfile.TemporaryDirectory() as d:
            r, _, stats = render(scene, d)
            self.assertEqual(r.returncode, 0, r.stderr)
            read = "\n".join(stats["files_read"])
            for m in maps:
                self.assertIn(m, read)
            # The same scene through the visibility integrator: a wrapper names it first.
            wrapper = os.path.join(d, "visibility.pbrt")
            with open(wrapper, "w") as f:
                f.write('SurfaceIntegrator "visibility"\nInclude "%s"\n' % scene)
            r, _, stats = render(wrapper, d)
            self.assertEqual(r.returncode, 0, r.stderr)
            read = "\n".join(stats["files_read"])
            for m in maps:
                self.assertNotIn(m, read)
            self.assertIn("is kept as a description", r.stderr)

    def test_integrator_names_of_v3_and_v4_map_to_these(self):
        with tempfile.TemporaryDirectory() as d:
            scene = os.path.join(d, "s.pbrt")
            for name, expected in [("volpath", "using 'path'"), ("bdpt", "using 'path'"),
                                   ("photonmap", "using 'directlighting'"),
                                   ("pathh", "did you mean 'path'")]:
                with open(scene, "w") as f:
                    f.write('Integrator "%s"\nWorldBegin\nLightSource "point"\n'
                            'Shape "sphere"\nWorldEnd\n' % name)
                r, _, _ = render(scene, d)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIn(expected, r.stderr, name)

    def test_a_scene_with_lights_and_no_integrator_is_shaded(self):
        with tempfile.TemporaryDirectory() as d:
            scene = os.path.join(d, "s.pbrt")
            with open(scene, "w") as f:
                f.write('LookAt 0 0 -3 0 0 0 0 1 0\nCamera "perspective" "float fov" 30\n'
                        'WorldBegin\nLightSource "point" "rgb I" [5 5 5] "point3 from" [0 0 -3]\n'
                        'Material "matte" "rgb Kd" [1 0 0]\nShape "sphere"\nWorldEnd\n')
            r, out, stats = render(scene, d)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("directlighting", stats["plugins_loaded"])
            _, _, rows = read_png(out)
            centre = rows[24][24 * 3:24 * 3 + 3]
            self.assertGreater(centre[0], 100)  # red sphere, lit head-on
            self.assertEqual(centre[1], 0)
            # pbrt-v3/v4 scenes default to path tracing, as their pbrt does.
            r, _, stats = render(os.path.join(SHARED, "pbrt-v4/killeroos/killeroo-simple.pbrt"), d)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("path", stats["plugins_loaded"])
            # A vismap run keeps the visibility default whatever lights the scene has, and an
            # unknown integrator name is an error there, not a silent stand-in.
            with open(scene, "w") as f:
                f.write('Film "hemicube_vismap" "string filename" "%s/m.vismap" '
                        '"integer xresolution" 8 "integer yresolution" 8\n'
                        'Sampler "hemicube_sampler"\nCamera "hemicube_camera"\n'
                        'WorldBegin\nLightSource "point"\nShape "sphere"\nWorldEnd\n' % d)
            stats_file = os.path.join(d, "v.json")
            r = subprocess.run([PBRT, "--quiet", "--stats", stats_file, scene],
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(stats_file) as f:
                self.assertIn("visibility", json.load(f)["plugins_loaded"])
            text = open(scene).read().replace("WorldBegin", 'SurfaceIntegrator "visiblity"\nWorldBegin')
            with open(scene, "w") as f:
                f.write(text)
            r = subprocess.run([PBRT, "--quiet", scene], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("did you mean 'visibility'", r.stderr)


class ImageTool(unittest.TestCase):
    """pbrt-image, and the options that change a scene's film and sampler from the command
    line (--spp, --resolution, --outfile, --cropwindow, --sampler, --seed)."""

    def render_exr(self, d, name, extra):
        scene = os.path.join(d, "s.pbrt")
        with open(scene, "w") as f:
            f.write('LookAt 0 0 -4 0 0 0 0 1 0\nCamera "perspective" "float fov" 40\n'
                    'Film "image" "integer xresolution" 640 "integer yresolution" 480\n'
                    'Sampler "stratified"\nWorldBegin\n'
                    'LightSource "infinite" "rgb L" [1 1 1]\n'
                    'Material "matte" "rgb Kd" [0.5 0.5 0.5]\nShape "sphere"\nWorldEnd\n')
        out = os.path.join(d, name + ".exr")
        r = subprocess.run([PBRT, "--quiet", "--outfile", out] + extra + [scene],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        return out

    def diff(self, a, b, *options):
        r = subprocess.run([PBRT_IMAGE, "diff", "--json"] + list(options) + [a, b],
                           capture_output=True, text=True)
        self.assertIn(r.returncode, (0, 1), r.stderr)
        result = json.loads(r.stdout)
        self.assertEqual(r.returncode == 0, result["within_tolerance"])
        return result

    def test_error_falls_with_samples_and_diff_reports_it(self):
        with tempfile.TemporaryDirectory() as d:
            common = ["--resolution", "32x24", "--sampler", "lowdiscrepancy"]
            ref = self.render_exr(d, "ref", common + ["--spp", "256", "--seed", "3"])
            errors = [self.diff(ref, self.render_exr(d, "n%d" % n, common + ["--spp", str(n)]))
                      for n in (1, 16)]
            self.assertGreater(errors[0]["rmse"], 2 * errors[1]["rmse"])
            self.assertEqual(self.diff(ref, ref)["rmse"], 0)
            # The sphere (matte 0.5 under radiance 1) reads 0.5, the sky 1: the mean is between.
            self.assertGreater(errors[0]["reference_mean"], 0.5)
            self.assertLess(errors[0]["reference_mean"], 1.0)
            r = subprocess.run([PBRT_IMAGE, "info", ref], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("32 x 24 pixels", r.stdout)
            png = os.path.join(d, "ref.png")
            r = subprocess.run([PBRT_IMAGE, "topng", ref, png, "--exposure", "-1"],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            width, height, rows = read_png(png)
            self.assertEqual((width, height), (32, 24))
            self.assertLess(max(rows[0]), 200)  # the sky, 1 at -1 stop: sRGB(0.5) = 188

    def test_diff_exits_1_above_max_rmse_and_reads_the_pngs_pbrt_writes(self):
        with tempfile.TemporaryDirectory() as d:
            common = ["--resolution", "32x24", "--sampler", "lowdiscrepancy"]
            ref = self.render_exr(d, "ref", common + ["--spp", "64", "--seed", "3"])
            noisy = self.render_exr(d, "n1", common + ["--spp", "1"])
            # No tolerance given: the images must be identical.
            r = subprocess.run([PBRT_IMAGE, "diff", ref, noisy], capture_output=True, text=True)
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            self.assertRegex(r.stdout, r"\nabove tolerance: rmse \S+ > --max-rmse 0\n$")
            rmse = self.diff(ref, noisy)["rmse"]
            self.assertGreater(rmse, 0.01)
            within = self.diff(ref, noisy, "--max-rmse", repr(rmse * 1.01))
            self.assertTrue(within["within_tolerance"])
            self.assertEqual(within["max_rmse"], float("%.9g" % (rmse * 1.01)))
            self.assertFalse(self.diff(ref, noisy, "--max-rmse", repr(rmse * 0.99))
                             ["within_tolerance"])
            r = subprocess.run([PBRT_IMAGE, "diff", "--max-rmse", "0", ref, ref],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertIn("within tolerance: rmse 0 <= --max-rmse 0", r.stdout)
            # The PNGs pbrt writes (8-bit sRGB): decoded to linear, they match the EXR of the
            # same render clamped to [0, 1] to 8-bit rounding (half a step at 1: 0.0045), and
            # topng's PNG of that EXR exactly.
            png = os.path.join(d, "ref.png")
            r = subprocess.run([PBRT, "--quiet", "--outfile", png] + common +
                               ["--spp", "64", "--seed", "3", os.path.join(d, "s.pbrt")],
                               capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(read_png(png)[:2], (32, 24))
            against_exr = self.diff(ref, png, "--clamp", "1", "--max-rmse", "0.003")
            self.assertTrue(against_exr["within_tolerance"], against_exr)
            self.assertLess(against_exr["max_abs"], 0.0045)
            self.assertGreater(against_exr["rmse"], 0)  # 8-bit rounding
            converted = os.path.join(d, "topng.png")
            r = subprocess.run([PBRT_IMAGE, "topng", ref, converted], capture_output=True,
                               text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(self.diff(png, converted)["rmse"], 0)
            r = subprocess.run([PBRT_IMAGE, "info", png], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("32 x 24 pixels", r.stdout)
            # A PNG that is not one is named, exit 1.
            broken = os.path.join(d, "broken.png")
            with open(broken, "wb") as f:
                f.write(b"\x89PNG\r\n\x1a\n" + b"\0" * 20)
            r = subprocess.run([PBRT_IMAGE, "diff", png, broken], capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("cannot read '%s'" % broken, r.stderr)

    def test_bad_numbers_are_usage_errors_naming_the_option(self):
        # pbrt-image and pbrt-prt: the whole argument is the number, in range, or exit 2 with
        # the option and the text; the files (never opened) come after.
        cases = []
        for text in ("abc", "1x", "", "-1", "nan", "1e999"):
            cases.append(([PBRT_IMAGE, "diff", "--max-rmse", text, "a.exr", "b.exr"],
                          "--max-rmse", text))
        for text in ("0", "-1", "1x", ""):
            cases.append(([PBRT_IMAGE, "diff", "--clamp", text, "a.exr", "b.exr"], "--clamp",
                          text))
        for text in ("", "2stops", "1e5", "inf"):
            cases.append(([PBRT_IMAGE, "topng", "a.exr", "b.png", "--exposure", text],
                          "--exposure", text))
        for text in ("3x", "0", "13", "", "99999999999999999999"):
            cases.append(([PBRT_PRT, "transfer", "--sh", text, "-o", "o.prt", "a.vismap"],
                          "--sh", text))
        for text in ("0", "1.5", "99999999999999999999"):
            cases.append(([PBRT_PRT, "transfer", "--haar", "--keep", text, "-o", "o.prt",
                           "a.vismap"], "--keep", text))
        for option, values, text in (("--scale", ["-1"], "-1"), ("--scale", [""], ""),
                                     ("--rotate", ["90", "0", "0", "z"], "z"),
                                     ("--rotate", ["9o", "0", "0", "1"], "9o"),
                                     ("--wavelets", ["1.5"], "1.5"),
                                     ("--albedo", ["1", "-1", "1"], "-1"),
                                     ("--albedo", ["1", "1", "0.5x"], "0.5x")):
            cases.append(([PBRT_PRT, "relight", "a.prt", "constant", option] + values, option,
                          text))
        for args, option, text in cases:
            with self.subTest(args=args[1:]):
                r = subprocess.run(args, capture_output=True, text=True)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertRegex(r.stderr, r"%s( \w+)? needs " % re.escape(option))
                self.assertIn("not '%s'" % text, r.stderr)

    def test_cropwindow_and_mismatched_images(self):
        with tempfile.TemporaryDirectory() as d:
            full = self.render_exr(d, "full", ["--resolution", "32x24", "--spp", "4"])
            crop = self.render_exr(d, "crop", ["--resolution", "32x24", "--spp", "4",
                                               "--cropwindow", "0.25", "0.75", "0", "0.5"])
            r = subprocess.run([PBRT_IMAGE, "info", crop], capture_output=True, text=True)
            self.assertIn("16 x 12 pixels at (8, 0) of a 32 x 24 display window", r.stdout)
            r = subprocess.run([PBRT_IMAGE, "diff", full, crop], capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("is 32 x 24 but", r.stderr)
            r = subprocess.run([PBRT_IMAGE, "diff", full, os.path.join(d, "missing.exr")],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("missing.exr", r.stderr)
            for args in [[], ["bogus"], ["diff", full], ["topng", full]]:
                r = subprocess.run([PBRT_IMAGE] + args, capture_output=True, text=True)
                self.assertEqual(r.returncode, 2, args)
            for args in [["--spp", "0"], ["--resolution", "32"], ["--cropwindow", "0", "2", "0",
                                                                  "1"], ["--seed", "-1"]]:
                r = subprocess.run([PBRT] + args + [full], capture_output=True, text=True)
                self.assertEqual(r.returncode, 2, args)


class PrtTool(unittest.TestCase):
    """pbrt-prt on the vismaps of a real sequence run: the vertices of a convex mesh (a
    tetrahedron) see the whole sky, so relit by a constant environment of radiance 1 with
    albedo 1 each is exactly 1 (Haar: to the texel-centre cosine's 2e-3); damaged files and
    maps of the wrong kind are refused, naming the file."""

    def sequence(self, d, camera, size):
        scene = os.path.join(d, "tet.pbrt")
        with open(scene, "w") as f:
            f.write('Film "hemicube_vismap" "string filename" "%s/tet.vismap" '
                    '"integer xresolution" %d "integer yresolution" %d\n'
                    'Sampler "hemicube_sampler"\nCamera "%s"\n'
                    'SurfaceIntegrator "visibility"\n'
                    'Renderer "sequence_renderer" "integer meshshape" 0\nWorldBegin\n'
                    'Shape "trianglemesh" "point P" [0 0 0  1 0 0  0 1 0  0 0 1] '
                    '"integer indices" [0 2 1  0 1 3  0 3 2  1 2 3]\nWorldEnd\n'
                    % (d, size, size, camera))
        r = subprocess.run([PBRT, "--quiet", scene], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        return [os.path.join(d, "tet.%d.vismap" % i) for i in range(4)]

    def relight(self, prt, *extra):
        r = subprocess.run([PBRT_PRT, "relight", prt, "constant"] + list(extra),
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        return [json.loads(line) for line in r.stdout.splitlines()]

    def test_convex_vertices_relit_by_a_constant_sky_are_one(self):
        with tempfile.TemporaryDirectory() as d:
            maps = self.sequence(d, "hemicube_camera", 16)
            prt = os.path.join(d, "tet.prt")
            r = subprocess.run([PBRT_PRT, "transfer", "--sh", "3", "-o", prt] + maps,
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            rows = self.relight(prt)
            self.assertEqual(sorted(row["vertex"] for row in rows), [0, 1, 2, 3])
            for row in rows:
                for c in row["rgb"]:
                    self.assertAlmostEqual(c, 1.0, places=5)
            r = subprocess.run([PBRT_PRT, "info", prt], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            # The file holds the four vertices, order 3 (nine coefficients each).
            self.assertIn("basis sh order 3 (9 coefficients)", r.stdout)
            self.assertIn("vertices: 4 (indices 0 .. 3)", r.stdout)
            self.assertIn("stored values per vertex: min 9, mean 9, max 9", r.stdout)
            # Haar needs global cube maps: the local ones are refused, naming the file.
            r = subprocess.run([PBRT_PRT, "transfer", "--haar", "-o", prt] + maps,
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("tet.0.vismap", r.stderr)
            maps = self.sequence(d, "hemicube_camera_global", 16)
            r = subprocess.run([PBRT_PRT, "transfer", "--haar", "-o", prt] + maps,
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            for row in self.relight(prt):
                for c in row["rgb"]:
                    self.assertAlmostEqual(c, 1.0, delta=2e-3)  # texel-centre cosine at R 16
            with open(prt, "r+b") as f:
                f.seek(20)
                f.write(b"\xff")
            r = subprocess.run([PBRT_PRT, "info", prt], capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("tet.prt", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
