#!/usr/bin/env python3
"""Where frames go and which frames run, through the real executables: frames placed on a
surface by hand (explicit positions at the bunny's vertices, on Embree and on GL, against the
rule switched off), --frames and "integer frames" ranges that select nothing or reach past the
end, and sequences in which no frame can be rendered.

Run by ctest with PBRT, PBRT_VISMAP, PBRT_SOURCE_DIR and PBRT_SHARED_SCENES_DIR set."""
import glob
import json
import os
import re
import struct
import subprocess
import tempfile
import unittest

PBRT = os.environ["PBRT"]
VISMAP = os.environ["PBRT_VISMAP"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
SHARED = os.environ["PBRT_SHARED_SCENES_DIR"]
BUNNY = os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt")


def run(args, cwd):
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=300)


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def bunny_vertices():
    """The pbrt-v2 bunny's world-space vertices (its file's Translate applied, rounded to float
    as the renderer stores them) and triangles."""
    with open(BUNNY) as f:
        text = f.read()
    translate = [float(v) for v in text.split("Translate", 1)[1].split()[:3]]

    def numbers(name, kind):
        body = text.split('"%s"' % name, 1)[1].split("[", 1)[1].split("]", 1)[0]
        return [kind(v) for v in body.split()]

    p = numbers("point P", float)
    points = [tuple(f32(f32(p[3 * i + k]) + translate[k]) for k in range(3))
              for i in range(len(p) // 3)]
    indices = numbers("integer indices", int)
    return points, [tuple(indices[3 * t:3 * t + 3]) for t in range(len(indices) // 3)]


def outward_normals(points, triangles):
    """Area-weighted vertex normals, turned outwards (the bunny's winding points in), unit;
    None for a vertex no triangle uses."""
    n = [[0.0, 0.0, 0.0] for _ in points]
    for a, b, c in triangles:
        pa, pb, pc = points[a], points[b], points[c]
        u = [pb[k] - pa[k] for k in range(3)]
        v = [pc[k] - pa[k] for k in range(3)]
        cross = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        for i in (a, b, c):
            for k in range(3):
                n[i][k] -= cross[k]
    out = []
    for v in n:
        length = sum(x * x for x in v) ** 0.5
        out.append(None if length == 0 else [x / length for x in v])
    return out


def up_for(view):
    helper = [1.0, 0.0, 0.0] if abs(view[0]) < 0.9 else [0.0, 1.0, 0.0]
    c = [view[1] * helper[2] - view[2] * helper[1], view[2] * helper[0] - view[0] * helper[2],
         view[0] * helper[1] - view[1] * helper[0]]
    length = sum(x * x for x in c) ** 0.5
    return [x / length for x in c]


def numbers_text(vectors):
    return " ".join("%.17g" % x for v in vectors for x in v)


def mean_cosine_fraction(directory):
    files = sorted(glob.glob(os.path.join(directory, "*.vismap")))
    r = subprocess.run([VISMAP, "stats", "--json"] + files, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    values = [json.loads(line)["cosine_weighted_visible_fraction"]
              for line in r.stdout.splitlines()]
    return sum(values) / len(values), len(values)


class FramesOnSurfaces(unittest.TestCase):
    """Explicit frames exactly at 150 bunny vertices, the outward normals as views: before the
    rule, Embree gave a mean cosine-weighted visible fraction far below the truth (the vertex's
    own triangles block rays at t = 0); with it Embree and GL give what frames just above the
    surface see (0.8887 on both, measured), agreeing to 1e-5."""

    def test_explicit_frames_at_bunny_vertices(self):
        points, triangles = bunny_vertices()
        normals = outward_normals(points, triangles)
        chosen = [v for v in range(0, len(points), 239) if normals[v] is not None][:150]
        self.assertEqual(len(chosen), 150)
        positions = [points[v] for v in chosen]
        views = [normals[v] for v in chosen]
        ups = [up_for(n) for n in views]
        renderer = ('Renderer "sequence_renderer" "point3 positions" [ %s ] "vector3 views" '
                    '[ %s ] "vector3 ups" [ %s ]%%s\n' %
                    (numbers_text(positions), numbers_text(views), numbers_text(ups)))
        means = {}
        with tempfile.TemporaryDirectory() as tmp:
            for name, integrator, extra in [
                    ("embree", '"visibility"', ""),
                    ("gl", '"opengl_hemicube_visibility"', ""),
                    ("embree, rule off", '"visibility"', ' "float normaloffset" 0')]:
                out = os.path.join(tmp, name.replace(", ", "_").replace(" ", "_"))
                os.mkdir(out)
                scene = os.path.join(out, "scene.pbrt")
                with open(scene, "w") as f:
                    f.write('Film "hemicube_vismap" "string filename" "b.vismap" '
                            '"integer xresolution" 32 "integer yresolution" 32\n'
                            'Sampler "hemicube_sampler"\nCamera "hemicube_camera"\n'
                            'SurfaceIntegrator %s\n' % integrator + renderer % extra +
                            'WorldBegin\nInclude "%s"\nWorldEnd\n' % BUNNY)
                r = run([PBRT, "--quiet", "--stats", "s.json", scene], out)
                self.assertEqual(r.returncode, 0, r.stderr)
                means[name], count = mean_cosine_fraction(out)
                self.assertEqual(count, 150)
                with open(os.path.join(out, "s.json")) as f:
                    stats = json.load(f)
                moved = int(stats.get("frames_moved_off_surfaces", -1))
                self.assertEqual(moved, 0 if "off" in name else 150, name)
        print("mean cosine-weighted visible fraction at 150 bunny vertices:", means)
        self.assertGreater(means["embree"], 0.85)
        self.assertLess(abs(means["embree"] - means["gl"]), 2e-3)
        # Without the rule the frames sit on the surface and Embree sees its own triangles
        # (0.233 measured: Python's rounding puts some eyes a hair off their vertex).
        self.assertLess(means["embree, rule off"], 0.5)
        # The figures docs/accuracy.md quotes are these, to their printed digits.
        with open(os.path.join(SOURCE, "docs", "accuracy.md")) as f:
            doc = " ".join(f.read().split())
        match = re.search(r"the mean cosine-weighted visible fraction is ([0-9.]+) on Embree "
                          r"and on GL, where with the rule off \(`normaloffset 0`\) Embree gives "
                          r"([0-9.]+)", doc)
        self.assertIsNotNone(match, "docs/accuracy.md no longer states the bunny figures")
        self.assertLess(abs(float(match.group(1)) - means["embree"]), 5e-5, "docs are stale")
        self.assertLess(abs(float(match.group(2)) - means["embree, rule off"]), 5e-4,
                        "docs are stale")

    def test_hemisphere_camera_frames_move_along_their_up(self):
        """hemisphere_camera looks around its up: a frame on the floor with up +y moves along
        +y (not along its view, which runs along the floor) and sees the whole sky."""
        with tempfile.TemporaryDirectory() as tmp:
            for extra, name in [("", "on"), (' "float normaloffset" 0', "off")]:
                with open(os.path.join(tmp, name + ".pbrt"), "w") as f:
                    f.write('Film "vismap" "string filename" "%s.vismap" '
                            '"integer xresolution" 16 "integer yresolution" 8\n'
                            'Sampler "stratified" "integer xsamples" 1 "integer ysamples" 1 '
                            '"bool jitter" "false"\nCamera "hemisphere_camera"\n'
                            'SurfaceIntegrator "visibility"\n'
                            'Renderer "sequence_renderer" "point3 positions" [ 0.5 0 0.25 ] '
                            '"vector3 views" [ 1 0 0 ] "vector3 ups" [ 0 1 0 ]%s\n'
                            'WorldBegin\nShape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] '
                            '"point P" [ -4 0 -4  4 0 -4  4 0 4  -4 0 4 ]\nWorldEnd\n'
                            % (name, extra))
                r = run([PBRT, "--quiet", name + ".pbrt"], tmp)
                self.assertEqual(r.returncode, 0, r.stderr)
            r = subprocess.run([VISMAP, "stats", "--json", "on.0.vismap", "off.0.vismap"],
                               cwd=tmp, capture_output=True, text=True, timeout=60)
            on, off = [json.loads(line) for line in r.stdout.splitlines()]
            self.assertEqual(on["position"][0], 0.5)
            self.assertGreater(on["position"][1], 0)
            self.assertEqual(on["position"][2], 0.25)
            self.assertEqual(off["position"], [0.5, 0, 0.25])
            self.assertEqual(on["visible_fraction"], 1.0)
            print("hemisphere camera on the floor: visible", on["visible_fraction"],
                  "(rule off:", off["visible_fraction"], ")")


class Manifests(unittest.TestCase):
    def test_gl_batch_time_is_in_the_frames_seconds(self):
        """The GL integrators render a batch of frames at once, before the frames' own steps:
        each frame's manifest seconds include its share of the batch (before, the frames' seconds
        left the batch out and summed to a small part of the shard's)."""
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write('Film "film_noop"\nSampler "hemicube_sampler" "integer xresolution" 1 '
                        '"integer yresolution" 1\nCamera "hemicube_camera"\n'
                        'SurfaceIntegrator "opengl_hemicube_visibility_fast" '
                        '"string filename" "g.vismap"\n'
                        'Renderer "sequence_renderer" "integer meshshape" 0\n'
                        'WorldBegin\nInclude "%s"\nWorldEnd\n' % BUNNY)
            r = run([PBRT, "--quiet", "--frames", "0:300", "--manifest", "m.txt", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            frames, shard = 0.0, None
            with open(os.path.join(tmp, "m.txt")) as f:
                for line in f:
                    fields = line.rstrip("\n").split("\t")
                    if fields[0] == "frame" and fields[2] == "rendered":
                        frames += float(fields[3])
                    elif fields[0] == "seconds":
                        shard = float(fields[1])
            print("GL frames' seconds %.3f of the shard's %.3f" % (frames, shard))
            self.assertGreater(frames, 0.5 * shard)
            self.assertLessEqual(frames, 1.01 * shard + 0.01)

    def test_lookat_along_the_floor_warns_at_the_camera(self):
        """A LookAt eye on the floor looking across it cannot be lifted off by a move along
        the view: a warning, at the Camera directive (the scene names no Renderer)."""
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write('LookAt 0 0 0  1 0 0  0 0 1\nCamera "hemicube_camera"\n'
                        'Film "hemicube_vismap" "string filename" "m.vismap" '
                        '"integer xresolution" 8 "integer yresolution" 8\n'
                        'Sampler "hemicube_sampler"\nWorldBegin\n'
                        'Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ] '
                        '"point P" [ -1 -1 0  1 -1 0  1 1 0  -1 1 0 ]\nWorldEnd\n')
            r = run([PBRT, "--quiet", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertRegex(r.stderr, r"s\.pbrt:2:1: warning: still_renderer: the camera lies "
                                       r"on a surface that its axis runs along")


FOUR_FRAMES = """Film "hemicube_vismap" "string filename" "f.vismap"
    "integer xresolution" 8 "integer yresolution" 8
Sampler "hemicube_sampler"
Camera "hemicube_camera"
SurfaceIntegrator "visibility"
Renderer "sequence_renderer"
    "point positions" [ 0 0.25 0   0.5 0.25 0   0 0.25 0.5   0.5 0.25 0.5 ]
    "vector views" [ 0 1 0  0 1 0  0 1 0  0 1 0 ]
    "vector ups" [ 0 0 1  0 0 1  0 0 1  0 0 1 ]%s
WorldBegin
Shape "trianglemesh" "integer indices" [ 0 1 2  0 2 3 ]
    "point P" [ -1 0 -1   1 0 -1   1 0 1   -1 0 1 ]
WorldEnd
"""


class FrameRanges(unittest.TestCase):
    def render(self, args, extra=""):
        tmp = tempfile.mkdtemp()
        with open(os.path.join(tmp, "s.pbrt"), "w") as f:
            f.write(FOUR_FRAMES % extra)
        r = run([PBRT, "--quiet"] + args + ["s.pbrt"], tmp)
        return r, sorted(os.path.basename(p) for p in glob.glob(os.path.join(tmp, "*.vismap")))

    def test_range_outside_the_sequence_is_a_usage_error(self):
        for frames in ["10:20", "4:", "2:2"]:
            r, files = self.render(["--frames", frames])
            self.assertEqual(r.returncode, 2, (frames, r.stderr))
            self.assertIn("selects no frame: the sequence has 4 frames (0:4)", r.stderr)
            self.assertEqual(files, [])

    def test_range_partly_outside_warns(self):
        r, files = self.render(["--frames", "2:20"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("warning", r.stderr)
        self.assertIn("frames 4:20 do not exist and only 2:4 are rendered", r.stderr)
        self.assertEqual(files, ["f.2.vismap", "f.3.vismap"])
        # An open end ("2:") is no claim about the length: no warning.
        r, files = self.render(["--frames", "2:"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("warning", r.stderr)
        self.assertEqual(files, ["f.2.vismap", "f.3.vismap"])

    def test_frames_parameter_outside_the_sequence_is_a_scene_error(self):
        r, files = self.render([], ' "integer frames" [ 10 20 ]')
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertRegex(r.stderr, r"s\.pbrt:6:\d+: error: sequence_renderer: 'integer frames' "
                                   r"\[ 10 20 \] selects no frame")
        self.assertEqual(files, [])

    def test_sequence_with_no_renderable_frame_fails(self):
        with tempfile.TemporaryDirectory() as tmp:
            # Every triangle has zero area: no vertex has a normal to orient a frame by.
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write('Film "hemicube_vismap" "string filename" "f.vismap" '
                        '"integer xresolution" 8 "integer yresolution" 8\n'
                        'Sampler "hemicube_sampler"\nCamera "hemicube_camera"\n'
                        'SurfaceIntegrator "visibility"\n'
                        'Renderer "sequence_renderer" "integer meshshape" 0\nWorldBegin\n'
                        'Shape "trianglemesh" "integer indices" [ 0 1 2 ] '
                        '"point P" [ 0 0 0  1 0 0  2 0 0 ]\nWorldEnd\n')
            r = run([PBRT, "--quiet", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("none of the 3 frames 0:3 can be rendered", r.stderr)
            self.assertEqual(glob.glob(os.path.join(tmp, "*.vismap")), [])

    def test_vismap_output_directory_is_checked_before_rendering(self):
        """A sequence into a directory that does not exist stops before its first frame, and
        --check says so too, whichever plugin writes the files."""
        whole_face = ('Film "film_noop"\nSampler "hemicube_sampler" "integer xresolution" 1 '
                      '"integer yresolution" 1\nCamera "hemicube_camera"\n'
                      'SurfaceIntegrator "%s" "string filename" "missing/f.vismap"\n')
        with tempfile.TemporaryDirectory() as tmp:
            tail = "Renderer" + (FOUR_FRAMES % "").split("Renderer", 1)[1]
            variants = {
                "film": (FOUR_FRAMES % "").replace('"f.vismap"', '"missing/f.vismap"'),
                "gl": whole_face % "opengl_hemicube_visibility_fast" + tail,
                "exact": whole_face % "exact_visibility" + tail,
            }
            for name, text in variants.items():
                with open(os.path.join(tmp, name + ".pbrt"), "w") as f:
                    f.write(text)
                for check in ([], ["--check"]):
                    r = run([PBRT, "--quiet"] + check + [name + ".pbrt"], tmp)
                    self.assertEqual(r.returncode, 1, (name, check, r.stderr))
                    self.assertRegex(r.stderr, r"%s\.pbrt:\d+:\d+: error: cannot write "
                                               r"'missing/f\.vismap': " % name)
            self.assertEqual(sorted(os.listdir(tmp)), ["exact.pbrt", "film.pbrt", "gl.pbrt"])

    def test_vismaps_are_not_written_under_an_image_extension(self):
        """--outfile k.jpg (or a filename) for a plugin that writes vismaps is refused, with
        the location, before rendering; .vismap and the seed's .dat are written."""
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write(FOUR_FRAMES % "")
            r = run([PBRT, "--quiet", "--outfile", "k.jpg", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("command line:1:", r.stderr)
            self.assertIn("cannot write 'k.jpg': it ends in '.jpg', an image format", r.stderr)
            with open(os.path.join(tmp, "t.pbrt"), "w") as f:
                f.write((FOUR_FRAMES % "").replace('"f.vismap"', '"f.exr"'))
            r = run([PBRT, "--quiet", "--check", "t.pbrt"], tmp)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertRegex(r.stderr, r"t\.pbrt:1:\d+: error: cannot write 'f\.exr'")
            self.assertEqual(sorted(os.listdir(tmp)), ["s.pbrt", "t.pbrt"])
            r = run([PBRT, "--quiet", "--outfile", "k.dat", "--frames", "0:1", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("k.0.dat", os.listdir(tmp))

    def test_film_noop_with_an_integrator_that_writes_nothing_warns(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write((FOUR_FRAMES % "").replace(
                    'Film "hemicube_vismap" "string filename" "f.vismap"\n'
                    '    "integer xresolution" 8 "integer yresolution" 8',
                    'Film "film_noop"'))
            r = run([PBRT, "--quiet", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertRegex(r.stderr, r"s\.pbrt:1:1: warning: film 'film_noop' writes nothing, "
                                       r"and surface integrator 'visibility' names no file")
            self.assertEqual(os.listdir(tmp), ["s.pbrt"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
