#!/usr/bin/env python3
"""Claims of the README and docs that hold as written: every test they cite exists, the counts
they give for the bundled terrain and the pbrt-v2 bunny are the counts of the files, the
claim that the hardware and software PRT images agree states its conditions, and the figures
that are a test's parameters or tolerances (not measurements, so not generated) are the
test's.

Run by ctest with PBRT_SOURCE_DIR and PBRT_SHARED_SCENES_DIR set."""
import glob
import os
import re
import unittest

SOURCE = os.environ["PBRT_SOURCE_DIR"]
SHARED = os.environ["PBRT_SHARED_SCENES_DIR"]


def read(path):
    with open(os.path.join(SOURCE, path)) as f:
        return f.read()


def documents():
    return ["README.md"] + sorted(os.path.relpath(p, SOURCE)
                                  for p in glob.glob(os.path.join(SOURCE, "docs", "*.md")))


def mesh_counts(path):
    """(vertices, vertices no triangle uses) of the one trianglemesh in a pbrt file."""
    with open(path) as f:
        text = f.read()

    def numbers(name):
        return text.split('"%s"' % name, 1)[1].split("[", 1)[1].split("]", 1)[0].split()

    vertices = len(numbers("point P")) // 3
    used = {int(i) for i in numbers("integer indices")}
    return vertices, vertices - len(used)


def flat(text):
    """Text with its line breaks (and a scene file's comment marks) folded into spaces."""
    return re.sub(r"\s*\n#?\s*", " ", text)


class Claims(unittest.TestCase):
    def test_every_cited_test_exists(self):
        sources = ""
        for path in glob.glob(os.path.join(SOURCE, "tests", "**", "*.cpp"), recursive=True):
            with open(path) as f:
                sources += f.read()
        defined = set(re.findall(r"TEST(?:_P|_F)?\(\s*(\w+),\s*(\w+)\)", sources))
        cited = set()
        for doc in documents():
            cited |= {(m.group(1), m.group(2), doc)
                      for m in re.finditer(r"`([A-Z]\w+)\.([A-Z]\w+)`", read(doc))}
        self.assertTrue(cited)
        for suite, name, doc in sorted(cited):
            self.assertIn((suite, name), defined, "%s cites %s.%s" % (doc, suite, name))

    def test_bunny_counts(self):
        vertices, unused = mesh_counts(os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt"))
        frames = vertices - unused
        self.assertEqual((vertices, unused), (35947, 1113))
        readme = flat(read("README.md"))
        self.assertIn("all {:,} vertices of the bunny".format(vertices), readme)
        self.assertIn("{:,} frames ({:,} of the {:,} vertices belong to no triangle".format(
            frames, unused, vertices), flat(read("docs/vismaps.md")))
        scene = flat(read("scenes/bunny-vertices.pbrt"))
        self.assertIn("{:,} of its {:,} vertices belong to no triangle".format(unused, vertices),
                      scene)
        self.assertIn("{:,} frames".format(frames), scene)
        # 96 is how many fall within frames 0-1999, not the bunny's count.
        for path in documents() + ["scenes/bunny-vertices.pbrt"]:
            self.assertNotRegex(flat(read(path)), r"\b96\b (of its |of the )?vertices", path)

    def test_terrain_counts(self):
        vertices, _ = mesh_counts(os.path.join(SOURCE, "scenes", "geometry", "terrain.pbrt"))
        self.assertIn("the {:,} vertices of a bundled terrain".format(vertices),
                      flat(read("README.md")))

    def test_prt_agreement_states_its_conditions(self):
        readme = flat(read("README.md"))
        claim = readme[readme.index("`diffuseprt` ray traces the result"):]
        claim = claim[:claim.index("See [docs/prt.md]")]
        self.assertIn("agree to float rounding", claim)
        for condition in ["pixel-centre samples", '"integer supersample" 1',
                          "`PrtRender.HardwareAndSoftwareAgree`", "as a scene such as prt-teapot"]:
            self.assertIn(condition, claim)

    # Figures that are a test's own parameters or tolerances, not measurements: the docs quote
    # them as the tests have them.
    def test_egl_and_osmesa_frames_are_the_tests(self):
        test = read("tests/cli/test_hardware.py")
        frames = re.search(r'"--frames", "0:(\d+)"', test).group(1)
        self.assertIn('"%s frame(s): 0 of"' % frames, test)
        for path in ("bench/hardware.md.in", "docs/hardware.md"):
            self.assertIn("byte-identical maps (%s terrain frames, tested)" % frames,
                          flat(read(path)), path)

    def test_gl_cross_check_allowance_is_the_tests(self):
        test = read("tests/integration/vismap_references_test.cpp")
        divisor = int(re.search(r'accel\(\) == "gl"\)\s*EXPECT_LE\(wrong, decided / (\d+)\)',
                                test).group(1))
        allowed = "at most %g%% allowed" % (100 / divisor)
        for path in ("bench/exact.md.in", "docs/exact.md"):
            self.assertIn(allowed, read(path), path)

    def test_reference_brackets_are_the_tests(self):
        test = read("tests/core/hemicube_test.cpp")
        doc = flat(read("docs/hemicube.md"))

        def constant(pattern):
            return re.search(pattern, test).group(1)

        width = constant(r"constexpr double kMaxBracketWidth = (\S+);")
        rounding = constant(r"constexpr double kSumRounding = (\S+);")
        depth = constant(r"constexpr int kBracketDepth = (\d+);")
        r = constant(r"Bracket hemicubeBracket\([^)]*\) \{\s*Bracket b;\s*const int r = (\d+);")
        theta = constant(r"const int thetaSteps = (\d+)")
        phi = constant(r"phiSteps = (\d+);")
        for text in ("the local hemicube's texels at R = %s" % r,
                     "%s x %s cells in (theta, phi)" % (theta, phi), "to %s levels" % depth,
                     "(to %s of summation rounding)" % rounding,
                     "narrower than %s (asserted)" % width):
            self.assertIn(text, doc)


if __name__ == "__main__":
    unittest.main(verbosity=2)
