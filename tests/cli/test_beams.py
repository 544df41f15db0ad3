#!/usr/bin/env python3
"""Whole faces through the film: the OpenGL and exact integrators hand the film beam samples
(whole faces of texel values), and the film is the only writer of frame files. Through the real
executables: the film's filename and resolution take effect with every integrator; the seed's
film_noop pairing writes, from the integrator's own settings, byte for byte what the film
writes from the same settings; exact_visibility's frames are coverage maps either way; no
sampler is needed; settings that would be ignored are refused or warned; --resume judges the
film's files and ends byte-identical to a run in one go.

Run by ctest with PBRT, PBRT_VISMAP and PBRT_SOURCE_DIR set."""
import json
import os
import subprocess
import tempfile
import unittest

PBRT = os.environ["PBRT"]
VISMAP = os.environ["PBRT_VISMAP"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
TERRAIN = os.path.join(SOURCE, "scenes", "geometry", "terrain.pbrt")
WHOLE_FACE = ["opengl_hemicube_visibility", "opengl_hemicube_visibility_fast",
              "exact_visibility"]
FRAMES = 4


def run(args, cwd):
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=300)


def scene(film, integrator, sampler="", camera="hemicube_camera"):
    return ('%s\n%sCamera "%s"\nSurfaceIntegrator %s\n'
            'Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "file" '
            '"integer frames" [ 0 %d ]\nWorldBegin\nInclude "%s"\nWorldEnd\n'
            % (film, sampler, camera, integrator, FRAMES, TERRAIN))


def render(tmp, name, text, extra=()):
    out = os.path.join(tmp, name)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "s.pbrt"), "w") as f:
        f.write(text)
    r = run([PBRT, "--quiet", "--stats", "stats.json"] + list(extra) + ["s.pbrt"], out)
    return out, r


def vismaps(out):
    maps = {}
    for f in sorted(os.listdir(out)):
        if f.endswith(".vismap"):
            with open(os.path.join(out, f), "rb") as data:
                maps[f] = data.read()
    return maps


def info(path):
    r = run([VISMAP, "info", path], os.path.dirname(path))
    assert r.returncode == 0, r.stderr
    return r.stdout


FILM16 = ('Film "hemicube_vismap" "string filename" "film.vismap" "integer xresolution" 16 '
          '"integer yresolution" 16')
NOOP = 'Film "film_noop"'
OWN16 = '"string filename" "film.vismap" "integer xresolution" 16 "integer yresolution" 16'


class FilmSettings(unittest.TestCase):
    def test_the_films_filename_and_resolution_take_effect_with_every_integrator(self):
        """Each whole-face integrator with hemicube_vismap at 16 texels writes film.<frame>.vismap
        at 16 x 16, and the seed's pairing (film_noop, the integrator's own settings) writes
        the same bytes."""
        with tempfile.TemporaryDirectory() as tmp:
            for integrator in WHOLE_FACE:
                with self.subTest(integrator=integrator):
                    out, r = render(tmp, integrator + "-film", scene(FILM16, '"%s"' % integrator))
                    self.assertEqual(r.returncode, 0, r.stderr)
                    self.assertEqual(r.stderr, "")
                    maps = vismaps(out)
                    self.assertEqual(sorted(maps),
                                     ["film.%d.vismap" % k for k in range(FRAMES)])
                    text = info(os.path.join(out, "film.0.vismap"))
                    self.assertIn("16x16 x 5 face(s)", text)
                    exact = integrator == "exact_visibility"
                    self.assertIn("coverage-float" if exact else "binary-rle", text)
                    if exact:
                        self.assertIn("exact visible fraction", text)
                    if integrator == "opengl_hemicube_visibility":
                        continue  # it has no settings of its own
                    noop, r = render(tmp, integrator + "-noop",
                                     scene(NOOP, '"%s" %s' % (integrator, OWN16)))
                    self.assertEqual(r.returncode, 0, r.stderr)
                    self.assertEqual(vismaps(noop), maps)

    def test_outfile_and_resolution_reach_the_film(self):
        """--outfile and --resolution set the film's settings, which the integrator follows."""
        with tempfile.TemporaryDirectory() as tmp:
            out, r = render(tmp, "flags", scene(FILM16, '"exact_visibility"'),
                            ["--outfile", "flag.vismap", "--resolution", "8x8"])
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(sorted(vismaps(out)), ["flag.%d.vismap" % k for k in range(FRAMES)])
            self.assertIn("8x8 x 5 face(s)", info(os.path.join(out, "flag.2.vismap")))

    def test_integrator_settings_beside_a_film_that_writes_are_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            for integrator in ("opengl_hemicube_visibility_fast", "exact_visibility"):
                with self.subTest(integrator=integrator):
                    out, r = render(tmp, integrator, scene(
                        FILM16, '"%s" "integer xresolution" 8' % integrator))
                    self.assertEqual(r.returncode, 1, r.stderr)
                    self.assertIn("s.pbrt:3:", r.stderr)
                    self.assertIn("'integer xresolution' names the vismaps only with Film "
                                  "\"film_noop\"; film 'hemicube_vismap' writes them from its "
                                  "own 'integer xresolution'", r.stderr)
                    self.assertEqual(vismaps(out), {})

    def test_no_sampler_is_needed_and_one_with_settings_is_warned(self):
        with tempfile.TemporaryDirectory() as tmp:
            # The seed's 1x1 hemicube_sampler is accepted as written, silently.
            out, r = render(tmp, "seed", scene(
                FILM16, '"exact_visibility"',
                'Sampler "hemicube_sampler" "integer xresolution" 1 "integer yresolution" 1\n'))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stderr, "")
            want = vismaps(out)
            out, r = render(tmp, "stratified", scene(
                FILM16, '"exact_visibility"', 'Sampler "stratified" "integer xsamples" 4\n'))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("s.pbrt:2:", r.stderr)
            self.assertIn("warning: sampler 'stratified' is not used: surface integrator "
                          "'exact_visibility' renders whole faces (beam samples), so "
                          "'integer xsamples' has no effect", r.stderr)
            self.assertEqual(vismaps(out), want)

    def test_per_texel_gl_with_film_noop_is_refused(self):
        """opengl_hemicube_visibility names no file of its own: with film_noop nothing would be
        written, and the pairing says what to use."""
        with tempfile.TemporaryDirectory() as tmp:
            out, r = render(tmp, "noop", scene(NOOP, '"opengl_hemicube_visibility"'))
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("needs a film that provides 'beam-samples', but film 'film_noop' "
                          "does not", r.stderr)


class Resume(unittest.TestCase):
    def test_resume_judges_the_films_files(self):
        """exact_visibility and the fast GL integrator through the film: a resumed run renders
        only the frames whose files are missing or not whole, and ends byte-identical."""
        for integrator, film in (("exact_visibility", FILM16),
                                 ("opengl_hemicube_visibility_fast %s" % OWN16, NOOP)):
            with self.subTest(integrator=integrator.split()[0]), \
                    tempfile.TemporaryDirectory() as tmp:
                text = scene(film, '"%s"' % integrator.split()[0] +
                             integrator[len(integrator.split()[0]):])
                out, r = render(tmp, "run", text)
                self.assertEqual(r.returncode, 0, r.stderr)
                whole = vismaps(out)
                os.remove(os.path.join(out, "film.1.vismap"))
                with open(os.path.join(out, "film.3.vismap"), "r+b") as f:
                    f.truncate(40)
                r = run([PBRT, "--quiet", "--resume", "--stats", "stats.json", "s.pbrt"], out)
                self.assertEqual(r.returncode, 0, r.stderr)
                with open(os.path.join(out, "stats.json")) as f:
                    stats = json.load(f)
                self.assertEqual(stats["frames"], 2)
                self.assertEqual(vismaps(out), whole)


if __name__ == "__main__":
    unittest.main(verbosity=2)
