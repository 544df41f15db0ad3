#!/usr/bin/env python3
"""exact_visibility's occlusion culling ("bool cull", on by default) on real meshes: at the
vertices of the bunny and the killeroo, in local and global frames, every map's exact
fractions (the header) agree with those of the union of every occluder to 1e-12, and its
texels to float rounding; and triangles were culled."""
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from prerequisites import skip_or_fail  # noqa: E402
from test_culling import render  # noqa: E402

PBRT = os.environ["PBRT"]
VISMAP = os.path.join(os.path.dirname(PBRT), "pbrt-vismap")
SHARED = os.environ["PBRT_SHARED_SCENES_DIR"]

MESHES = {
    "bunny": (os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt"), "0 40"),
    "killeroo": (os.path.join(SHARED, "pbrt-v2", "geometry", "killeroo.pbrt"), "0 40"),
}


def scene(mesh, camera, cull):
    path, frames = MESHES[mesh]
    return """Film "film_noop"
Camera "{camera}"
SurfaceIntegrator "exact_visibility" "string filename" "m.vismap"
    "integer xresolution" 16 "integer yresolution" 16 "bool cull" "{cull}"
Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "auto"
    "integer frames" [{frames}]
WorldBegin
Include "{path}"
WorldEnd
""".format(camera=camera, cull="true" if cull else "false", frames=frames, path=path)


def headers(directory):
    files = sorted(f for f in os.listdir(directory) if f.endswith(".vismap"))
    out = subprocess.run([VISMAP, "stats", "--json"] + files, cwd=directory, check=True,
                         capture_output=True, text=True).stdout
    return files, [json.loads(line) for line in out.splitlines()]


class ExactCulling(unittest.TestCase):
    def check(self, mesh, camera):
        if not os.path.exists(MESHES[mesh][0]):
            skip_or_fail(self, MESHES[mesh][0] + " is missing")
        with tempfile.TemporaryDirectory() as d:
            whole = render(os.path.join(d, "whole"), scene(mesh, camera, False))
            culled = render(os.path.join(d, "culled"), scene(mesh, camera, True))
            what = "%s %s" % (mesh, camera)
            self.assertEqual(int(whole["exact_culled_triangles"]), 0, what)
            self.assertGreater(int(culled["exact_culled_triangles"]), 0, what)
            self.assertEqual(whole["exact_candidate_triangles"],
                             culled["exact_candidate_triangles"], what)
            files_a, a = headers(os.path.join(d, "whole"))
            files_b, b = headers(os.path.join(d, "culled"))
            self.assertEqual(files_a, files_b)
            self.assertGreaterEqual(len(files_a), 30, what)
            worst = 0.0
            for name, x, y in zip(files_a, a, b):
                for key in ("exact_visible_fraction", "exact_cosine_weighted_visible_fraction"):
                    self.assertLessEqual(abs(x[key] - y[key]), 1e-12, "%s %s %s" % (what, name, key))
                    worst = max(worst, abs(x[key] - y[key]))
            r = subprocess.run([VISMAP, "diff", "--max-texels", "1000000", "--max-fraction-diff",
                                "1e-6", os.path.join(d, "whole"), os.path.join(d, "culled")],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            texel = re.search(r"a texel differs by at most ([0-9.e+-]+)", r.stdout)
            self.assertIsNotNone(texel, r.stdout)
            self.assertLessEqual(float(texel.group(1)), 1e-6, what)
            print("%-32s %d maps: fractions within %.1e, texels within %s; %.1f%% of %s "
                  "candidates culled" % (
                      what, len(files_a), worst, texel.group(1),
                      100.0 * int(culled["exact_culled_triangles"]) /
                      int(culled["exact_candidate_triangles"]),
                      culled["exact_candidate_triangles"]), flush=True)

    def test_bunny_local(self):
        self.check("bunny", "hemicube_camera")

    def test_bunny_global(self):
        self.check("bunny", "hemicube_camera_global")

    def test_killeroo_local(self):
        self.check("killeroo", "hemicube_camera")

    def test_killeroo_global(self):
        self.check("killeroo", "hemicube_camera_global")


if __name__ == "__main__":
    unittest.main(verbosity=2)
