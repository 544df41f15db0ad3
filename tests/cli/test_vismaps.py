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


def read_ply(path):
    """The header lines, the vertices (a dict per vertex, by property name) and the faces of a
    binary little-endian PLY with float/uchar vertex properties and uchar/int face lists."""
    with open(path, "rb") as f:
        data = f.read()
    header, body = data.split(b"end_header\n", 1)
    lines = header.decode().splitlines()
    counts = {l.split()[1]: int(l.split()[2]) for l in lines if l.startswith("element ")}
    properties = [l.split()[1:] for l in lines
                  if l.startswith("property ") and not l.startswith("property list")]
    fmt = "<" + "".join({"float": "f", "uchar": "B"}[t] for t, _ in properties)
    size = struct.calcsize(fmt)
    vertices = [dict(zip([n for _, n in properties], struct.unpack_from(fmt, body, v * size)))
                for v in range(counts["vertex"])]
    at = counts["vertex"] * size
    faces = []
    for t in range(counts["face"]):
        n, a, b, c = struct.unpack_from("<B3i", body, at + 13 * t)
        assert n == 3
        faces.append((a, b, c))
    return lines, vertices, faces


def face_agreement(vertices, face):
    """The sum over a face's vertices of (its geometric normal, by winding) . (vertex normal)."""
    p = [[vertices[v][k] for k in "xyz"] for v in face]
    e1 = [p[1][k] - p[0][k] for k in range(3)]
    e2 = [p[2][k] - p[0][k] for k in range(3)]
    g = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
         e1[0] * e2[1] - e1[1] * e2[0]]
    return sum(g[k] * vertices[v]["n" + "xyz"[k]] for v in face for k in range(3))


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
        # Directories: every vismap of either against the same name in the other; the full
        # run's 2299 other maps are missing from the part, which fails the comparison.
        part = os.path.join(self.tmp, "dirdiff")
        os.mkdir(part)
        for i in range(5):
            shutil.copy(os.path.join(self.full, "default.%d.vismap" % i), part)
        r = run([VISMAP, "diff", part, self.full])
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("5 frame(s): 0 of 25600 texels differ", r.stdout)
        self.assertIn("2299 vismap file(s) missing from %s:\n  default.10.vismap\n" % part,
                      r.stdout)
        self.assertIn("  ... and 2279 more\n", r.stdout)
        self.assertIn("result: different: 2299 missing from %s\n" % part, r.stdout)

    def test_diff_of_directories_compares_only_vismaps_and_counts_missing_ones(self):
        # As run.sh's out/ holds them: vismaps beside a .ply, a .png and stats.json, and a
        # vismap not named .vismap (the seed's foo.<i>.dat).
        a, b = os.path.join(self.tmp, "out-a"), os.path.join(self.tmp, "out-b")
        for d, frames in ((a, range(0, 4)), (b, range(1, 5))):
            os.mkdir(d)
            for i in frames:
                shutil.copy(os.path.join(self.full, "default.%d.vismap" % i), d)
            shutil.copy(os.path.join(self.full, "default.1810.vismap"), os.path.join(d, "foo.dat"))
            shutil.copy(os.path.join(self.full, "stats.json"), d)
            for name, data in (("default.ply", b"ply\nformat ascii 1.0\n"),
                               ("default.png", b"\x89PNG\r\n\x1a\n")):
                with open(os.path.join(d, name), "wb") as f:
                    f.write(data)
        # default.0 is only in a, default.4 only in b: each is counted and named, whichever
        # side lacks it, and the summary is printed before the result.
        for first, second, only_first, only_second in ((a, b, 0, 4), (b, a, 4, 0)):
            r = run([VISMAP, "diff", first, second])
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            self.assertEqual(r.stderr, "")
            self.assertIn("4 frame(s): 0 of 20480 texels differ (0.0000%)", r.stdout)
            self.assertIn("1 vismap file(s) missing from %s:\n  default.%d.vismap\n" %
                          (second, only_first), r.stdout)
            self.assertIn("1 vismap file(s) missing from %s:\n  default.%d.vismap\n" %
                          (first, only_second), r.stdout)
            self.assertRegex(r.stdout, r"result: different: 1 missing from \S+, 1 missing from "
                                       r"\S+\n$")
        # The same maps on both sides, the other files ignored: the comparison holds.
        same = os.path.join(self.tmp, "out-same")
        shutil.copytree(a, same)
        r = run([VISMAP, "diff", a, same])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertTrue(r.stdout.endswith("result: the same within tolerance (5 frame(s))\n"),
                        r.stdout)
        # A damaged map is named and counted; the other pairs are still compared.
        with open(os.path.join(same, "default.2.vismap"), "r+b") as f:
            f.truncate(100)
        r = run([VISMAP, "diff", a, same])
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("default.2.vismap: byte 100: truncated", r.stderr)
        self.assertIn("4 frame(s): 0 of 20480 texels differ", r.stdout)
        self.assertIn("result: different: 1 pair(s) unreadable or of different kinds", r.stdout)
        # Nothing to compare is not a comparison that held; a directory against a file names
        # the directory as unreadable.
        empty = [os.path.join(self.tmp, "empty-%d" % k) for k in (1, 2)]
        for d in empty:
            os.mkdir(d)
            shutil.copy(os.path.join(self.full, "stats.json"), d)
        r = run([VISMAP, "diff"] + empty)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("result: different: no vismap file in", r.stdout)
        r = run([VISMAP, "diff", a, os.path.join(a, "default.1.vismap")])
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("%s: cannot read: it is a directory" % a, r.stderr)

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
            header = f.read(2000).split(b"end_header")[0].decode()
        self.assertIn("element vertex 2304", header)
        self.assertIn("property float cosine_weighted_visible_fraction", header)
        self.assertIn("element face 4418", header)
        # The terrain's scene asks for its file's normals: they and its winding are kept.
        self.assertIn("property float nx", header)
        self.assertIn("comment winding: the scene file's, which agrees with the normals; 0 of "
                      "4418 faces point against them", header)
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


class NumericOptions(unittest.TestCase):
    """Every number on pbrt-vismap's command line is the whole argument and in range, or a
    usage error (exit 2) that names the option and the text; never "error: stoll" (exit 1)."""

    def test_bad_numbers_are_usage_errors_naming_the_option(self):
        f = "a.vismap"  # never opened: the options are checked first
        cases = []
        for text in ("abc", "12abc", "", "99999999999999999999", "-1", "1.5", " 3"):
            cases.append((["diff", "--max-texels", text, f, f], "--max-texels", text))
        for text in ("abc", "0.5x", "", "-0.1", "nan", "inf", "1e999", "2"):
            cases.append((["diff", "--max-fraction-diff", text, f, f], "--max-fraction-diff",
                          text))
        for text in ("2x", "0", "65", ""):
            cases.append((["decode", "--scale", text, f, "out"], "--scale", text))
        for text, part in (("640x480abc", "480abc"), ("x480", ""), ("0x10", "0"),
                           ("640x99999999999", "99999999999")):
            cases.append((["render", "--size", text, "s.pbrt", "0", "b.vismap", "o.png"],
                          "--size", part))
        for up in (["0", "1", "z"], ["0", "1e999", "0"], ["0", "", "1"]):
            cases.append((["render", "--up"] + up + ["s.pbrt", "0", "b.vismap", "o.png"],
                          "--up", [u for u in up if u not in ("0", "1")][0]))
        for command in ("ply", "render"):
            for text in ("-1", "1x", "", "99999999999"):
                cases.append(([command, "s.pbrt", text, "b.vismap", "out"], "SHAPE", text))
        for args, option, text in cases:
            with self.subTest(args=args):
                r = run([VISMAP] + args)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertRegex(r.stderr, r"%s( \w+)? needs " % re.escape(option))
                self.assertIn("not '%s'" % text, r.stderr)
                self.assertNotIn("stoll", r.stderr)
                self.assertNotIn("stod", r.stderr)
        r = run([VISMAP, "diff", "--max-texels", "abc", f, f])
        self.assertTrue(r.stderr.startswith(
            "pbrt-vismap: error: diff: --max-texels needs an integer >= 0, not 'abc'\n"),
            r.stderr)
        # Good values still parse: 0 texels and a fraction of 1 are in range.
        r = run([VISMAP, "diff", "--max-texels", "0", "--max-fraction-diff", "1", f, f])
        self.assertEqual(r.returncode, 1, r.stderr)  # a.vismap does not exist
        self.assertIn("a.vismap: cannot open", r.stderr)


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

    def test_ply_of_the_bunny_has_the_frames_normals_and_a_winding_that_agrees(self):
        # The pbrt-v2 bunny is wound inwards; its frames' normals were turned outwards
        # (orientation "auto"). The PLY must say so: those normals, and the faces rewound.
        with tempfile.TemporaryDirectory() as tmp:
            scene = os.path.join(SCENES, "bunny-vertices.pbrt")
            r = run([PBRT, "--quiet", "--frames", "0:40", scene], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            ply = os.path.join(tmp, "bunny.ply")
            r = run([VISMAP, "ply", scene, "0", os.path.join(tmp, "bunny.vismap"), ply])
            self.assertEqual(r.returncode, 0, r.stderr)
            lines, vertices, faces = read_ply(ply)
            self.assertEqual((len(vertices), len(faces)), (35947, 69451))
            for name in ("nx", "ny", "nz"):
                self.assertIn("property float %s" % name, lines)
            self.assertIn('comment normals: nx ny nz is the normal each vertex\'s frame was '
                          'rendered about (orientation "auto"; 0 0 0 where a vertex has no '
                          'normal and no frame)', lines)
            winding = [l for l in lines if l.startswith("comment winding: ")]
            self.assertEqual(len(winding), 1)
            m = re.fullmatch(r"comment winding: reversed from the scene file's, to agree with "
                             r"the normals; (\d+) of 69451 faces point against them", winding[0])
            self.assertIsNotNone(m, winding[0])
            # Unit normals, but (0, 0, 0) at the vertices no triangle uses (no normal, no frame).
            used = set(v for f in faces for v in f)
            self.assertEqual(len(used), 34834)
            for i, v in enumerate(vertices):
                length = math.sqrt(v["nx"] ** 2 + v["ny"] ** 2 + v["nz"] ** 2)
                self.assertAlmostEqual(length, 1.0 if i in used else 0.0, delta=1e-6)
            # Each rendered vertex's normal is its vismap's view (hemicube camera), to float.
            files = sorted(f for f in os.listdir(tmp) if f.endswith(".vismap"))
            self.assertGreater(len(files), 30)
            r = run([VISMAP, "stats", "--json"] + [os.path.join(tmp, f) for f in files])
            for line in r.stdout.splitlines():
                s = json.loads(line)
                v = vertices[s["frame_index"]]
                for k in range(3):
                    self.assertAlmostEqual(v["n" + "xyz"[k]], s["view"][k], delta=1e-7)
            # The winding agrees with the normals: face by face the sum of (geometric normal .
            # vertex normal) is positive, but for the few faces the header counts, folds whose
            # three edges each run the other way in a neighbour (consistently wound, so turning
            # them would break the surface).
            edges = {}
            for face in faces:
                for e in zip(face, face[1:] + face[:1]):
                    edges[e] = edges.get(e, 0) + 1
            against = [f for f in faces if face_agreement(vertices, f) < 0]
            self.assertEqual(len(against), int(m.group(1)))
            self.assertLessEqual(len(against), 5)
            for f in against:
                for e in zip(f, f[1:] + f[:1]):
                    self.assertEqual(edges[e], 1)
                    self.assertEqual(edges.get((e[1], e[0])), 1)
            self.assertGreater(sum(face_agreement(vertices, f) > 0 for f in faces), 69400)

    def test_killeroo_sequence(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = run([PBRT, "--quiet", "--stats", "s.json", "--frames", "0:200",
                     os.path.join(SCENES, "killeroo-vertices.pbrt")], cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "s.json")) as f:
                self.assertEqual(json.load(f)["frames"], 200)


class PlyNormals(unittest.TestCase):
    """pbrt-vismap ply on a unit cube wound inwards: the PLY's normals are the frames' (turned
    outwards by orientation "auto", kept inwards by "file"; the view of a hemicube frame, the up
    of a hemisphere frame) and its faces are wound to agree with them."""

    CORNERS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
               (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    OUTWARD = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
               (2, 3, 7), (2, 7, 6), (1, 2, 6), (1, 6, 5), (0, 4, 7), (0, 7, 3)]
    INWARD = [(a, c, b) for a, b, c in OUTWARD]
    CAMERAS = {
        "hemicube": 'Film "hemicube_vismap" "string filename" "cube.vismap" '
                    '"integer xresolution" 8 "integer yresolution" 8\n'
                    'Sampler "hemicube_sampler"\nCamera "hemicube_camera"\n',
        "hemisphere": 'Film "vismap" "string filename" "cube.vismap" '
                      '"integer xresolution" 16 "integer yresolution" 8\n'
                      'Sampler "stratified" "integer xsamples" 1 "integer ysamples" 1 '
                      '"bool jitter" "false"\nCamera "hemisphere_camera"\n',
    }

    def scene(self, d, camera, orientation):
        path = os.path.join(d, "cube-%s-%s.pbrt" % (camera, orientation))
        with open(path, "w") as f:
            f.write(self.CAMERAS[camera] + 'SurfaceIntegrator "visibility"\n'
                    'Renderer "sequence_renderer" "integer meshshape" 0 '
                    '"string orientation" "%s"\nWorldBegin\n'
                    'Shape "trianglemesh" "integer indices" [%s] "point3 P" [%s]\nWorldEnd\n' %
                    (orientation, " ".join("%d %d %d" % t for t in self.INWARD),
                     " ".join("%d %d %d" % p for p in self.CORNERS)))
        return path

    def export(self, camera, orientation):
        with tempfile.TemporaryDirectory() as d:
            scene = self.scene(d, camera, orientation)
            r = run([PBRT, "--quiet", scene], cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            ply = os.path.join(d, "cube.ply")
            r = run([VISMAP, "ply", scene, "0", os.path.join(d, "cube.vismap"), ply])
            self.assertEqual(r.returncode, 0, r.stderr)
            stats = [json.loads(l) for l in run(
                [VISMAP, "stats", "--json"] +
                [os.path.join(d, "cube.%d.vismap" % v) for v in range(8)]).stdout.splitlines()]
            r = run([VISMAP, "info", os.path.join(d, "cube.0.vismap")])
            up = [float(x) for x in re.search(r"\n  up \[([^\]]*)\]", r.stdout).group(1).split(",")]
            return read_ply(ply), stats, up

    def check(self, camera, orientation, outwards):
        (lines, vertices, faces), stats, up0 = self.export(camera, orientation)
        # The area-weighted normal at each corner, of the faces as the file winds them (inwards),
        # turned outwards or not.
        sums = [[0.0] * 3 for _ in self.CORNERS]
        for a, b, c in self.INWARD:
            e1 = [self.CORNERS[b][k] - self.CORNERS[a][k] for k in range(3)]
            e2 = [self.CORNERS[c][k] - self.CORNERS[a][k] for k in range(3)]
            g = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                 e1[0] * e2[1] - e1[1] * e2[0]]
            for v in (a, b, c):
                sums[v] = [sums[v][k] + g[k] for k in range(3)]
        sign = -1 if outwards else 1
        for v, total in enumerate(sums):
            length = math.sqrt(sum(x * x for x in total))
            expected = [sign * x / length for x in total]
            # Outwards: away from the cube's centre.
            self.assertEqual(sum(x * (c - 0.5) for x, c in zip(expected, self.CORNERS[v])) > 0,
                             outwards)
            for k in range(3):
                self.assertAlmostEqual(vertices[v]["n" + "xyz"[k]], expected[k], delta=1e-7)
        # The frame's axis about which the map was rendered: view for a hemicube, up for a
        # hemisphere (vertex 0's up, read from pbrt-vismap info).
        axis0 = stats[0]["view"] if camera == "hemicube" else up0
        for k in range(3):
            self.assertAlmostEqual(vertices[0]["n" + "xyz"[k]], axis0[k], delta=1e-7)
        # A convex mesh seen from outside sees the whole sky; from inside, none of it.
        for s in stats:
            self.assertAlmostEqual(s["cosine_weighted_visible_fraction"], 1.0 if outwards else 0.0,
                                   delta=1e-9)
        self.assertEqual(faces, self.OUTWARD if outwards else self.INWARD)
        for f in faces:
            self.assertGreater(face_agreement(vertices, f), 0, f)
        self.assertIn("comment winding: " + (
            "reversed from the scene file's, to agree with the normals" if outwards else
            "the scene file's, which agrees with the normals") +
            "; 0 of 12 faces point against them", lines)
        self.assertIn('comment normals: nx ny nz is the normal each vertex\'s frame was rendered '
                      'about (orientation "%s"; 0 0 0 where a vertex has no normal and no '
                      'frame)' % orientation, lines)

    def test_auto_turns_the_normals_outwards_and_rewinds_the_faces(self):
        self.check("hemicube", "auto", outwards=True)

    def test_file_keeps_the_inward_normals_and_the_winding(self):
        self.check("hemicube", "file", outwards=False)

    def test_a_hemisphere_frame_has_the_normal_as_up(self):
        self.check("hemisphere", "auto", outwards=True)

    def test_maps_of_other_normals_are_refused(self):
        # Maps rendered with the normals inwards ("file") exported through a scene whose
        # frames turn them outwards ("auto"): the PLY would show them on the wrong side.
        with tempfile.TemporaryDirectory() as d:
            r = run([PBRT, "--quiet", self.scene(d, "hemicube", "file")], cwd=d)
            self.assertEqual(r.returncode, 0, r.stderr)
            for command, out in (("ply", "cube.ply"), ("render", "cube.png")):
                r = run([VISMAP, command, self.scene(d, "hemicube", "auto"), "0",
                         os.path.join(d, "cube.vismap"), os.path.join(d, out)])
                self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
                self.assertIn("cube.0.vismap' was rendered with view [0.57735026918962584, "
                              "0.57735026918962584, 0.57735026918962584]", r.stderr)
                self.assertIn('(orientation "auto"): the files are not this scene\'s sequence',
                              r.stderr)
                self.assertFalse(os.path.exists(os.path.join(d, out)))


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
            self.assertIn("%d frame%s already complete" % (n, " was" if n == 1 else "s were"), r.stderr + r.stdout)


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
        r = run([VISMAP, "decode", "--no-labels", self.cov, out])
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
            x, y, z, nx, ny, nz, red, green, blue, visible, cosine = struct.unpack_from(
                "<3f3f3B2f", body, v * 35)
            self.assertEqual((nx, ny, nz), (0.0, 0.0, 1.0))  # the quad's normal, +z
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
