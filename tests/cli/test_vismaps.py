#!/usr/bin/env python3
"""Per-vertex vismap runs through the real executables: the bundled scenes, --frames, thread
counts, and every pbrt-vismap command (including bad files, which must fail cleanly).

Run by ctest with PBRT, PBRT_VISMAP, PBRT_SOURCE_DIR and PBRT_SHARED_SCENES_DIR set."""
import filecmp
import json
import os
import shutil
import struct
import subprocess
import tempfile
import unittest

PBRT = os.environ["PBRT"]
VISMAP = os.environ["PBRT_VISMAP"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
SCENES = os.path.join(SOURCE, "scenes")


def run(cmd, cwd=None):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=600)


class DefaultScene(unittest.TestCase):
    """scenes/default.pbrt: a local 32x32 hemicube at each of the terrain's 2304 vertices."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.full = os.path.join(cls.tmp, "full")
        os.mkdir(cls.full)
        r = run([PBRT, "--quiet", "--stats", "stats.json", os.path.join(SCENES, "default.pbrt")],
                cwd=cls.full)
        assert r.returncode == 0, r.stderr
        with open(os.path.join(cls.full, "stats.json")) as f:
            cls.stats = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_one_file_per_vertex_and_only_the_upper_hemicube(self):
        files = [f for f in os.listdir(self.full) if f.endswith(".vismap")]
        self.assertEqual(len(files), 2304)
        self.assertIn("default.0.vismap", files)
        self.assertIn("default.2303.vismap", files)
        s = self.stats
        self.assertEqual(s["frames"], 2304)
        self.assertEqual(s["faces_rendered"], 5 * 2304)            # -Z never computed
        self.assertEqual(s["texels_computed"], 3 * 32 * 32 * 2304)  # top + 4 half faces
        self.assertEqual(s["rays_traced"], s["texels_computed"])
        self.assertTrue(s["accelerator_built"])
        # A terrain sees some of its sky blocked, never all of it.
        self.assertGreater(s["rays_blocked"], 0)
        self.assertLess(s["rays_blocked"], s["rays_traced"])
        # Where the time went; tracing dominates, every stage ran.
        stages = s["stage_seconds"]
        self.assertEqual(sorted(stages), sorted(["placement", "ray_generation", "visibility",
                                                 "film", "file_io"]))
        for name, seconds in stages.items():
            self.assertGreater(seconds, 0, name)
        self.assertGreater(stages["visibility"], stages["placement"])
        self.assertGreater(s["peak_rss_bytes"], 1 << 20)
        # Written in place atomically: no temporary file is left beside the maps.
        self.assertEqual([f for f in os.listdir(self.full) if ".tmp" in f], [])

    def test_frame_range_gives_the_same_bytes(self):
        part = os.path.join(self.tmp, "part")
        os.mkdir(part)
        r = run([PBRT, "--quiet", "--frames", "100:120", os.path.join(SCENES, "default.pbrt")],
                cwd=part)
        self.assertEqual(r.returncode, 0, r.stderr)
        files = sorted(os.listdir(part))
        self.assertEqual(files, sorted("default.%d.vismap" % i for i in range(100, 120)))
        for f in files:
            self.assertTrue(filecmp.cmp(os.path.join(part, f), os.path.join(self.full, f),
                                        shallow=False), f)

    def test_thread_count_does_not_change_the_bytes(self):
        one = os.path.join(self.tmp, "one")
        os.mkdir(one)
        r = run([PBRT, "--quiet", "--threads", "1", "--frames", "0:300",
                 os.path.join(SCENES, "default.pbrt")], cwd=one)
        self.assertEqual(r.returncode, 0, r.stderr)
        for i in range(300):
            f = "default.%d.vismap" % i
            self.assertTrue(filecmp.cmp(os.path.join(one, f), os.path.join(self.full, f),
                                        shallow=False), f)

    def test_stats_json(self):
        files = [os.path.join(self.full, "default.%d.vismap" % i) for i in (0, 1000, 1810)]
        r = run([VISMAP, "stats", "--json"] + files)
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = [json.loads(l) for l in r.stdout.splitlines()]
        self.assertEqual(len(lines), 3)
        for line, path in zip(lines, files):
            self.assertEqual(line["file"], path)
            self.assertEqual(line["frame_type"], "local")
            self.assertEqual(line["resolution"], [32, 32])
            for key in ["visible_fraction", "cosine_weighted_visible_fraction"]:
                self.assertGreaterEqual(line[key], 0)
                self.assertLessEqual(line[key], 1 + 1e-12)
        # The crater vertex sees less sky than the flat corner.
        self.assertLess(lines[2]["cosine_weighted_visible_fraction"],
                        lines[0]["cosine_weighted_visible_fraction"])

    def test_diff_identical_and_different(self):
        a = os.path.join(self.full, "default.1810.vismap")
        r = run([VISMAP, "diff", a, a])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("0 of 5120 texels differ (0.0000%), 0 of them off any silhouette", r.stdout)
        b = os.path.join(self.full, "default.1000.vismap")
        r = run([VISMAP, "diff", a, b])
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("above tolerance", r.stdout)
        r = run([VISMAP, "diff", "--max-texels", "100000", "--max-fraction-diff", "1", a, b])
        self.assertEqual(r.returncode, 0, r.stdout)
        # Directories: every file of one against the same name in the other.
        part = os.path.join(self.tmp, "dirdiff")
        os.mkdir(part)
        for i in range(5):
            shutil.copy(os.path.join(self.full, "default.%d.vismap" % i), part)
        r = run([VISMAP, "diff", part, self.full])
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertIn("5 frame(s)", r.stdout)

    def test_decode_info_ply_and_picture(self):
        a = os.path.join(self.full, "default.1810.vismap")
        out = os.path.join(self.tmp, "decoded")
        r = run([VISMAP, "decode", "--scale", "2", a, out])
        self.assertEqual(r.returncode, 0, r.stderr)
        for face in ["px", "nx", "py", "ny", "pz"]:
            self.assertTrue(os.path.exists(out + "." + face + ".exr"))
        self.assertFalse(os.path.exists(out + ".nz.exr"))  # a local map has no -Z
        with open(out + ".cross.png", "rb") as f:
            png = f.read(24)
        self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
        self.assertEqual(struct.unpack(">II", png[16:24]), (2 * 4 * 32, 2 * 3 * 32))
        r = run([VISMAP, "info", a])
        self.assertEqual(r.returncode, 0)
        self.assertIn("frame local, 32x32 x 5 face(s)", r.stdout)
        self.assertIn("frame index 1810", r.stdout)
        ply = os.path.join(self.tmp, "terrain.ply")
        scene = os.path.join(SCENES, "default.pbrt")
        base = os.path.join(self.full, "default.vismap")
        r = run([VISMAP, "ply", scene, "0", base, ply])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(ply, "rb") as f:
            header = f.read(600).split(b"end_header")[0].decode()
        self.assertIn("element vertex 2304", header)
        self.assertIn("property float cosine_weighted_visible_fraction", header)
        self.assertIn("element face 4418", header)
        picture = os.path.join(self.tmp, "terrain.png")
        r = run([VISMAP, "render", "--size", "160x120", scene, "0", base, picture])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(picture, "rb") as f:
            self.assertEqual(struct.unpack(">II", f.read(24)[16:24]), (160, 120))

    def test_bad_files_fail_cleanly(self):
        good = os.path.join(self.full, "default.7.vismap")
        with open(good, "rb") as f:
            data = f.read()
        bad = os.path.join(self.tmp, "bad.vismap")
        for name, content in [("truncated", data[: len(data) // 2]), ("empty", b""),
                              ("garbage", b"not a vismap at all" * 10),
                              ("flipped", data[:60] + bytes([data[60] ^ 0x40]) + data[61:])]:
            with self.subTest(case=name):
                with open(bad, "wb") as f:
                    f.write(content)
                for cmd in (["info", bad], ["stats", bad], ["decode", bad, bad + ".out"],
                            ["diff", bad, good]):
                    r = run([VISMAP] + cmd)
                    self.assertEqual(r.returncode, 1, (cmd, r.stderr))
                    self.assertIn("bad.vismap", r.stderr)
        r = run([VISMAP, "stats", os.path.join(self.tmp, "missing.vismap")])
        self.assertEqual(r.returncode, 1)
        self.assertEqual(run([VISMAP]).returncode, 2)
        self.assertEqual(run([VISMAP, "frobnicate"]).returncode, 2)


class SeedScenes(unittest.TestCase):
    def test_hemicube_and_fast_hemicube_make_the_same_maps(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = run([PBRT, "--quiet", os.path.join(SCENES, "hemicube.pbrt")], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            r = run([PBRT, "--quiet", os.path.join(SCENES, "fastHemicube.pbrt")], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            for i in range(4):
                a, b = "foo.%d.dat" % i, "foo_fast.%d.dat" % i
                r = run([VISMAP, "diff", os.path.join(tmp, a), os.path.join(tmp, b)])
                self.assertEqual(r.returncode, 0, r.stdout)
            r = run([VISMAP, "stats", "--json", os.path.join(tmp, "foo.3.dat")])
            s = json.loads(r.stdout)
            self.assertEqual(s["resolution"], [512, 512])


class RealMeshes(unittest.TestCase):
    def test_bunny_sequence_from_the_readme_command(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = run([PBRT, "--quiet", "--stats", "s.json", "--frames", "0:400",
                     os.path.join(SCENES, "bunny-vertices.pbrt")], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            # The bunny has vertices that no triangle uses: they get no frame, and a warning.
            self.assertIn("have no normal", r.stderr)
            files = [f for f in os.listdir(tmp) if f.endswith(".vismap")]
            with open(os.path.join(tmp, "s.json")) as f:
                s = json.load(f)
            self.assertEqual(len(files), s["frames"])
            self.assertGreater(len(files), 350)
            self.assertNotIn("bunny.8.vismap", files)  # vertex 8 is unreferenced
            r = run([VISMAP, "stats", "--json"] + [os.path.join(tmp, f) for f in files])
            values = [json.loads(l)["cosine_weighted_visible_fraction"]
                      for l in r.stdout.splitlines()]
            # Normals point outwards (orientation "auto" flipped the bunny's inward winding):
            # most of the bunny sees most of the sky.
            self.assertGreater(sum(values) / len(values), 0.7)

    def test_killeroo_sequence(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = run([PBRT, "--quiet", "--stats", "s.json", "--frames", "0:200",
                     os.path.join(SCENES, "killeroo-vertices.pbrt")], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "s.json")) as f:
                self.assertEqual(json.load(f)["frames"], 200)


class BadFrames(unittest.TestCase):
    def test_a_bad_frame_fails_alone(self):
        scene = """Film "hemicube_vismap" "string filename" "f.vismap" "integer xresolution" 8 "integer yresolution" 8
Sampler "hemicube_sampler"
Camera "hemicube_camera"
Renderer "sequence_renderer" "point positions" [0 0 0  0 0 0  0 0 0]
  "vector views" [0 0 1  0 0 1  0 0 1] "vector ups" [0 1 0  0 0 1  0 1 0]
WorldBegin
Shape "sphere" "float radius" 0.5
WorldEnd
"""
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write(scene)
            r = run([PBRT, "--quiet", "--stats", "st.json", "s.pbrt"], cwd=tmp)
            self.assertEqual(r.returncode, 1)
            self.assertIn("frame 1 is not rendered: hemicube up vector (0, 0, 1) is parallel to the view",
                          r.stderr)
            self.assertEqual(sorted(f for f in os.listdir(tmp) if f.endswith(".vismap")),
                             ["f.0.vismap", "f.2.vismap"])
            with open(os.path.join(tmp, "st.json")) as f:
                self.assertEqual(json.load(f)["frames_failed"], [1])


if __name__ == "__main__":
    unittest.main(verbosity=2)
