#!/usr/bin/env python3
"""No lost work (docs/reliability.md): killed and interrupted sequences resume to the very bytes
of an uninterrupted run, a full disk or an unwritable directory stops the run naming the file
with nothing partial left, and a frame with bad input fails alone.

Run by ctest with PBRT, PBRT_VISMAP and PBRT_SOURCE_DIR set."""
import filecmp
import json
import os
import resource
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

from prerequisites import skip_or_fail

PBRT = os.environ["PBRT"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
TERRAIN = os.path.join(SOURCE, "scenes", "geometry", "terrain.pbrt")

# The bundled terrain at 64x64 per face and one thread: long enough (a few seconds) to be
# stopped part way.
SCENE = """Film "hemicube_vismap" "string filename" "t.vismap"
    "integer xresolution" 64 "integer yresolution" 64
Sampler "hemicube_sampler"
Camera "hemicube_camera"
SurfaceIntegrator "visibility"
Renderer "sequence_renderer" "integer meshshape" 0
WorldBegin
Include "%s"
WorldEnd
""" % TERRAIN
FRAMES = 2304


def run(cmd, cwd, **kw):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=600, **kw)


def maps(directory):
    return sorted(f for f in os.listdir(directory) if f.endswith(".vismap"))


class Reliability(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.scene = os.path.join(cls.tmp, "terrain64.pbrt")
        with open(cls.scene, "w") as f:
            f.write(SCENE)
        cls.reference = os.path.join(cls.tmp, "reference")
        os.mkdir(cls.reference)
        r = run([PBRT, "--quiet", cls.scene], cls.reference)
        assert r.returncode == 0, r.stderr
        assert len(maps(cls.reference)) == FRAMES

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def fresh(self, name):
        d = os.path.join(self.tmp, name)
        shutil.rmtree(d, ignore_errors=True)
        os.mkdir(d)
        return d

    def assertSameAsReference(self, directory):
        self.assertEqual(maps(directory), maps(self.reference))
        _, mismatch, errors = filecmp.cmpfiles(self.reference, directory, maps(self.reference),
                                               shallow=False)
        self.assertEqual(mismatch + errors, [])
        # Nothing but the maps (and the stats) is left: no temporary files.
        self.assertEqual([f for f in os.listdir(directory)
                          if not f.endswith(".vismap") and f != "stats.json"], [])

    def start_and_stop(self, directory, sig, at_least):
        """Starts the sequence on one thread, sends `sig` once `at_least` maps exist."""
        p = subprocess.Popen([PBRT, "--quiet", "--threads", "1", self.scene], cwd=directory,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 120
        while time.time() < deadline and p.poll() is None:
            if len(maps(directory)) >= at_least:
                break
            time.sleep(0.01)
        self.assertIsNone(p.poll(), "the run ended before it could be stopped")
        p.send_signal(sig)
        out, err = p.communicate(timeout=120)
        return p.returncode, out, err

    def test_sigkill_then_resume_gives_the_same_bytes(self):
        d = self.fresh("killed")
        rc, _, _ = self.start_and_stop(d, signal.SIGKILL, 200)
        self.assertEqual(rc, -signal.SIGKILL)
        done = len(maps(d))
        self.assertGreater(done, 0)
        self.assertLess(done, FRAMES)
        r = run([PBRT, "--quiet", "--resume", "--stats", "stats.json", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "stats.json")) as f:
            stats = json.load(f)
        # Every map the killed run finished is kept; only the rest is rendered.
        self.assertGreaterEqual(stats["frames_resumed"], done)
        self.assertEqual(stats["frames_resumed"] + stats["frames"], FRAMES)
        self.assertSameAsReference(d)

    def test_sigint_stops_after_the_frames_in_flight_then_resume(self):
        d = self.fresh("interrupted")
        rc, _, err = self.start_and_stop(d, signal.SIGINT, 200)
        self.assertEqual(rc, 130, err)
        self.assertIn("--resume", err)
        done = maps(d)
        self.assertLess(len(done), FRAMES)
        # Every file there is whole (a reader decodes it), none partial.
        for f in done:
            self.assertEqual(len(open(os.path.join(d, f), "rb").read()),
                             os.path.getsize(os.path.join(self.reference, f)))
        r = run([PBRT, "--resume", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("resumed: %d frames were already complete" % len(done), r.stdout)
        self.assertSameAsReference(d)

    def test_sigterm_while_loading_ends_the_process_at_once_with_130(self):
        # Signals are deferred only while frames render: a scene that never finishes loading
        # (here a FIFO nobody writes to) must not make SIGTERM (timeout(1), a scheduler) or
        # Ctrl-C ineffective.
        d = self.fresh("loading")
        fifo = os.path.join(d, "scene.pbrt")
        os.mkfifo(fifo)
        for sig in (signal.SIGTERM, signal.SIGINT):
            p = subprocess.Popen([PBRT, "--quiet", fifo], cwd=d, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE)
            time.sleep(0.3)
            self.assertIsNone(p.poll())
            p.send_signal(sig)
            _, err = p.communicate(timeout=10)
            # At once, with the status a stopped run has, saying so.
            self.assertEqual(p.returncode, 130)
            self.assertIn("pbrt: stopped by %s" % signal.Signals(sig).name, err.decode())

    def test_resume_rerenders_corrupt_truncated_and_foreign_files(self):
        d = self.fresh("damaged")
        for f in maps(self.reference):
            shutil.copy(os.path.join(self.reference, f), d)
        # A truncated file, a flipped byte (the CRC catches it), another frame's map under this
        # frame's name, and a missing one.
        with open(os.path.join(d, "t.10.vismap"), "r+b") as f:
            f.truncate(40)
        with open(os.path.join(d, "t.11.vismap"), "r+b") as f:
            f.seek(150)
            b = f.read(1)
            f.seek(150)
            f.write(bytes([b[0] ^ 0x10]))
        shutil.copy(os.path.join(d, "t.13.vismap"), os.path.join(d, "t.12.vismap"))
        os.remove(os.path.join(d, "t.14.vismap"))
        r = run([PBRT, "--quiet", "--resume", "--stats", "stats.json", self.scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "stats.json")) as f:
            stats = json.load(f)
        self.assertEqual(stats["frames"], 4)
        self.assertEqual(stats["frames_resumed"], FRAMES - 4)
        self.assertSameAsReference(d)

    def test_resume_parameter_of_the_sequence_renderer(self):
        d = self.fresh("parameter")
        for f in maps(self.reference)[:1000]:
            shutil.copy(os.path.join(self.reference, f), d)
        scene = os.path.join(d, "resume.pbrt")
        with open(scene, "w") as f:
            f.write(SCENE.replace('"integer meshshape" 0', '"integer meshshape" 0 "bool resume" true'))
        r = run([PBRT, "--quiet", "--stats", "stats.json", scene], d)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "stats.json")) as f:
            self.assertEqual(json.load(f)["frames_resumed"], 1000)
        os.remove(scene)
        self.assertSameAsReference(d)

    def assertOnlyWholeMaps(self, directory):
        # Every file that exists is whole; nothing partial under a final name, no temporaries.
        for f in os.listdir(directory):
            self.assertTrue(f.endswith(".vismap"), f)
            self.assertTrue(filecmp.cmp(os.path.join(directory, f),
                                        os.path.join(self.reference, f), shallow=False), f)

    def test_full_disk_stops_the_run_naming_the_file(self):
        d = self.fresh("full")
        # A 256 KiB file system holds a fraction of the maps.
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", d],
                           capture_output=True, text=True)
        if r.returncode != 0:
            skip_or_fail(self, "cannot mount a small tmpfs here: " + r.stderr.strip())
        try:
            r = run([PBRT, "--quiet", "--threads", "1", self.scene], d)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertRegex(r.stderr, r"cannot write 't\.\d+\.vismap': No space left on device")
            self.assertGreater(len(maps(d)), 0)
            self.assertLess(len(maps(d)), FRAMES)
            self.assertOnlyWholeMaps(d)
        finally:
            subprocess.run(["umount", d])

    def test_file_size_limit_stops_the_run_naming_the_file(self):
        d = self.fresh("fsize")

        def limit():
            # No file may exceed 100 bytes (a map is larger): the first write fails, EFBIG.
            resource.setrlimit(resource.RLIMIT_FSIZE, (100, 100))

        r = run([PBRT, "--quiet", "--threads", "1", self.scene], d, preexec_fn=limit)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertRegex(r.stderr, r"cannot write 't\.\d+\.vismap': File too large")
        self.assertEqual(os.listdir(d), [])

    def test_missing_directory_names_the_file(self):
        d = self.fresh("nodir")
        scene = os.path.join(d, "s.pbrt")
        with open(scene, "w") as f:
            f.write(SCENE.replace('"t.vismap"', '"no/such/dir/t.vismap"'))
        r = run([PBRT, "--quiet", scene], d)
        self.assertEqual(r.returncode, 1)
        # Found when the film is created, before the first frame, at the parameter.
        self.assertRegex(r.stderr, r"s\.pbrt:1:\d+: error: cannot write 'no/such/dir/t\.vismap': "
                                   r"the directory 'no/such/dir' does not exist")

    def test_bad_frame_fails_alone_and_is_named(self):
        d = self.fresh("badframe")
        scene = os.path.join(d, "s.pbrt")
        with open(scene, "w") as f:
            f.write('Film "hemicube_vismap" "string filename" "p.vismap"\n'
                    'Sampler "hemicube_sampler"\nCamera "hemicube_camera"\n'
                    'SurfaceIntegrator "visibility"\n'
                    'Renderer "sequence_renderer"\n'
                    '  "point3 positions" [0 0 2  0 0 2.5  0 0 3]\n'
                    '  "vector3 views" [0 0 1  0 0 0  0 0 1]\n'
                    '  "vector3 ups" [0 1 0  0 1 0  0 1 0]\n'
                    'WorldBegin\nShape "sphere" "float radius" 0.5\nWorldEnd\n')
        r = run([PBRT, "--quiet", "--stats", "stats.json", scene], d)
        self.assertEqual(r.returncode, 1)
        self.assertIn("frame 1", r.stderr)
        self.assertEqual(maps(d), ["p.0.vismap", "p.2.vismap"])
        with open(os.path.join(d, "stats.json")) as f:
            self.assertEqual(json.load(f)["frames_failed"], [1])


if __name__ == "__main__":
    unittest.main(verbosity=2)
