#!/usr/bin/env python3
"""The layers of src/core, as docs/architecture.md draws them: a folder includes only its own
headers and those of the layers below it, and the core includes no GL or Embree header.

Run by ctest with PBRT_SOURCE_DIR set."""
import os
import re
import unittest

SOURCE = os.environ["PBRT_SOURCE_DIR"]
CORE = os.path.join(SOURCE, "src", "core")
# Bottom to top; a folder may include the folders of lower ranks (and its own).
RANK = {"runtime": 0, "geometry": 1, "hemicube": 2, "image": 2, "scene": 2, "plugin": 3,
        "vismap": 4, "pipeline": 4}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]', re.M)


def sources():
    for folder, _, files in os.walk(CORE):
        for name in files:
            if name.endswith((".h", ".cpp")):
                yield os.path.join(folder, name)


class Layers(unittest.TestCase):
    def test_every_folder_is_a_known_layer(self):
        folders = sorted(d for d in os.listdir(CORE) if os.path.isdir(os.path.join(CORE, d)))
        self.assertEqual(folders, sorted(RANK))
        stray = [f for f in os.listdir(CORE) if f.endswith((".h", ".cpp"))]
        self.assertEqual(stray, [], "sources belong in a layer's folder")

    def test_includes_go_down_only(self):
        wrong = []
        for path in sources():
            layer = os.path.relpath(path, CORE).split(os.sep)[0]
            with open(path) as f:
                text = f.read()
            for header in INCLUDE.findall(text):
                if not header.startswith("core/") or header == "core/version.h":
                    continue
                target = header.split("/")[1]
                self.assertIn(target, RANK, "%s includes %s" % (path, header))
                if target != layer and RANK[target] >= RANK[layer]:
                    wrong.append("%s includes %s" % (os.path.relpath(path, SOURCE), header))
        self.assertEqual(wrong, [])

    def test_no_gl_or_embree_header_in_the_core(self):
        wrong = []
        for path in sources():
            with open(path) as f:
                for header in INCLUDE.findall(f.read()):
                    if re.match(r"(GL/|EGL/|GLES|glad/|embree|gl/)", header):
                        wrong.append("%s includes %s" % (os.path.relpath(path, SOURCE), header))
        self.assertEqual(wrong, [])


if __name__ == "__main__":
    unittest.main(verbosity=2)
