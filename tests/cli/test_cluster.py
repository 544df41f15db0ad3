#!/usr/bin/env python3
"""Sharded sequences without a scheduler: pbrt --shard I/N --manifest over the bundled terrain,
the shards' files byte-identical to a single run's, pbrt-vismap verify on complete and damaged
shard sets, and the commands it prints repairing them. (tests/cluster/test_slurm.sh runs the
same through a real Slurm.)

Run by ctest with PBRT, PBRT_VISMAP and PBRT_SOURCE_DIR set."""
import filecmp
import os
import subprocess
import tempfile
import unittest

PBRT = os.environ["PBRT"]
PBRT_VISMAP = os.environ["PBRT_VISMAP"]
SCENE = os.path.join(os.environ["PBRT_SOURCE_DIR"], "scenes", "default.pbrt")
FRAMES = "0:120"


def pbrt(args, cwd):
    return subprocess.run([PBRT, "--quiet"] + args, cwd=cwd, capture_output=True, text=True,
                          timeout=300)


def verify(path):
    return subprocess.run([PBRT_VISMAP, "verify", path], capture_output=True, text=True,
                          timeout=120)


class Shards(unittest.TestCase):
    def test_shards_make_a_single_run_and_verify_repairs_damage(self):
        with tempfile.TemporaryDirectory() as d:
            single, shards = os.path.join(d, "single"), os.path.join(d, "shards")
            os.makedirs(single)
            os.makedirs(shards)
            self.assertEqual(pbrt(["--frames", FRAMES, SCENE], single).returncode, 0)
            for i in range(3):
                r = pbrt(["--frames", FRAMES, "--shard", "%d/3" % i, "--manifest",
                          "shard-%d-of-3.manifest" % i, SCENE], shards)
                self.assertEqual(r.returncode, 0, r.stderr)
            files = sorted(f for f in os.listdir(single) if f.endswith(".vismap"))
            self.assertEqual(len(files), 120)
            self.assertEqual(files, sorted(f for f in os.listdir(shards)
                                           if f.endswith(".vismap")))
            for f in files:
                self.assertTrue(filecmp.cmp(os.path.join(single, f), os.path.join(shards, f),
                                            shallow=False), f)
            r = verify(shards)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertIn("120 complete", r.stdout)
            # Damage: a lost file, a changed file, a lost manifest (shard 2: frames 80-119).
            os.remove(os.path.join(shards, "default.5.vismap"))
            with open(os.path.join(shards, "default.50.vismap"), "ab") as f:
                f.write(b"x")
            os.remove(os.path.join(shards, "shard-2-of-3.manifest"))
            r = verify(shards)
            self.assertEqual(r.returncode, 1)
            self.assertIn("frames to rerun: 5, 50, 80-119", r.stdout)
            self.assertIn("shard 2 of 3 has no manifest", r.stdout)
            # The commands it prints (each shard's own, with --resume) repair the set and
            # rewrite the shards' manifests, shard 2's included.
            commands = [l.strip() for l in r.stdout.splitlines() if l.strip().startswith("cd ")]
            self.assertEqual(len(commands), 3, r.stdout)
            self.assertIn("--shard 2/3", commands[2])
            self.assertIn("shard-2-of-3.manifest", commands[2])
            for c in commands:
                done = subprocess.run(c, shell=True, capture_output=True, text=True, timeout=300)
                self.assertEqual(done.returncode, 0, c + "\n" + done.stderr)
            for f in files:
                self.assertTrue(filecmp.cmp(os.path.join(single, f), os.path.join(shards, f),
                                            shallow=False), f)
            r = verify(shards)
            self.assertEqual(r.returncode, 0, r.stdout)

    def test_usage_errors(self):
        with tempfile.TemporaryDirectory() as d:
            for shard in ["3/3", "1", "a/b", "-1/2"]:
                r = pbrt(["--shard", shard, SCENE], d)
                self.assertEqual(r.returncode, 2, shard)
                self.assertIn("--shard", r.stderr)
            still = os.path.join(d, "still.pbrt")
            with open(still, "w") as f:
                f.write('Film "image" "string filename" "%s/x.exr" "integer xresolution" 4 '
                        '"integer yresolution" 4\nWorldBegin\nWorldEnd\n' % d)
            r = pbrt(["--shard", "0/2", still], d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("sequence_renderer", r.stderr)
            r = verify(d)
            self.assertEqual(r.returncode, 1)
            self.assertIn("no *.manifest file", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
