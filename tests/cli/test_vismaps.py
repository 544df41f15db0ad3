#!/usr/bin/env python3
"""Per-vertex vismap runs through the real executables: the bundled scenes, --frames, thread
counts, and every pbrt-vismap command (including bad files, which must fail cleanly).

Run by ctest with PBRT, PBRT_VISMAP, PBRT_SOURCE_DIR and PBRT_SHARED_SCENES_DIR set."""
import filecmp
import json
import math
import os
import re
import shutil
import struct
import subprocess
import tempfile
import unittest
import zlib

from png_reader import read_png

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


class ExactVisibility(unittest.TestCase):
    """scenes/bunny-exact.pbrt: exact_visibility on the bunny's vertices, against the ray-traced
    maps of bunny-vertices.pbrt (the same frames), through pbrt-vismap."""

    def test_exact_maps_of_the_bunny_bound_the_ray_traced_ones(self):
        with tempfile.TemporaryDirectory() as tmp:
            frames = ["--frames", "0:24"]
            r = run([PBRT, "--quiet", "--stats", "s.json"] + frames +
                    [os.path.join(SCENES, "bunny-exact.pbrt")], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "s.json")) as f:
                s = json.load(f)
            n = s["frames"]  # vertices 0-23 less those without a normal
            self.assertGreater(n, 16)
            self.assertEqual(s["texels_computed"], n * 3 * 32 * 32)
            self.assertGreater(s["exact_partial_texels"], 0)
            r = run([PBRT, "--quiet"] + frames + [os.path.join(SCENES, "bunny-vertices.pbrt")],
                    cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            exact = sorted(f for f in os.listdir(tmp) if f.startswith("bunny_exact."))
            self.assertEqual(len(exact), n)
            r = run([VISMAP, "info", os.path.join(tmp, exact[0])])
            self.assertIn("coverage-float", r.stdout)
            stats = [json.loads(l) for l in
                     run([VISMAP, "stats", "--json"] + [os.path.join(tmp, f) for f in exact]).stdout.splitlines()]
            for e in stats:
                traced = json.loads(run([VISMAP, "stats", "--json", os.path.join(
                    tmp, "bunny.%d.vismap" % e["frame_index"])]).stdout)
                # The texels hold fractions of solid angle, so the solid-angle fraction summed
                # from them is the header's exact one (to float rounding).
                self.assertAlmostEqual(e["visible_fraction"], e["exact_visible_fraction"], places=6)
                # The ray-traced map can differ only in the texels the exact map finds partly
                # covered, each of solid angle at most (2/R)^2 (and cosine weight at most that
                # over pi): the boundary-texel bound, from the exact map's own count.
                bound = e["fractional_texels"] * (2.0 / 32) ** 2
                self.assertLessEqual(abs(traced["cosine_weighted_visible_fraction"] -
                                         e["exact_cosine_weighted_visible_fraction"]),
                                     bound / math.pi + 1e-9)
                self.assertLessEqual(abs(traced["visible_fraction"] - e["exact_visible_fraction"]),
                                     bound / (2 * math.pi) + 1e-9)
            self.assertGreater(sum(e["fractional_texels"] for e in stats), 0)
            # diff compares a coverage map with a binary one texel by texel.
            r = run([VISMAP, "diff", os.path.join(tmp, exact[1]),
                     os.path.join(tmp, exact[1].replace("bunny_exact", "bunny"))])
            self.assertIn("texels differ (by at most", r.stdout)
            # --resume finds every exact frame complete.
            r = run([PBRT] + frames + ["--resume", os.path.join(SCENES, "bunny-exact.pbrt")],
                    cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("%d frame(s) were already complete" % n, r.stderr + r.stdout)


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


# ---- Coverage maps (texel encoding 2, format version 2), written here from docs/formats.md ----

MAGIC = b"\x89VISMAP\n"
NAN_BITS = struct.pack("<Q", 0x7FF8000000000000)  # "not given"


def varint(n):
    out = bytearray()
    while n >= 0x80:
        out.append((n & 0x7F) | 0x80)
        n >>= 7
    out.append(n)
    return bytes(out)


def binary_stream(texels):
    """Texel encoding 0: alternating run lengths, starting with a (possibly empty) run of 1s."""
    out, k, one = bytearray(), 0, True
    while k < len(texels):
        n = 0
        while k + n < len(texels) and bool(texels[k + n]) == one:
            n += 1
        out += varint(n)
        k += n
        one = not one
    return bytes(out)


def coverage_stream(values):
    """Texel encoding 2: (varint run length, float32 value) per run of bit-equal values."""
    packed = [struct.pack("<f", 0.0 if v == 0 else v) for v in values]  # never -0.0
    out, k = bytearray(), 0
    while k < len(packed):
        n = 1
        while k + n < len(packed) and packed[k + n] == packed[k]:
            n += 1
        out += varint(n) + packed[k]
        k += n
    return bytes(out)


def vismap_file(frame_type, width, height, faces, coverage, exact=(None, None), frame=0,
                position=(0.0, 0.0, 0.0), view=(0.0, 0.0, 1.0), up=(0.0, 1.0, 0.0)):
    """The bytes of a vismap of `faces` (lists of texel values, row-major), binary (version 1)
    or coverage (version 2, with the exact fractions, None = not given), size and CRC right."""
    cube = 0 if frame_type == 0 else 1
    header = struct.pack("<8sIIQBBBBIIIq3d3d3d", MAGIC, 2 if coverage else 1, 0, 0, frame_type,
                         cube, cube, 2 if coverage else 0, width, height, len(faces), frame,
                         *position, *view, *up)
    assert len(header) == 120
    if coverage:
        header += b"".join(NAN_BITS if x is None else struct.pack("<d", x) for x in exact)
        assert len(header) == 136
    streams = [coverage_stream(f) if coverage else binary_stream(f) for f in faces]
    body = header + b"".join(struct.pack("<I", len(s)) + s for s in streams)
    body = body[:16] + struct.pack("<Q", len(body) + 4) + body[24:]
    return body + struct.pack("<I", zlib.crc32(body))


def above_horizon(face, i, j, r):
    """docs/formats.md: +X columns i < R/2, -X i >= R/2, +Y rows j >= R/2, -Y j < R/2, +Z all."""
    h = r // 2
    return (i < h, i >= h, j >= h, j < h, True)[face]


def local_faces(r, value):
    """Five R x R faces of value(face, i, j) above the horizon, 0 below."""
    return [[value(f, i, j) if above_horizon(f, i, j, r) else 0.0
             for j in range(r) for i in range(r)] for f in range(5)]


def srgb8(v):
    e = 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
    return int(math.floor(e * 255 + 0.5))


class CoverageMaps(unittest.TestCase):
    """pbrt-vismap on coverage files written from docs/formats.md byte by byte."""

    R = 4
    LEVELS = (0.0, 0.25, 0.5, 0.75, 1.0)

    @classmethod
    def value(cls, f, i, j):
        return cls.LEVELS[(i + 2 * j + 3 * f) % 5]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        r = cls.R
        cls.values = local_faces(r, cls.value)
        cls.fractional = sum(1 for face in cls.values for v in face if 0 < v < 1)
        cls.texels = 5 * r * r

        def write(name, data):
            path = os.path.join(cls.tmp, name)
            with open(path, "wb") as f:
                f.write(data)
            return path

        where = dict(frame=9, position=(1.0, 2.0, 3.0))
        cls.coverage_bytes = vismap_file(1, r, r, cls.values, True, exact=(0.625, None), **where)
        cls.cov = write("cov.vismap", cls.coverage_bytes)
        # Its binary view (1 where coverage >= 0.5), as a version-1 file.
        cls.thresholded = write("thresholded.vismap", vismap_file(
            1, r, r, [[1 if v >= 0.5 else 0 for v in face] for face in cls.values], False,
            **where))
        # One binary map per level: the texels holding exactly that value.
        cls.level_maps = {level: write("level%g.vismap" % level, vismap_file(
            1, r, r, [[1 if v == level else 0 for v in face] for face in cls.values], False))
            for level in cls.LEVELS[1:]}
        cls.uniform_local = write("uniform_local.vismap", vismap_file(
            1, 8, 8, local_faces(8, lambda f, i, j: 0.25), True))
        cls.uniform_global = write("uniform_global.vismap", vismap_file(
            2, 4, 4, [[0.625] * 16 for _ in range(6)], True, exact=(0.625, 0.625)))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def stats(self, *paths):
        r = run([VISMAP, "stats", "--json"] + list(paths))
        self.assertEqual(r.returncode, 0, r.stderr)
        return [json.loads(line) for line in r.stdout.splitlines()]

    def test_the_writer_here_gives_the_documented_example(self):
        with open(os.path.join(SOURCE, "docs", "formats.md")) as f:
            doc = f.read()
        dump = doc[doc.index("### Example of a coverage map"):]
        dump = dump[dump.index("```\n") + 4:]
        dump = dump[:dump.index("```")]
        documented = b"".join(bytes.fromhex(line[10:57]) for line in dump.splitlines())
        faces = local_faces(2, lambda f, i, j: 1.0)
        faces[4][0] = 0.25
        data = vismap_file(1, 2, 2, faces, True, exact=(0.9375, None), frame=7,
                           position=(1.0, 2.0, 3.0))
        self.assertEqual(len(documented), 230)
        self.assertEqual(data, documented)
        path = os.path.join(self.tmp, "example.vismap")
        with open(path, "wb") as f:
            f.write(data)
        (s,) = self.stats(path)
        self.assertEqual(s["fractional_texels"], 1)
        self.assertEqual(s["exact_visible_fraction"], 0.9375)
        self.assertAlmostEqual(s["visible_fraction"], 0.9375, delta=1e-12)

    def test_info_shows_the_encoding_and_the_exact_fractions(self):
        r = run([VISMAP, "info", self.cov])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("version 2, frame local, 4x4 x 5 face(s), %d bytes" %
                      len(self.coverage_bytes), r.stdout)
        self.assertIn("texel encoding coverage-float", r.stdout)
        self.assertIn("exact visible fraction 0.625, cosine-weighted not given", r.stdout)
        self.assertIn("frame index 9", r.stdout)
        self.assertIn("face +X: ", r.stdout)
        self.assertIn("bytes at offset 140", r.stdout)  # the first stream, after the 136
        r = run([VISMAP, "info", self.thresholded])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("version 1, frame local", r.stdout)
        self.assertIn("texel encoding binary-rle", r.stdout)
        self.assertNotIn("exact", r.stdout)
        self.assertIn("bytes at offset 124", r.stdout)

    def test_stats_weights_each_texel_by_its_coverage(self):
        (cov,) = self.stats(self.cov)
        self.assertEqual(cov["texel_encoding"], "coverage-float")
        self.assertEqual(cov["fractional_texels"], self.fractional)
        self.assertGreater(self.fractional, 10)
        self.assertEqual(cov["exact_visible_fraction"], 0.625)
        self.assertIsNone(cov["exact_cosine_weighted_visible_fraction"])
        self.assertEqual(cov["frame_index"], 9)
        # Linearity: the coverage map is the sum over levels of level x (the binary map of the
        # texels at that level), and so are its fractions.
        levels = self.stats(*[self.level_maps[l] for l in self.LEVELS[1:]])
        for key in ("visible_fraction", "cosine_weighted_visible_fraction"):
            expected = sum(l * s[key] for l, s in zip(self.LEVELS[1:], levels))
            self.assertAlmostEqual(cov[key], expected, delta=1e-12)
            self.assertGreater(cov[key], 0.2)
            self.assertLess(cov[key], 0.8)
        for s in levels:
            self.assertEqual(s["texel_encoding"], "binary-rle")
            self.assertNotIn("fractional_texels", s)
        # Uniform coverage c above the horizon (or everywhere) gives c, both ways.
        local, glob = self.stats(self.uniform_local, self.uniform_global)
        for s, c in ((local, 0.25), (glob, 0.625)):
            self.assertAlmostEqual(s["visible_fraction"], c, delta=1e-12)
            self.assertAlmostEqual(s["cosine_weighted_visible_fraction"], c, delta=1e-12)
            self.assertEqual(s["fractional_texels"], 3 * 8 * 8 if s is local else 96)  # 3R^2 above
        self.assertEqual(glob["exact_cosine_weighted_visible_fraction"], 0.625)
        # The text form.
        r = run([VISMAP, "stats", self.cov])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("coverage-float, %d fractional texel(s), exact 0.625 / not given" %
                      self.fractional, r.stdout)
        r = run([VISMAP, "stats", self.thresholded])
        self.assertNotIn("coverage", r.stdout)

    def test_decode_writes_coverage_as_grey_levels(self):
        out = os.path.join(self.tmp, "decoded")
        r = run([VISMAP, "decode", self.cov, out])
        self.assertEqual(r.returncode, 0, r.stderr)
        for face in ("px", "nx", "py", "ny", "pz"):
            self.assertTrue(os.path.exists(out + "." + face + ".exr"))
        width, height, rows = read_png(out + ".cross.png")
        R = self.R
        self.assertEqual((width, height), (4 * R, 3 * R))
        # +Z is the cell (1, 1) of the cross; +X the cell (2, 1), its right half never computed.
        for j in range(R):
            for i in range(R):
                grey = srgb8(self.value(4, i, j))
                self.assertEqual(tuple(rows[R + j][3 * (R + i):3 * (R + i) + 3]), (grey,) * 3)
                v = self.value(0, i, j) if i < R // 2 else 0.25  # 0.25: below the horizon
                grey = srgb8(v)
                self.assertEqual(tuple(rows[R + j][3 * (2 * R + i):3 * (2 * R + i) + 3]),
                                 (grey,) * 3)
        greys = {rows[R + j][3 * (R + i)] for j in range(R) for i in range(R)}
        self.assertEqual(len(greys), 5)  # every level shows, not just 0 and 1

    def test_diff_against_itself_and_its_binary_view(self):
        r = run([VISMAP, "diff", self.cov, self.cov])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("0 of %d texels differ (0.0000%%), 0 of them off any silhouette" %
                      self.texels, r.stdout)
        self.assertIn("visible fraction differs by at most 0 (mean 0)", r.stdout)
        self.assertIn("a texel differs by at most 0\n", r.stdout)
        # Against the thresholded binary map: every fractional texel differs, by 0.25 or 0.5.
        r = run([VISMAP, "diff", self.cov, self.thresholded])
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("above tolerance", r.stdout)
        self.assertIn("%d texels differ (by at most 0.5)" % self.fractional, r.stdout)
        self.assertIn("%d of %d texels differ" % (self.fractional, self.texels), r.stdout)
        self.assertIn("a texel differs by at most 0.5\n", r.stdout)
        (cov, binary) = self.stats(self.cov, self.thresholded)
        m = re.search(r"visible fraction differs by at most (\S+) \(mean \S+\), cosine-weighted "
                      r"by at most (\S+) ", r.stdout)
        self.assertIsNotNone(m, r.stdout)
        for printed, key in zip(m.groups(), ("visible_fraction",
                                             "cosine_weighted_visible_fraction")):
            self.assertEqual(printed, "%.3g" % abs(cov[key] - binary[key]))
            self.assertGreater(float(printed), 0)
        # The same the other way round, and within generous tolerances exit 0.
        r = run([VISMAP, "diff", "--max-texels", "1000", "--max-fraction-diff", "1",
                 self.thresholded, self.cov])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("a texel differs by at most 0.5", r.stdout)
        # Two binary maps: today's output, without the coverage field.
        r = run([VISMAP, "diff", self.thresholded, self.thresholded])
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertNotIn("a texel differs", r.stdout)
        # Different shapes are refused whatever the encodings.
        r = run([VISMAP, "diff", self.cov, self.uniform_local])
        self.assertEqual(r.returncode, 1)
        self.assertIn("different kinds of vismap", r.stderr)

    def test_ply_uses_the_coverage_weighted_fractions(self):
        # A quad of four vertices, one coverage map each (base.<vertex>.vismap).
        scene = os.path.join(self.tmp, "quad.pbrt")
        with open(scene, "w") as f:
            f.write('WorldBegin\nShape "trianglemesh" "integer indices" [0 1 2 0 2 3]\n'
                    '  "point3 P" [0 0 0  1 0 0  1 1 0  0 1 0]\nWorldEnd\n')
        base = os.path.join(self.tmp, "quad.vismap")
        cs = (0.0, 0.25, 0.5, 1.0)
        for v, c in enumerate(cs):
            with open(os.path.join(self.tmp, "quad.%d.vismap" % v), "wb") as f:
                f.write(vismap_file(1, 4, 4, local_faces(4, lambda f, i, j: c), True, frame=v))
        ply = os.path.join(self.tmp, "quad.ply")
        r = run([VISMAP, "ply", scene, "0", base, ply])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(ply, "rb") as f:
            data = f.read()
        header, body = data.split(b"end_header\n", 1)
        self.assertIn(b"element vertex 4", header)
        for v, c in enumerate(cs):
            x, y, z, red, green, blue, visible, cosine = struct.unpack_from("<3f3B2f", body,
                                                                          v * 23)
            self.assertAlmostEqual(visible, c, delta=1e-6)
            self.assertAlmostEqual(cosine, c, delta=1e-6)
        picture = os.path.join(self.tmp, "quad.png")
        r = run([VISMAP, "render", "--size", "32x24", scene, "0", base, picture])
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_damaged_coverage_files_fail_cleanly(self):
        d = self.coverage_bytes

        def reseal(data):
            body = data[:16] + struct.pack("<Q", len(data)) + data[24:-4]
            return body + struct.pack("<I", zlib.crc32(body))

        first_value = 136 + 4 + 1  # the first run's value: after the length and a 1-byte varint
        cases = {
            "value_above_1": (reseal(d[:first_value] + struct.pack("<f", 1.5) +
                                     d[first_value + 4:]), first_value, "outside [0, 1]", True),
            "value_nan": (reseal(d[:first_value] + struct.pack("<I", 0x7FC00000) +
                                 d[first_value + 4:]), first_value, "not finite", True),
            "version_1_claiming_coverage": (reseal(d[:8] + struct.pack("<I", 1) + d[12:]), 27,
                                            "needs format version 2", False),
            "exact_above_1": (reseal(d[:120] + struct.pack("<d", 1.5) + d[128:]), 120,
                              "is neither NaN (not given) nor in [0, 1]", False),
            "flipped": (d[:150] + bytes([d[150] ^ 0x10]) + d[151:], len(d) - 4,
                        "checksum mismatch", False),
            "truncated": (d[:100], 100, "truncated", False),
        }
        for name, (data, offset, word, streams_only) in cases.items():
            with self.subTest(case=name):
                path = os.path.join(self.tmp, name + ".vismap")
                with open(path, "wb") as f:
                    f.write(data)
                for cmd in (["info", path], ["stats", path], ["decode", path, path + ".d"],
                            ["diff", path, self.cov]):
                    r = run([VISMAP] + cmd)
                    if streams_only and cmd[0] == "info":
                        self.assertEqual(r.returncode, 0, r.stderr)  # reads no texels
                        continue
                    self.assertEqual(r.returncode, 1, (cmd, r.stderr))
                    self.assertIn("%s: byte %d: " % (path, offset), r.stderr)
                    self.assertIn(word, r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
