#!/usr/bin/env python3
"""Vismap bundles (docs/formats.md, "Bundles"), through the real executables: a sequence whose
film's filename ends in .vismaps writes a few chunk files holding exactly the bytes of the
seed's per-frame files; runs killed at random moments leave only whole chunks and resume to the
bytes of an uninterrupted run; a full disk leaves no partial chunk; shards merge into the
bundle one run writes; every reader (pbrt-vismap info, stats, decode, diff, ply, render,
verify, pbrt-prt transfer) takes bundles and per-frame files alike; pack and unpack convert
between the layouts; and the Python reader agrees with the C++ decoder on every encoding.

Run by ctest with PBRT, PBRT_VISMAP, PBRT_PRT and PBRT_SOURCE_DIR set."""
import filecmp
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

PBRT = os.environ["PBRT"]
VISMAP = os.environ["PBRT_VISMAP"]
PRT = os.environ["PBRT_PRT"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SOURCE, "python"))
import pbrt_vismap  # noqa: E402

TERRAIN = os.path.join(SOURCE, "scenes", "geometry", "terrain.pbrt")
FRAMES = 2304  # the terrain's vertices
CHUNK = 1024


def scene(filename, resolution=16, integrator='"visibility"', camera="hemicube_camera",
          extra=""):
    return ('Film "hemicube_vismap" "string filename" "%s" "integer xresolution" %d '
            '"integer yresolution" %d\nCamera "%s"\nSurfaceIntegrator %s\n'
            'Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "file"%s\n'
            'WorldBegin\nInclude "%s"\nWorldEnd\n'
            % (filename, resolution, resolution, camera, integrator, extra, TERRAIN))


def run(args, cwd, **kw):
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=600, **kw)


def chunks(bundle):
    return sorted(f for f in os.listdir(bundle)) if os.path.isdir(bundle) else []


def same_tree(a, b):
    if chunks(a) != chunks(b):
        return False
    return all(filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False)
               for f in chunks(a))


class Scratch(unittest.TestCase):
    """A class-wide temporary directory, and fresh subdirectories of it."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def fresh(self, name):
        d = os.path.join(self.tmp, name)
        shutil.rmtree(d, ignore_errors=True)
        os.mkdir(d)
        return d


class Bundles(Scratch):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        # The reference: the same run into a bundle and into per-frame files.
        cls.scene = os.path.join(cls.tmp, "b.pbrt")
        with open(cls.scene, "w") as f:
            f.write(scene("t.vismaps"))
        cls.files_scene = os.path.join(cls.tmp, "f.pbrt")
        with open(cls.files_scene, "w") as f:
            f.write(scene("t.vismap"))
        cls.ref = os.path.join(cls.tmp, "ref")
        os.mkdir(cls.ref)
        r = run([PBRT, "--quiet", "--stats", "stats.json", cls.scene], cls.ref)
        assert r.returncode == 0, r.stderr
        with open(os.path.join(cls.ref, "stats.json")) as f:
            cls.stats = json.load(f)
        cls.bundle = os.path.join(cls.ref, "t.vismaps")
        cls.files = os.path.join(cls.tmp, "files")
        os.mkdir(cls.files)
        r = run([PBRT, "--quiet", cls.files_scene], cls.files)
        assert r.returncode == 0, r.stderr

    # -- Writing -------------------------------------------------------------------------------

    def test_a_sequence_is_a_few_chunks_of_the_per_frame_bytes(self):
        self.assertEqual(chunks(self.bundle), [
            "frames-%012d-%012d.chunk" % (b, min(b + CHUNK, FRAMES))
            for b in range(0, FRAMES, CHUNK)])
        self.assertEqual(len(self.stats["files_written"]), 3)
        # Each frame keeps its header, encoding and CRC: unpacked, the files a per-frame run
        # writes, byte for byte.
        out = self.fresh("unpacked")
        r = run([VISMAP, "unpack", self.bundle, os.path.join(out, "t.vismap")], out)
        self.assertEqual(r.returncode, 0, r.stderr)
        names = sorted(os.listdir(self.files))
        self.assertEqual(sorted(os.listdir(out)), names)
        _, mismatch, errors = filecmp.cmpfiles(self.files, out, names, shallow=False)
        self.assertEqual(mismatch + errors, [])

    def test_pack_gives_the_bundle_a_run_writes(self):
        out = self.fresh("packed")
        r = run([VISMAP, "pack", self.files, os.path.join(out, "p.vismaps")], out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(same_tree(os.path.join(out, "p.vismaps"), self.bundle))
        r = run([VISMAP, "pack", self.files, os.path.join(out, "p.vismaps")], out)
        self.assertEqual(r.returncode, 1)
        self.assertIn("exists", r.stderr)

    def test_coverage_and_global_maps_bundle_too(self):
        for name, integrator, camera in (("exact", '"exact_visibility"', "hemicube_camera"),
                                         ("global", '"visibility"', "hemicube_camera_global")):
            with self.subTest(name=name):
                d = self.fresh("kind-" + name)
                for filename in ("k.vismaps", "k.vismap"):
                    with open(os.path.join(d, "s.pbrt"), "w") as f:
                        f.write(scene(filename, 8, integrator, camera))
                    r = run([PBRT, "--quiet", "--frames", "0:40", "s.pbrt"], d)
                    self.assertEqual(r.returncode, 0, r.stderr)
                out = os.path.join(d, "unpacked")
                os.mkdir(out)
                r = run([VISMAP, "unpack", os.path.join(d, "k.vismaps"),
                         os.path.join(out, "k.vismap")], d)
                self.assertEqual(r.returncode, 0, r.stderr)
                for k in range(40):
                    self.assertTrue(filecmp.cmp(os.path.join(out, "k.%d.vismap" % k),
                                                os.path.join(d, "k.%d.vismap" % k),
                                                shallow=False), k)

    def test_frames_range_cuts_the_chunks_at_its_ends(self):
        d = self.fresh("range")
        r = run([PBRT, "--quiet", "--frames", "100:2100", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(chunks(os.path.join(d, "t.vismaps")), [
            "frames-000000000100-000000001024.chunk", "frames-000000001024-000000002048.chunk",
            "frames-000000002048-000000002100.chunk"])

    # -- Nothing lost --------------------------------------------------------------------------

    def test_resume_replaces_a_damaged_chunk(self):
        d = self.fresh("damaged")
        shutil.copytree(self.bundle, os.path.join(d, "t.vismaps"))
        victim = os.path.join(d, "t.vismaps", chunks(self.bundle)[1])
        with open(victim, "r+b") as f:
            f.seek(5000)
            b = f.read(1)
            f.seek(5000)
            f.write(bytes([b[0] ^ 0x10]))
        r = run([VISMAP, "stats", os.path.join(d, "t.vismaps")], d)
        self.assertEqual(r.returncode, 1)
        self.assertIn("CRC", r.stderr)
        r = run([PBRT, "--quiet", "--resume", "--stats", "stats.json", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "stats.json")) as f:
            self.assertEqual(json.load(f)["frames"], CHUNK)
        self.assertTrue(same_tree(os.path.join(d, "t.vismaps"), self.bundle))

    def test_full_disk_leaves_no_partial_chunk(self):
        d = self.fresh("full")
        # A file system too small for the second chunk.
        size = os.path.getsize(os.path.join(self.bundle, chunks(self.bundle)[0]))
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%dk" % (size * 3 // 2048 + 8),
                            "tmpfs", d], capture_output=True, text=True)
        # The project's machines run the tests as root (scripts/test.sh installs as root): a
        # tmpfs that cannot be mounted is a failure, not a skip.
        self.assertEqual(r.returncode, 0, "cannot mount a small tmpfs: " + r.stderr.strip())
        try:
            r = run([PBRT, "--quiet", "--threads", "1", self.scene], d)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertRegex(r.stderr, r"cannot write '.*frames-\d+-\d+\.chunk': No space left")
            bundle = os.path.join(d, "t.vismaps")
            self.assertGreaterEqual(len(chunks(bundle)), 1)
            self.assertLess(len(chunks(bundle)), 3)
            for f in chunks(bundle):
                self.assertTrue(filecmp.cmp(os.path.join(bundle, f),
                                            os.path.join(self.bundle, f), shallow=False), f)
        finally:
            subprocess.run(["umount", d])

    # -- Shards --------------------------------------------------------------------------------

    def test_shards_merge_into_the_bundle_one_run_writes(self):
        d = self.fresh("shards")
        for i in range(3):
            r = run([PBRT, "--quiet", "--shard", "%d/3" % i, "--manifest",
                     "s%d.manifest" % i, self.scene], d)
            self.assertEqual(r.returncode, 0, r.stderr)
        # The shards' chunks share the directory without clashing (cut at the shard ends)...
        bundle = os.path.join(d, "t.vismaps")
        self.assertGreater(len(chunks(bundle)), 3)
        r = run([VISMAP, "verify", d], d)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("%d complete" % FRAMES, r.stdout)
        # ...and merge writes the single run's chunks, byte for byte.
        r = run([VISMAP, "merge", bundle, os.path.join(d, "merged.vismaps")], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(same_tree(os.path.join(d, "merged.vismaps"), self.bundle))

    def test_a_run_into_a_bundle_of_other_chunks_supersedes_them(self):
        d = self.fresh("rechunk")
        for i in range(2):
            r = run([PBRT, "--quiet", "--shard", "%d/2" % i, self.scene], d)
            self.assertEqual(r.returncode, 0, r.stderr)
        bundle = os.path.join(d, "t.vismaps")
        self.assertIn("frames-000000001024-000000001152.chunk", chunks(bundle))
        # --resume finds every frame whole and writes nothing...
        r = run([PBRT, "--quiet", "--resume", "--stats", "stats.json", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "stats.json")) as f:
            self.assertEqual(json.load(f)["frames_resumed"], FRAMES)
        # ...and a run over the whole sequence replaces the shards' chunks with its own.
        r = run([PBRT, "--quiet", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(same_tree(bundle, self.bundle))

    def test_verify_names_a_frame_whose_chunk_is_gone(self):
        d = self.fresh("verify")
        r = run([PBRT, "--quiet", "--shard", "0/1", "--manifest", "m.manifest", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        os.remove(os.path.join(d, "t.vismaps", chunks(os.path.join(d, "t.vismaps"))[2]))
        r = run([VISMAP, "verify", d], d)
        self.assertEqual(r.returncode, 1)
        self.assertIn("frames to rerun: 2048-2303", r.stdout)

    # -- Readers -------------------------------------------------------------------------------

    def test_stats_info_and_diff_read_both_layouts(self):
        a = run([VISMAP, "stats", "--json", self.bundle], self.ref)
        self.assertEqual(a.returncode, 0, a.stderr)
        files = [os.path.join(self.files, "t.%d.vismap" % k) for k in range(FRAMES)]
        b = run([VISMAP, "stats", "--json"] + files, self.ref)
        self.assertEqual(b.returncode, 0, b.stderr)
        strip = [{k: v for k, v in json.loads(line).items() if k != "file"}
                 for line in a.stdout.splitlines()]
        self.assertEqual(strip, [{k: v for k, v in json.loads(line).items() if k != "file"}
                                 for line in b.stdout.splitlines()])
        self.assertEqual(json.loads(a.stdout.splitlines()[17])["file"], self.bundle + "[17]")
        r = run([VISMAP, "info", self.bundle + ":17"], self.ref)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("frame index 17", r.stdout)
        r = run([VISMAP, "diff", self.bundle, self.files], self.ref)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("result: the same within tolerance (%d frame(s))" % FRAMES, r.stdout)
        # A frame missing from one side is named.
        d = self.fresh("partial")
        r = run([PBRT, "--quiet", "--frames", "0:1500", self.scene], d)
        r = run([VISMAP, "diff", os.path.join(d, "t.vismaps"), self.files], d)
        self.assertEqual(r.returncode, 1)
        self.assertIn("804 vismap file(s) missing from", r.stdout)

    def test_decode_ply_render_and_transfer_read_bundles(self):
        d = self.fresh("readers")
        r = run([VISMAP, "decode", self.bundle + ":5", os.path.join(d, "b")], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run([VISMAP, "decode", os.path.join(self.files, "t.5.vismap"),
                 os.path.join(d, "f")], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(filecmp.cmp(os.path.join(d, "b.cross.png"),
                                    os.path.join(d, "f.cross.png"), shallow=False))
        r = run([VISMAP, "decode", self.bundle, os.path.join(d, "all")], d)
        self.assertEqual(r.returncode, 1)
        self.assertIn("holds %d frames: name one as" % FRAMES, r.stderr)
        for tool in ("ply", "render"):
            out = {}
            for name, base in (("b", self.bundle), ("f", os.path.join(self.files, "t.vismap"))):
                path = os.path.join(d, "%s.%s" % (name, "ply" if tool == "ply" else "png"))
                r = run([VISMAP, tool, self.scene, "0", base, path], d)
                self.assertEqual(r.returncode, 0, r.stderr)
                out[name] = path
            with open(out["b"], "rb") as f:
                b = f.read()
            with open(out["f"], "rb") as f:
                want = f.read()
            if tool == "ply":  # the header names the sequence it read
                b = b.replace(b"of " + self.bundle.encode(), b"of BASE", 1)
                want = want.replace(b"of " + os.path.join(self.files, "t.vismap").encode(),
                                    b"of BASE", 1)
            self.assertEqual(b, want, tool)
        for name, maps in (("b", [self.bundle + ":%d" % k for k in range(64)]),
                           ("f", [os.path.join(self.files, "t.%d.vismap" % k)
                                  for k in range(64)])):
            r = run([PRT, "transfer", "--sh", "3", "-o", os.path.join(d, name + ".prt")] + maps,
                    d)
            self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(filecmp.cmp(os.path.join(d, "b.prt"), os.path.join(d, "f.prt"),
                                    shallow=False))


class Interrupted(Scratch):
    """Runs stopped part way: the terrain at 64 texels a face on one thread takes a few
    seconds, long enough to be killed anywhere."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.scene = os.path.join(cls.tmp, "b64.pbrt")
        with open(cls.scene, "w") as f:
            f.write(scene("t.vismaps", 64))
        ref = os.path.join(cls.tmp, "ref")
        os.mkdir(ref)
        start = time.time()
        r = run([PBRT, "--quiet", "--threads", "1", cls.scene], ref)
        cls.seconds = time.time() - start
        assert r.returncode == 0, r.stderr
        cls.bundle = os.path.join(ref, "t.vismaps")
        cls.reference = {}
        for name in chunks(cls.bundle):
            for index, data, _, _ in pbrt_vismap._read_chunk(os.path.join(cls.bundle, name)):
                cls.reference[index] = bytes(data)

    def start_and_stop(self, d, sig, delay):
        p = subprocess.Popen([PBRT, "--quiet", "--threads", "1", self.scene], cwd=d,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        running = p.poll() is None
        if running:
            p.send_signal(sig)
        p.communicate(timeout=120)
        return running, p.returncode

    def assertOnlyWholeChunks(self, bundle):
        # Every chunk on disk reads whole (pbrt-vismap checks each chunk's and frame's CRC)
        # and holds the reference's bytes for its frames.
        if not os.path.isdir(bundle):
            return
        r = run([VISMAP, "stats", "--json", bundle], os.path.dirname(bundle))
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in chunks(bundle):
            for index, data, _, _ in pbrt_vismap._read_chunk(os.path.join(bundle, name)):
                self.assertEqual(bytes(data), self.reference[index], index)

    def test_sigkill_at_random_moments_then_resume_gives_the_same_bytes(self):
        rng = random.Random(1)
        for trial in range(3):
            with self.subTest(trial=trial):
                d = self.fresh("killed-%d" % trial)
                # Anywhere in the run (its loading included).
                running, rc = self.start_and_stop(d, signal.SIGKILL,
                                                  rng.uniform(0.05, 0.9) * self.seconds)
                self.assertTrue(running)
                bundle = os.path.join(d, "t.vismaps")
                self.assertOnlyWholeChunks(bundle)
                r = run([PBRT, "--quiet", "--resume", "--stats", "stats.json", self.scene], d)
                self.assertEqual(r.returncode, 0, r.stderr)
                with open(os.path.join(d, "stats.json")) as f:
                    stats = json.load(f)
                self.assertEqual(stats["frames_resumed"] + stats["frames"], FRAMES)
                self.assertTrue(same_tree(bundle, self.bundle))

    def test_sigint_writes_what_it_has_and_resume_renders_only_the_rest(self):
        d = self.fresh("interrupted")
        running, rc = self.start_and_stop(d, signal.SIGINT, 0.6 * self.seconds)
        self.assertTrue(running)
        self.assertEqual(rc, 130)
        bundle = os.path.join(d, "t.vismaps")
        self.assertOnlyWholeChunks(bundle)
        held = len(pbrt_vismap.load(bundle)) if os.path.isdir(bundle) else 0
        self.assertGreater(held, 0)
        r = run([PBRT, "--quiet", "--resume", "--stats", "stats.json", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "stats.json")) as f:
            stats = json.load(f)
        self.assertEqual(stats["frames_resumed"], held)
        self.assertEqual(stats["frames"], FRAMES - held)
        self.assertTrue(same_tree(bundle, self.bundle))


class PythonReader(unittest.TestCase):
    """pbrt_vismap.py against the C++ decoder (pbrt-vismap stats) on every encoding and frame
    type: the same frames, headers and fractions, from bundles and per-frame files."""

    def test_every_encoding_and_frame_type(self):
        cases = {
            "local binary": scene("m.vismaps", 16),
            "global binary": scene("m.vismaps", 8, camera="hemicube_camera_global"),
            "local coverage": scene("m.vismaps", 8, '"exact_visibility"'),
            "image binary": (
                'Film "vismap" "string filename" "m.vismaps" "integer xresolution" 32 '
                '"integer yresolution" 16\nSampler "stratified" "integer xsamples" 1 '
                '"integer ysamples" 1 "bool jitter" "false"\nCamera "hemisphere_camera"\n'
                'SurfaceIntegrator "visibility"\nRenderer "sequence_renderer" "integer '
                'meshshape" 0 "string orientation" "file"\nWorldBegin\nInclude "%s"\n'
                'WorldEnd\n' % TERRAIN),
        }
        with tempfile.TemporaryDirectory() as tmp:
            for name, text in cases.items():
                with self.subTest(case=name):
                    d = os.path.join(tmp, name.replace(" ", "-"))
                    os.mkdir(d)
                    with open(os.path.join(d, "s.pbrt"), "w") as f:
                        f.write(text)
                    r = run([PBRT, "--quiet", "--frames", "0:60", "s.pbrt"], d)
                    self.assertEqual(r.returncode, 0, r.stderr)
                    bundle = os.path.join(d, "m.vismaps")
                    maps = pbrt_vismap.load(bundle)
                    r = run([VISMAP, "stats", "--json", bundle], d)
                    self.assertEqual(r.returncode, 0, r.stderr)
                    want = [json.loads(line) for line in r.stdout.splitlines()]
                    self.assertEqual(len(maps), len(want))
                    self.assertEqual(list(maps.frame_index), [w["frame_index"] for w in want])
                    self.assertEqual(maps.frame_type, want[0]["frame_type"])
                    self.assertEqual(maps.texel_encoding, want[0]["texel_encoding"])
                    visible = maps.visible_fraction()
                    cosine = maps.cosine_weighted_visible_fraction()
                    for k, w in enumerate(want):
                        self.assertEqual(list(maps.position[k]), w["position"])
                        self.assertEqual(list(maps.view[k]), w["view"])
                        self.assertAlmostEqual(visible[k], w["visible_fraction"], delta=1e-12)
                        self.assertAlmostEqual(cosine[k], w["cosine_weighted_visible_fraction"],
                                               delta=1e-9)
                        if "exact_visible_fraction" in w:
                            self.assertEqual(maps.exact_visible[k], w["exact_visible_fraction"])
                    # The per-frame files load to the same arrays.
                    out = os.path.join(d, "files")
                    os.mkdir(out)
                    r = run([VISMAP, "unpack", bundle, os.path.join(out, "m.vismap")], d)
                    self.assertEqual(r.returncode, 0, r.stderr)
                    files = pbrt_vismap.load(out)
                    self.assertTrue((files.texels == maps.texels).all())
                    self.assertEqual(list(files.frame_index), list(maps.frame_index))

    def test_damage_is_refused_with_the_offset(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write(scene("m.vismap", 8))
            r = run([PBRT, "--quiet", "--frames", "0:2", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            path = os.path.join(tmp, "m.0.vismap")
            with open(path, "r+b") as f:
                f.seek(130)
                b = f.read(1)
                f.seek(130)
                f.write(bytes([b[0] ^ 1]))
            with self.assertRaisesRegex(pbrt_vismap.VismapError, r"m\.0\.vismap: byte \d+: CRC"):
                pbrt_vismap.load(path)
            # The same in a bundle: the whole-chunk reader falls back to the frame by frame
            # one, which names the chunk and the offset.
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write(scene("m.vismaps", 8))
            r = run([PBRT, "--quiet", "--frames", "0:2", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(len(pbrt_vismap.load(os.path.join(tmp, "m.vismaps"))), 2)
            chunk = os.path.join(tmp, "m.vismaps", "frames-000000000000-000000000002.chunk")
            with open(chunk, "r+b") as f:
                f.seek(200)
                b = f.read(1)
                f.seek(200)
                f.write(bytes([b[0] ^ 1]))
            with self.assertRaisesRegex(pbrt_vismap.VismapError,
                                        r"frames-000000000000-000000000002\.chunk: byte \d+: "
                                        r"bundle chunk CRC"):
                pbrt_vismap.load(os.path.join(tmp, "m.vismaps"))


if __name__ == "__main__":
    unittest.main(verbosity=2)
