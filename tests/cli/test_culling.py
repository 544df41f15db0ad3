#!/usr/bin/env python3
"""The visibility integrator's culling ("bool cull"): the maps of the bunny, the killeroo and
the terrain, local and global, through Embree with and without its robust mode and through
the object list, are byte for byte those of tracing every ray, and rays were culled."""
import filecmp
import json
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from prerequisites import skip_or_fail  # noqa: E402

PBRT = os.environ["PBRT"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
SHARED = os.environ["PBRT_SHARED_SCENES_DIR"]

MESHES = {
    "terrain": (os.path.join(SOURCE, "scenes", "geometry", "terrain.pbrt"), "0 2304"),
    "bunny": (os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt"), "0 1500"),
    "killeroo": (os.path.join(SHARED, "pbrt-v2", "geometry", "killeroo.pbrt"), "0 1500"),
}


def scene(mesh, camera, accelerator, cull, resolution=16, frames=None):
    path, default_frames = MESHES[mesh]
    return """Film "hemicube_vismap" "string filename" "maps.vismaps"
    "integer xresolution" {r} "integer yresolution" {r}
Sampler "hemicube_sampler"
Camera "{camera}"
SurfaceIntegrator "visibility" "bool cull" "{cull}"
Accelerator {accelerator}
Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "auto"
    "integer frames" [{frames}]
WorldBegin
Include "{path}"
WorldEnd
""".format(r=resolution, camera=camera, cull="true" if cull else "false",
           accelerator=accelerator, frames=frames or default_frames, path=path)


def render(directory, text):
    os.makedirs(directory)
    with open(os.path.join(directory, "s.pbrt"), "w") as f:
        f.write(text)
    r = subprocess.run([PBRT, "--quiet", "--stats", "stats.json", "s.pbrt"], cwd=directory,
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(directory, "stats.json")) as f:
        return json.load(f)


def same_bundles(a, b):
    names = sorted(os.listdir(a))
    return names == sorted(os.listdir(b)) and names and all(
        filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False) for n in names)


class Culling(unittest.TestCase):
    def check(self, mesh, camera, accelerator, **kw):
        if not os.path.exists(MESHES[mesh][0]):
            skip_or_fail(self, MESHES[mesh][0] + " is missing")
        with tempfile.TemporaryDirectory() as d:
            traced = render(os.path.join(d, "traced"), scene(mesh, camera, accelerator, False,
                                                            **kw))
            culled = render(os.path.join(d, "culled"), scene(mesh, camera, accelerator, True,
                                                            **kw))
            what = "%s %s %s" % (mesh, camera, accelerator)
            self.assertTrue(same_bundles(os.path.join(d, "traced", "maps.vismaps"),
                                         os.path.join(d, "culled", "maps.vismaps")), what)
            self.assertEqual(traced["rays_culled"], 0)
            self.assertGreater(culled["rays_culled"], 0, what)
            self.assertEqual(culled["rays_traced"] + culled["rays_culled"],
                             traced["rays_traced"], what)
            self.assertEqual(culled["rays_blocked"], traced["rays_blocked"], what)
            print("%-40s %5.1f%% of the rays culled" % (
                what, 100.0 * culled["rays_culled"] / traced["rays_traced"]), flush=True)

    def test_every_mesh_local_and_global_through_embree_robust_and_fast(self):
        for mesh in MESHES:
            for camera in ("hemicube_camera", "hemicube_camera_global"):
                for accelerator in ('"embree"', '"embree" "bool robust" "false"'):
                    with self.subTest(mesh=mesh, camera=camera, accelerator=accelerator):
                        self.check(mesh, camera, accelerator)

    def test_the_object_list(self):
        for camera in ("hemicube_camera", "hemicube_camera_global"):
            with self.subTest(camera=camera):
                self.check("terrain", camera, '"objectlist"', resolution=8, frames="0 300")


if __name__ == "__main__":
    unittest.main()
