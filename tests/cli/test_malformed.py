#!/usr/bin/env python3
"""Malformed input through the real executables: every scene of tests/data/malformed/ and the
large or binary ones generated here make pbrt exit with status 1 and a located error
(file:line:col: error: ..., the source line, a caret), and every damaged vismap makes
pbrt-vismap info/stats/decode/diff exit with status 1 naming the file (and the byte offset of a
format error). Nothing may crash (a signal), hang (the timeout), take more than a few seconds or
more memory than RLIMIT_AS allows, or leave files behind.

The scenes that pbrt accepts with a warning are in tests/data/malformed/accepted/: they must
exit 0 with that warning.

Run by ctest with PBRT, PBRT_VISMAP and PBRT_SOURCE_DIR set."""
import os
import random
import re
import resource
import shutil
import struct
import subprocess
import tempfile
import time
import unittest
import zlib

PBRT = os.environ["PBRT"]
VISMAP = os.environ["PBRT_VISMAP"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
DATA = os.path.join(SOURCE, "tests", "data", "malformed")
ACCEPTED = os.path.join(DATA, "accepted")

TIMEOUT = 20           # seconds: a hang
MAX_SECONDS = 5        # no malformed input may take longer than this
MEMORY = 4 << 30       # address space of each run (no GL back end is reached by these inputs)
MIB = 1 << 20


def limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def run(cmd, cwd):
    """(returncode, stdout, stderr, seconds) under the memory limit and the timeout."""
    start = time.monotonic()
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, timeout=TIMEOUT,
                       preexec_fn=limit_memory)
    return (r.returncode, r.stdout.decode("utf-8", "replace"),
            r.stderr.decode("utf-8", "replace"), time.monotonic() - start)


# ---- scenes -----------------------------------------------------------------------------------

# file -> (line, key word of the message), or (file the error is in, line, key word).
SCENES = {
    "activetransform_bad_word.pbrt": (7, "ActiveTransform takes StartTime, EndTime or All"),
    "attribute_unknown_target.pbrt": (7, "unknown target \"camera\""),
    "attributebegin_closed_by_transformend.pbrt": (9, "does not match the AttributeBegin"),
    "attributeend_without_begin.pbrt": (8, "AttributeEnd without a matching AttributeBegin"),
    "bilinearmesh_index_out_of_range.pbrt": (7, "entry 3 is 4, but there are only 4 vertices"),
    "bilinearmesh_indices_not_quads.pbrt": (7, "not a multiple of 4"),
    "bool_bad_string.pbrt": (4, "takes true or false"),
    "bool_given_number.pbrt": (4, "takes true or false, not number 3"),
    "c_style_comment.pbrt": (6, "unexpected character '/'"),
    "camera_singular_transform.pbrt": (6, "singular"),
    "concattransform_fifteen_numbers.pbrt": (2, "needs 16 numbers, got 15"),
    "declaration_one_word.pbrt": (7, "malformed parameter declaration"),
    "declaration_three_words.pbrt": (7, "malformed parameter declaration"),
    "directive_lowercase.pbrt": (6, "did you mean 'WorldBegin'"),
    "disk_infinite_height.pbrt": (7, "must be finite"),
    "film_empty_filename.pbrt": (2, "must not be empty"),
    "film_huge_resolution.pbrt": (3, "resolution 1000000 is too large"),
    "film_negative_xresolution.pbrt": (3, "resolution -8 must be positive"),
    "film_odd_resolution.pbrt": (3, "resolution 7 is odd"),
    "film_resolutions_differ.pbrt": (3, "hemicube faces are square"),
    "film_zero_xresolution.pbrt": (3, "resolution 0 must be positive"),
    "float_1e999_radius.pbrt": (7, "is inf; it must be finite"),
    "float_given_bool.pbrt": (7, "takes numbers, not 'true'"),
    "float_given_string.pbrt": (7, "takes numbers, not string"),
    "identifier_bad_character.pbrt": (6, "unexpected character '$'"),
    "image_film_huge_resolution.pbrt": (2, "must be between 1 and 65536, got 2000000000"),
    "image_film_negative_resolution.pbrt": (2, "must be between 1 and 65536, got -640"),
    "import_missing_file.pbrt": (7, "no_such_file.pbrt': No such file or directory"),
    "include_cycle_a.pbrt": ("include_cycle_b.pbrt", 4, "Include cycle"),
    "include_cycle_b.pbrt": ("include_cycle_a.pbrt", 7, "Include cycle"),
    "include_directory.pbrt": (7, "is a directory"),
    "include_empty_name.pbrt": (7, "cannot open ''"),
    "include_error_inside.pbrt": ("include_error_inside_part.pbrt", 3, "takes numbers"),
    "include_error_inside_part.pbrt": (3, "takes numbers"),
    "include_missing_argument.pbrt": (8, "expected a file name"),
    "include_missing_file.pbrt": (7, "no_such_file.pbrt': No such file or directory"),
    "include_self.pbrt": (7, "Include cycle"),
    "integer_given_1e999.pbrt": (3, "takes integers, not 1e999"),
    "integer_given_fraction.pbrt": (3, "takes integers, not 8.5"),
    "integer_given_string.pbrt": (3, "takes numbers, not string \"abc\""),
    "integer_overflow.pbrt": (3, "takes integers, not 99999999999999999999"),
    "integrator_unknown_accelerator.pbrt": (6, "unknown accelerator 'kdtreee'"),
    "lookat_eye_is_look.pbrt": (2, "the eye and the look-at point are the same"),
    "lookat_too_few_numbers.pbrt": (2, "needs 9 numbers, got 8"),
    "lookat_up_parallel.pbrt": (2, "parallel to the viewing direction"),
    "loopsubdiv_huge_nlevels.pbrt": (7, "30 levels of subdivision"),
    "loopsubdiv_index_out_of_range.pbrt": (7, "entry 5 is 7, but there are only 4 vertices"),
    "loopsubdiv_negative_levels.pbrt": (7, "it must be >= 0"),
    "loopsubdiv_vertex_twice.pbrt": (7, "uses a vertex twice"),
    "makenamedmaterial_without_type.pbrt": (7, "missing the \"string type\" parameter"),
    "namedmaterial_unknown.pbrt": (7, "unknown material \"gold\""),
    "nested_brackets.pbrt": (7, "unterminated array"),
    "number_exponent_without_digits.pbrt": (7, "bad number '1e'"),
    "number_hex.pbrt": (7, "bad number '0x10'"),
    "number_lone_minus.pbrt": (7, "bad number '-'"),
    "number_two_dots.pbrt": (7, "bad number '1.2.3'"),
    "number_where_directive.pbrt": (6, "expected a directive, found number 42"),
    "objectbegin_nested.pbrt": (8, "ObjectBegin cannot be nested"),
    "objectbegin_twice.pbrt": (9, "is already defined"),
    "objectend_without_begin.pbrt": (7, "ObjectEnd without a matching ObjectBegin"),
    "objectinstance_inside_object.pbrt": (11, "ObjectInstance inside the definition"),
    "objectinstance_unknown.pbrt": (10, "unknown object \"b\""),
    "parameter_empty_array.pbrt": (7, "needs exactly one value, got 0"),
    "parameter_without_value.pbrt": (8, "needs a value"),
    "parameter_wrong_declared_type.pbrt": (3, "must be 'integer xresolution'"),
    "plugin_name_absolute_path.pbrt": (5, "is not a valid plugin name"),
    # An empty name is taken as no Sampler directive at all (the default, stratified), which
    # the hemicube camera then refuses.
    "plugin_name_empty.pbrt": (4, "a sampler name must not be empty"),
    "plugin_name_relative_path.pbrt": (2, "is not a valid plugin name"),
    "plugins_incompatible.pbrt": (2, "needs a camera that provides 'hemicube-rays'"),
    "plymesh_directory.pbrt": (7, "cannot read PLY file"),
    "plymesh_empty_face.pbrt": (7, "has no vertices"),
    "plymesh_huge_vertex_count.pbrt": (7, "runs past the end of the file"),
    "plymesh_index_out_of_range.pbrt": (7, "uses vertex 9, but there are only 3 vertices"),
    "plymesh_list_longer_than_file.pbrt": (7, "runs past the end of the file"),
    "plymesh_missing_file.pbrt": (7, "No such file or directory"),
    "plymesh_negative_list_count.pbrt": (7, "not a whole number >= 0"),
    "plymesh_no_end_header.pbrt": (7, "no end_header line"),
    "plymesh_no_filename.pbrt": (7, "needs parameter 'string filename'"),
    "plymesh_not_a_ply.pbrt": (7, "Incorrect magic number"),
    "plymesh_truncated.pbrt": (7, "runs past the end of the file"),
    "plymesh_unknown_type_no_end_header.pbrt": (7, "no end_header line"),
    "point3_odd_count.pbrt": (7, "8 values, not a multiple of 3"),
    "rgb_two_values.pbrt": (7, "2 values, not a multiple of 3"),
    "rotate_infinite_angle.pbrt": (7, "non-finite transform"),
    "rotate_zero_axis.pbrt": (7, "rotation axis has zero length"),
    "sampler_huge_resolution.pbrt": (4, "resolution 1000000 is too large"),
    "sampler_negative_resolution.pbrt": (4, "resolution -4 must be positive"),
    "sampler_resolutions_differ.pbrt": (4, "hemicube faces are square"),
    "sampler_zero_pixelsamples.pbrt": (3, "got 0"),
    "scale_nan.pbrt": (8, "non-finite transform"),
    "sequence_bad_orientation.pbrt": (6, "not \"outwards\""),
    "sequence_frames_reversed.pbrt": (7, "0 <= A <= B"),
    "sequence_meshshape_and_positions.pbrt": (6, "not both"),
    "sequence_meshshape_negative.pbrt": (6, "must be -1 or a shape index"),
    "sequence_meshshape_out_of_range.pbrt": (6, "is 5, but the scene has only 1 shape"),
    "sequence_negative_normaloffset.pbrt": (6, "must be finite and >= 0"),
    "sequence_no_positions.pbrt": (6, "needs 'point3 positions'"),
    "sequence_ups_count.pbrt": (7, "has 2 vectors for 1 positions"),
    "sequence_views_count.pbrt": (7, "has 1 vectors for 2 positions"),
    "spectrum_mixed_numbers_and_strings.pbrt": (7, "mixes numbers and strings"),
    "shape_misspelled.pbrt": (7, "unknown shape 'trianglemsh'; did you mean 'trianglemesh'?"),
    "shape_misspelled_in_object.pbrt": (8, "unknown shape 'sphree'; did you mean 'sphere'?"),
    "sphere_negative_phimax.pbrt": (7, "must be greater than 0"),
    "stratified_zero_xsamples.pbrt": (3, "got 0"),
    "stray_left_bracket.pbrt": (6, "expected a directive, found '['"),
    "stray_right_bracket.pbrt": (6, "expected a directive, found ']'"),
    "string_across_lines.pbrt": (7, "unterminated string"),
    "string_bad_escape.pbrt": (2, "unknown escape sequence"),
    "string_given_number.pbrt": (2, "takes strings, not number 5"),
    "string_where_directive.pbrt": (6, "malformed parameter declaration \"WorldBegin\""),
    "transform_seventeen_numbers.pbrt": (2, "needs 16 numbers, got 17"),
    "transformbegin_closed_by_attributeend.pbrt": (9, "does not match the TransformBegin"),
    "transformend_without_begin.pbrt": (7, "TransformEnd without a matching TransformBegin"),
    "translate_1e999.pbrt": (7, "non-finite transform"),
    "trianglemesh_float_indices.pbrt": (7, "must be integer"),
    "trianglemesh_index_huge.pbrt": (7, "entry 2 is 2147483647"),
    "trianglemesh_index_out_of_range.pbrt": (7, "entry 2 is 3, but there are only 3 vertices"),
    "trianglemesh_indices_not_triangles.pbrt": (7, "not a multiple of 3"),
    "trianglemesh_infinite_vertex.pbrt": (7, "vertex 1 is not finite"),
    "trianglemesh_negative_index.pbrt": (7, "is -1 (negative)"),
    "trianglemesh_normal_count.pbrt": (7, "has 2 normals"),
    "trianglemesh_uv_count.pbrt": (7, "has 2 pairs"),
    "trianglemesh_without_P.pbrt": (7, "needs parameter 'point3 P'"),
    "trianglemesh_without_indices.pbrt": (7, "needs parameter 'integer indices'"),
    "trianglemesh_zero_normal.pbrt": (7, "has zero length"),
    "truncated_after_directive.pbrt": (7, "found end of file"),
    "truncated_in_parameter_list.pbrt": (7, "found end of file"),
    "truncated_string.pbrt": (8, "unterminated string"),
    "unexpected_character.pbrt": (7, "unexpected character '@'"),
    "unknown_camera_plugin.pbrt": (5, "unknown camera 'fisheye'"),
    "unknown_directive.pbrt": (6, "unknown directive 'WorldBgin'"),
    "unknown_film_plugin.pbrt": (2, "did you mean 'hemicube_vismap'"),
    "unknown_parameter_type.pbrt": (7, "unknown parameter type 'colour'"),
    "unknown_renderer_plugin.pbrt": (6, "unknown renderer 'parallel_renderer'"),
    "unknown_shape_type.pbrt": (7, "unknown shape 'teapot'; known: 'trianglemesh'"),
    # The ']' is missing: the array runs on into the next declaration.
    "unterminated_bracket.pbrt": (8, "takes numbers, not string \"integer indices\""),
    "vismap_film_zero_yresolution.pbrt": (2, "must be between 1 and 16384, got 0"),
}

# Accepted with a warning (exit 0): file -> a word of the warning (None: no warning at all).
ACCEPTED_SCENES = {
    "coordsystransform_unknown.pbrt": "unknown coordinate system 'nowhere'",
    # pbrt-v4 ends the world at the end of the file; pbrt-v2 did too. Not an error case.
    "missing_worldend.pbrt": None,
    "sampler_after_worldbegin.pbrt": "Sampler after WorldBegin",
    "searchpath.pbrt": "SearchPath is ignored",
    "shape_before_worldbegin.pbrt": "Shape before WorldBegin",
    "unbalanced_attribute_begin.pbrt": "AttributeBegin without a matching AttributeEnd",
    "unbalanced_transform_begin.pbrt": "TransformBegin without a matching TransformEnd",
    "unknown_integrator_plugin.pbrt": "'igi' is not in this build",
    "unknown_parameter_name.pbrt": "'integer resolutoin' is not used",
    "unsupported_shape.pbrt": "'cylinder' is not supported by this build",
    "worldbegin_twice.pbrt": "WorldBegin again",
    "worldend_without_worldbegin.pbrt": "WorldEnd without WorldBegin",
}

OPTIONS = ('Film "hemicube_vismap" "string filename" "out.vismap"\n'
           '    "integer xresolution" 8 "integer yresolution" 8\n'
           'Sampler "hemicube_sampler"\n'
           'Camera "hemicube_camera"\n')  # four lines


class SceneCase(unittest.TestCase):
    def setUp(self):
        self.cwd = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.cwd)

    def assertLocatedError(self, scene, where, line, word, check=True):
        """pbrt SCENE (and pbrt --check SCENE) fail with status 1 and an error at where:line."""
        expected = None
        with open(where, "rb") as f:
            lines = f.read().split(b"\n")
        if line <= len(lines):
            expected = lines[line - 1].rstrip(b"\r").decode("utf-8", "replace")
        for cmd in ([PBRT, scene], [PBRT, "--check", scene]) if check else ([PBRT, scene],):
            cwd = tempfile.mkdtemp(dir=self.cwd)
            rc, _, err, seconds = run(cmd, cwd)
            self.assertEqual(rc, 1, (cmd, rc, err[-2000:]))  # not a signal (< 0), not a hang
            self.assertLess(seconds, MAX_SECONDS, cmd)
            self.assertEqual(os.listdir(cwd), [], cmd)  # a failed scene writes nothing
            shutil.rmtree(cwd)
            errors = [l for l in err.splitlines() if ": error: " in l]
            self.assertTrue(errors, err[-2000:])
            out = err.splitlines()
            first = out.index(errors[0])
            if first > 0:  # only warnings (with their source lines) come before the error
                self.assertRegex(out[0], r"^.+:\d+:\d+: warning: ")
            m = re.match(r"^%s:(\d+):(\d+): error: (.*)$" % re.escape(where), out[first])
            self.assertIsNotNone(m, out[first][:500])
            self.assertEqual(int(m.group(1)), line, out[first][:500])
            self.assertIn(word, m.group(3))
            self.assertNotIn("\x00", out[first])  # the message is whole
            if expected is not None and "\x00" in expected:
                # The source line is printed raw, and printing stops at its NUL (the message is
                # one C string): no caret can follow.
                continue
            # The source line and a caret under the column.
            self.assertGreater(len(out), first + 2, err[-2000:])
            shown, caret = out[first + 1], out[first + 2]
            self.assertTrue(shown.startswith("    "), shown)
            self.assertRegex(caret, r"^    [ \t]*\^$")
            if expected is not None and len(expected) <= 160 and expected.isprintable():
                self.assertEqual(shown, "    " + expected)
                self.assertEqual(len(caret) - 5, int(m.group(2)) - 1, (shown, caret))


class CommittedScenes(SceneCase):
    def test_the_table_lists_every_file(self):
        files = sorted(f for f in os.listdir(DATA) if f.endswith(".pbrt"))
        self.assertEqual(files, sorted(SCENES))
        self.assertGreaterEqual(len(files), 60)
        accepted = sorted(f for f in os.listdir(ACCEPTED) if f.endswith(".pbrt"))
        self.assertEqual(accepted, sorted(ACCEPTED_SCENES))

    def test_each_fails_with_a_located_error(self):
        for name, expected in sorted(SCENES.items()):
            where, line, word = expected if len(expected) == 3 else (name,) + expected
            with self.subTest(scene=name):
                self.assertLocatedError(os.path.join(DATA, name), os.path.join(DATA, where),
                                        line, word)

    def test_accepted_with_a_warning(self):
        for name, warning in sorted(ACCEPTED_SCENES.items()):
            with self.subTest(scene=name):
                cwd = tempfile.mkdtemp(dir=self.cwd)
                rc, _, err, seconds = run([PBRT, "--quiet", os.path.join(ACCEPTED, name)], cwd)
                self.assertEqual(rc, 0, err)
                self.assertLess(seconds, MAX_SECONDS)
                if warning is None:
                    self.assertEqual(err, "")
                else:
                    path = re.escape(os.path.join(ACCEPTED, name))
                    self.assertRegex(err, r"(?m)^%s:\d+:\d+: warning: .*%s" %
                                     (path, re.escape(warning)))
                self.assertEqual(os.listdir(cwd), ["out.vismap"])
                shutil.rmtree(cwd)


class GeneratedScenes(SceneCase):
    """Inputs too large or too binary to commit, written here."""

    def write(self, name, data):
        path = os.path.join(self.dir, name)
        with open(path, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        return path

    def setUp(self):
        super().setUp()
        self.dir = tempfile.mkdtemp()

    def tearDown(self):
        super().tearDown()
        shutil.rmtree(self.dir)

    def test_a_100_mb_token(self):
        big = 100 * MIB
        for name, text, column in [
                ("identifier", "WorldBegin\n" + "A" * big + "\nWorldEnd\n", 1),
                ("string", 'WorldBegin\nShape "' + "s" * big + '"\nWorldEnd\n', 7),
                ("number", "WorldBegin\nTranslate 1" + "0" * big + " 0 0\nWorldEnd\n", 11),
                ("fraction", "WorldBegin\nScale 0." + "5" * big + " 1 1\nWorldEnd\n", 7)]:
            with self.subTest(token=name):
                scene = self.write("token_100mb_%s.pbrt" % name, OPTIONS + text)
                self.assertLocatedError(scene, scene, 6, "token longer than 67108864 bytes",
                                        check=False)
                os.remove(scene)

    def test_deep_attribute_nesting(self):
        world = "WorldBegin\n" + "AttributeBegin\n" * 10000 + 'Shape "sphere"\n'
        # One AttributeEnd too many, 10000 levels deep.
        scene = self.write("nesting_10000_extra_end.pbrt",
                           OPTIONS + world + "AttributeEnd\n" * 10001 + "WorldEnd\n")
        self.assertLocatedError(scene, scene, 4 + 1 + 10000 + 1 + 10001,
                                "AttributeEnd without a matching AttributeBegin")
        # Never closed: accepted, with a warning per open block.
        scene = self.write("nesting_10000_open.pbrt", OPTIONS + world + "WorldEnd\n")
        rc, _, err, seconds = run([PBRT, "--quiet", scene], self.cwd)
        self.assertEqual(rc, 0, err[-2000:])
        self.assertLess(seconds, MAX_SECONDS)
        self.assertEqual(err.count("AttributeBegin without a matching AttributeEnd"), 10000)
        os.remove(os.path.join(self.cwd, "out.vismap"))
        # 100 MB of AttributeBegin: refused at the depth limit (it took more than 4 GiB).
        scene = self.write("nesting_100mb.pbrt",
                           OPTIONS + "WorldBegin\n" + "AttributeBegin\n" * (100 * MIB // 15))
        self.assertLocatedError(scene, scene, 4 + 1 + 100001, "nested deeper than 100000")

    def test_attribute_defaults_cannot_multiply_memory(self):
        # A 2 MB default saved by 10000 blocks, or copied to 10000 shapes, took more than
        # 4 GiB: large defaults are refused, and so is nesting that saves too many copies.
        values = "[" + " 1" * 1000000 + "]\n"
        for name, tail in [("nested", "AttributeBegin\n" * 10000 + 'Shape "sphere"\n'),
                           ("shapes", 'Shape "sphere"\n' * 10000)]:
            with self.subTest(case=name):
                scene = self.write("defaults_%s.pbrt" % name, OPTIONS + "WorldBegin\n" +
                                   'Attribute "shape" "float big" ' + values + tail)
                self.assertLocatedError(scene, scene, 6, "the defaults hold more than 64 KiB")
        values = "[" + " 1" * 7000 + "]\n"  # under the limit, but saved by 10000 blocks
        scene = self.write("defaults_deep.pbrt", OPTIONS + "WorldBegin\n" +
                           'Attribute "shape" "float big" ' + values +
                           "AttributeBegin\n" * 10000 + 'Shape "sphere"\n')
        rc, _, err, _ = run([PBRT, "--check", scene], self.cwd)
        m = re.search(r":(\d+):1: error: AttributeBegin: (\d+) nested blocks", err)
        self.assertIsNotNone(m, err[-2000:])
        self.assertLocatedError(scene, scene, int(m.group(1)), "would hold more than 256 MiB")

    def test_many_parameters(self):
        # Each parameter is compared with those before it: 200000 took minutes.
        params = "".join('"float p%d" 1\n' % i for i in range(200000))
        scene = self.write("many_parameters.pbrt",
                           OPTIONS + 'WorldBegin\nShape "sphere"\n' + params + "WorldEnd\n")
        self.assertLocatedError(scene, scene, 6 + 1025, "more than 1024 parameters")
        scene = self.write("many_attribute_parameters.pbrt",
                           OPTIONS + 'WorldBegin\nAttribute "shape"\n' + params)
        self.assertLocatedError(scene, scene, 6 + 1025, "more than 1024 parameters")

    def test_include_chain_100_deep(self):
        for i in range(100):
            text = 'Include "deep_%03d.pbrt"\n' % (i + 1)
            if i == 0:
                text = OPTIONS + "WorldBegin\n" + text + "WorldEnd\n"
            self.write("deep_%03d.pbrt" % i, text)
        self.write("deep_100.pbrt", 'Shape "sphere"\n')
        # The first file is at depth 1: the Include in file 64 would open a 66th.
        self.assertLocatedError(os.path.join(self.dir, "deep_000.pbrt"),
                                os.path.join(self.dir, "deep_064.pbrt"), 1,
                                "nested deeper than 64 files")

    def test_binary_garbage(self):
        cases = {
            "garbage": (b"\x00\x01\x02\xff\xfe\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xc3\x28",
                        1, "unexpected character '\\x00'"),
            "nul_in_directive": (OPTIONS.encode() + b"World\x00Begin\nWorldEnd\n",
                                 5, "unexpected character '\\x00'"),
            "invalid_utf8": (OPTIONS.encode() + b"World\xff\xfeBegin\nWorldEnd\n",
                             5, "unexpected character '\\xff'"),
            "utf16": ("\ufeffWorldBegin\n".encode("utf-16-le"), 1, "unexpected character"),
            # Control characters in a token are escaped in the message (a NUL ended it).
            "control_characters_in_a_string": (b'"abc\x00def\rghi"\n', 1,
                                               'found string "abc\\x00def\\x0dghi"'),
        }
        for name, (data, line, word) in sorted(cases.items()):
            with self.subTest(case=name):
                scene = self.write(name + ".pbrt", data)
                self.assertLocatedError(scene, scene, line, word)

    def test_random_bytes(self):
        for seed in range(8):
            with self.subTest(seed=seed):
                scene = self.write("random_%d.pbrt" % seed,
                                   random.Random(seed).randbytes(1 * MIB))
                for cmd in ([PBRT, scene], [PBRT, "--check", scene]):
                    rc, _, err, seconds = run(cmd, self.cwd)
                    self.assertEqual(rc, 1, err[-2000:])
                    self.assertLess(seconds, MAX_SECONDS)
                    self.assertRegex(err.splitlines()[0],
                                     r"^%s:\d+:\d+: error: " % re.escape(scene))

    def test_binary_ply_files(self):
        header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                  "property float x\nproperty float y\nproperty float z\nelement face %d\n"
                  "property list %s int vertex_indices\nend_header\n")
        vertices = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
        cases = {
            # assimp read past its buffer and crashed in triangulation (SIGSEGV)
            "list_past_the_end": (header % (3, 1, "uchar")).encode() + vertices + b"\xff" +
            b"\0" * 8,
            # assimp allocated 16 GiB for one face
            "list_of_4e9": (header % (3, 1, "uint")).encode() + vertices +
            struct.pack("<I", 0xFFFFFFFF) + b"\0" * 12,
            "negative_list_count": (header % (3, 1, "int")).encode() + vertices +
            struct.pack("<i", -5) + b"\0" * 12,
            # assimp allocated for 4e9 vertices
            "4e9_vertices": (header % (4000000000, 1, "uchar")).encode() + vertices,
            "truncated_vertices": (header % (3, 1, "uchar")).encode() + vertices[:20],
            "index_out_of_range": (header % (3, 1, "uchar")).encode() + vertices + b"\x03" +
            struct.pack("<3i", 0, 1, 7),
        }
        for name, data in sorted(cases.items()):
            with self.subTest(case=name):
                self.write(name + ".ply", data)
                scene = self.write("ply_%s.pbrt" % name, OPTIONS + "WorldBegin\n" +
                                   'Shape "plymesh" "string filename" "%s.ply"\n' % name)
                self.assertLocatedError(scene, scene, 6, name + ".ply")

    def test_ply_element_without_properties(self):
        # Nothing to read in it, however many there are: accepted at once.
        for fmt, data in [("ascii", b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                          ("binary_little_endian",
                           struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\x03" +
                           struct.pack("<3i", 0, 1, 2))]:
            with self.subTest(format=fmt):
                self.write("junk.ply", (
                    "ply\nformat %s 1.0\nelement vertex 3\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\n"
                    "property list uchar int vertex_indices\nelement junk 1000000000000000000\n"
                    "end_header\n" % fmt).encode() + data)
                scene = self.write("junk.pbrt", OPTIONS + "WorldBegin\n" +
                                   'Shape "plymesh" "string filename" "junk.ply"\n')
                rc, out, err, seconds = run([PBRT, "--check", scene], self.cwd)
                self.assertEqual(rc, 0, err)
                self.assertIn("1 triangle,", out)
                self.assertLess(seconds, MAX_SECONDS)

    def test_missing_or_unreadable_scene_file(self):
        for path in [os.path.join(self.dir, "no_such_scene.pbrt"), self.dir, ""]:
            with self.subTest(path=path):
                rc, _, err, _ = run([PBRT, path], self.cwd)
                self.assertEqual(rc, 1, err)
                self.assertIn("cannot open scene file '%s'" % path, err)
                self.assertEqual(os.listdir(self.cwd), [])


# ---- vismaps ----------------------------------------------------------------------------------

MAGIC = b"\x89VISMAP\n"
HEADER = struct.Struct("<8sIIQBBBBIIIq3d3d3d")  # the 120-byte header (docs/formats.md)
assert HEADER.size == 120


def varint(n):
    out = bytearray()
    while n >= 0x80:
        out.append((n & 0x7F) | 0x80)
        n >>= 7
    out.append(n)
    return bytes(out)


def vismap(faces, frame_type=1, width=8, height=8, face_count=None, version=1, flags=0,
           layout=None, order=None, encoding=0, frame=0, position=(0, 0, 0), view=(0, 0, 1),
           up=(0, 1, 0), size=None, crc=None, extra=b""):
    """A vismap file: face streams (bytes) after the header; the size and the CRC are made
    right unless given."""
    layout = (0 if frame_type == 0 else 1) if layout is None else layout
    order = (0 if frame_type == 0 else 1) if order is None else order
    face_count = len(faces) if face_count is None else face_count
    body = HEADER.pack(MAGIC, version, flags, 0, frame_type, layout, order, encoding, width,
                       height, face_count, frame, *position, *view, *up)
    body += b"".join(struct.pack("<I", len(s)) + s for s in faces) + extra
    total = len(body) + 4 if size is None else size
    body = body[:16] + struct.pack("<Q", total) + body[24:]
    return body + struct.pack("<I", zlib.crc32(body) if crc is None else crc)


def reseal(data):
    """The bytes with the size field and the CRC made right (as a broken writer would)."""
    body = data[:16] + struct.pack("<Q", len(data)) + data[24:-4]
    return body + struct.pack("<I", zlib.crc32(body))


def patch(data, offset, fmt, value, seal=True):
    out = data[:offset] + struct.pack("<" + fmt, value) + data[offset + struct.calcsize(fmt):]
    return reseal(out) if seal else out


# A local 8 x 8 frame whose every texel is blocked: each face is 0 ones, then 64 zeros.
BLOCKED = [b"\x00\x40"] * 5

SCENE_FOR_VISMAP = """Film "hemicube_vismap" "string filename" "f.vismap"
    "integer xresolution" 8 "integer yresolution" 8
Sampler "hemicube_sampler"
Camera "hemicube_camera"
Renderer "sequence_renderer" "point3 positions" [0 0 0] "vector3 views" [0 0 1]
    "vector3 ups" [0 1 0]
WorldBegin
Translate 0.3 0.2 1.5
Shape "sphere" "float radius" 0.8
WorldEnd
"""


class Vismaps(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        with open(os.path.join(cls.tmp, "s.pbrt"), "w") as f:
            f.write(SCENE_FOR_VISMAP)
        rc, _, err, _ = run([PBRT, "--quiet", "s.pbrt"], cls.tmp)
        assert rc == 0, err
        cls.good = os.path.join(cls.tmp, "f.0.vismap")
        with open(cls.good, "rb") as f:
            cls.data = f.read()
        # The face table of the real file, for cuts inside its streams.
        pos, cls.faces = 120, []
        while pos < len(cls.data) - 4:
            n = struct.unpack_from("<I", cls.data, pos)[0]
            cls.faces.append((pos, n))
            pos += 4 + n

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_the_python_writer_matches_pbrt(self):
        streams = [self.data[p + 4:p + 4 + n] for p, n in self.faces]
        self.assertEqual(len(streams), 5)
        self.assertGreater(sum(len(s) for s in streams), 10)  # some runs, not a blank map
        self.assertEqual(vismap(streams), self.data)
        for data in (self.data, vismap(BLOCKED)):
            path = os.path.join(self.tmp, "ok.vismap")
            with open(path, "wb") as f:
                f.write(data)
            for cmd in (["info", path], ["stats", path], ["diff", path, path]):
                rc, _, err, _ = run([VISMAP] + cmd, self.tmp)
                self.assertEqual(rc, 0, (cmd, err))

    def cases(self):
        """name -> (bytes or None for no file, byte offset or None, key word, damage to the
        streams only: pbrt-vismap info, which reads no texels, accepts it)."""
        d, size = self.data, len(self.data)
        (first_face, first_length), (last_face, last_length) = self.faces[0], self.faces[-1]
        c = {}
        c["empty"] = (b"", 0, "truncated", False)
        # Cut at every header field and inside the face table and streams.
        cuts = [1, 7, 8, 12, 16, 20, 24, 25, 26, 27, 28, 32, 36, 40, 48, 72, 96, 119, 120, 122,
                first_face + 4, first_face + 4 + first_length // 2, last_face,
                last_face + 4 + last_length // 2, size - 4, size - 1]
        for n in cuts:
            c["truncated_at_%d" % n] = (d[:n], n, "truncated", False)
        c["truncated_in_a_stream_resealed"] = (
            reseal(d[:first_face + 4 + first_length // 2] + d[-4:]), first_face,
            "runs past the end of the data", False)
        c["wrong_magic"] = (b"\x88" + d[1:], 0, "not a vismap file", False)
        c["text_mode_magic"] = (d[:7] + b"\r\n" + d[8:], 0, "not a vismap file", False)
        c["png"] = (b"\x89PNG\r\n\x1a\n" + d[8:], 0, "not a vismap file", False)
        c["future_version"] = (patch(d, 8, "I", 3, seal=False), 8,
                               "format version 3 is newer than this reader", False)
        c["version_4294967295"] = (patch(d, 8, "I", 0xFFFFFFFF, seal=False), 8, "is newer",
                                   False)
        c["version_0"] = (patch(d, 8, "I", 0, seal=False), 8, "invalid format version 0", False)
        c["size_field_one_more"] = (patch(d, 16, "Q", size + 1, seal=False), size,
                                    "truncated: the file has %d of its %d bytes" %
                                    (size, size + 1), False)
        c["size_field_one_less"] = (patch(d, 16, "Q", size - 1, seal=False), size - 1,
                                    "1 unexpected byte(s) after the end", False)
        c["size_field_huge"] = (patch(d, 16, "Q", (1 << 64) - 1, seal=False), size,
                                "truncated", False)
        c["size_field_too_small"] = (patch(d, 16, "Q", 10, seal=False), 16,
                                     "smaller than the smallest vismap file", False)
        c["trailing_garbage"] = (d + b"garbage", size, "unexpected byte(s) after the end",
                                 False)
        c["crc_mismatch"] = (d[:first_face + 4] + bytes([d[first_face + 4] ^ 1]) +
                             d[first_face + 5:], size - 4, "checksum mismatch", False)
        c["crc_field_flipped"] = (d[:-1] + bytes([d[-1] ^ 0x80]), size - 4, "checksum mismatch",
                                  False)
        # Header fields, with the size and the CRC made right.
        c["frame_type_3"] = (patch(d, 24, "B", 3), 24, "unknown frame type 3", False)
        c["layout_mismatch"] = (patch(d, 25, "B", 0), 25, "layout 0 does not match", False)
        c["face_order_mismatch"] = (patch(d, 26, "B", 0), 26, "face order code 0", False)
        c["texel_encoding_reserved"] = (patch(d, 27, "B", 1), 27, "is reserved", False)
        c["texel_encoding_unknown"] = (patch(d, 27, "B", 9), 27, "unknown texel encoding 9",
                                       False)
        c["reserved_flag"] = (patch(d, 12, "I", 1), 12, "reserved flag bits", False)
        c["width_0"] = (patch(d, 28, "I", 0), 28, "width 0 is outside", False)
        c["height_0"] = (patch(d, 32, "I", 0), 32, "height 0 is outside", False)
        c["width_2_31"] = (patch(patch(d, 28, "I", 1 << 31), 32, "I", 1 << 31), 28,
                           "width 2147483648 is outside", False)
        c["width_4294967295"] = (patch(d, 28, "I", 0xFFFFFFFF), 28, "is outside", False)
        c["odd_local_resolution"] = (patch(patch(d, 28, "I", 7), 32, "I", 7), 28,
                                     "needs an even resolution", False)
        c["faces_not_square"] = (patch(d, 32, "I", 16), 32, "has square faces", False)
        c["image_over_the_texel_limit"] = (
            vismap([b"\x00\x01"], frame_type=0, width=1 << 15, height=1 << 14), 28,
            "exceed the limit of 16384 x 16384", False)
        c["face_count_0"] = (patch(d, 36, "I", 0), 36, "not 0", False)
        c["face_count_7"] = (patch(d, 36, "I", 7), 36, "not 7", False)
        c["face_count_huge"] = (patch(d, 36, "I", 0xFFFFFFFF), 36, "not 4294967295", False)
        c["position_nan"] = (patch(d, 48, "d", float("nan")), 48, "position is not finite",
                             False)
        c["view_infinite"] = (patch(d, 80, "d", float("inf")), 72, "view vector is not finite",
                              False)
        c["up_nan"] = (patch(d, 96, "d", float("nan")), 96, "up vector is not finite", False)
        c["face_length_beyond_the_file"] = (patch(d, first_face, "I", 0xFFFFFFF0), first_face,
                                            "runs past the end of the data", False)
        c["face_length_into_the_crc"] = (
            patch(d, last_face, "I", last_length + 1), last_face, "runs past the end", False)
        c["bytes_after_the_last_face"] = (reseal(d[:-4] + b"\x00" + d[-4:]), size - 4,
                                          "1 unexpected byte(s) after the last face", False)
        # The streams (docs/formats.md, texel encoding 0), in the first face: +X.
        def face0(stream):
            return vismap([stream] + BLOCKED[1:])
        runs = 124  # the first stream's first byte
        c["run_overflows_the_face"] = (face0(b"\x00\x41"), runs + 1,
                                       "run of 65 texels overflows the 64 declared texels", True)
        c["run_of_4294967295"] = (face0(b"\x00\xff\xff\xff\xff\x0f"), runs + 1, "overflows",
                                  True)
        c["zero_length_run"] = (face0(b"\x00\x20\x00\x20"), runs + 2, "zero-length run", True)
        c["varint_of_6_bytes"] = (face0(b"\x80\x80\x80\x80\x80\x01"), runs,
                                  "over-long run length", True)
        c["varint_over_32_bits"] = (face0(b"\xff\xff\xff\xff\x7f"), runs,
                                    "does not fit in 32 bits", True)
        c["varint_not_minimal"] = (face0(b"\x00\xc0\x00"), runs + 1, "non-minimal", True)
        c["stream_ends_inside_a_varint"] = (face0(b"\x00\x80"), runs + 2,
                                            "ends inside a run length", True)
        c["stream_ends_early"] = (face0(b"\x00\x20"), runs + 2,
                                  "ends after 32 of 64 texels", True)
        c["bytes_after_the_last_run"] = (face0(b"\x00\x40\x05"), runs + 2,
                                         "1 unexpected byte(s) after the last run", True)
        c["empty_stream"] = (face0(b""), runs, "ends after 0 of 64 texels", True)
        c["visible_below_the_horizon"] = (face0(b"\x40"), runs, "lies below the horizon", True)
        c["random_1mb"] = (random.Random(7).randbytes(MIB), 0, "not a vismap file", False)
        c["a_directory"] = (None, None, "it is a directory", False)
        c["missing"] = (None, None, "No such file or directory", False)
        return c

    def test_damaged_files_fail_cleanly(self):
        cases = self.cases()
        self.assertGreaterEqual(len(cases), 30)
        for name, (data, offset, word, streams_only) in sorted(cases.items()):
            with self.subTest(case=name):
                work = tempfile.mkdtemp(dir=self.tmp)
                path = os.path.join(work, name + ".vismap")
                if name == "a_directory":
                    os.mkdir(path)
                elif data is not None:
                    with open(path, "wb") as f:
                        f.write(data)
                out = os.path.join(work, "decoded")
                os.mkdir(out)
                commands = [["info", path], ["stats", path], ["stats", "--json", path],
                            ["decode", path, os.path.join(out, "d")],
                            ["diff", path, self.good], ["diff", self.good, path]]
                for cmd in commands:
                    rc, stdout, err, seconds = run([VISMAP] + cmd, work)
                    self.assertLess(seconds, MAX_SECONDS, cmd)
                    if streams_only and cmd[0] == "info":
                        self.assertEqual(rc, 0, err)  # reads the header and the face table
                        continue
                    self.assertEqual(rc, 1, (cmd, rc, err))  # not a signal, not a hang
                    first = err.splitlines()[0] if err else ""
                    prefix = "pbrt-vismap: error: %s: " % path
                    self.assertTrue(first.startswith(prefix), (cmd, first))
                    if offset is not None:
                        self.assertTrue(first[len(prefix):].startswith("byte %d: " % offset),
                                        (cmd, first))
                    self.assertIn(word, first, cmd)
                    self.assertEqual(os.listdir(out), [], cmd)  # decode wrote nothing
                shutil.rmtree(work)


if __name__ == "__main__":
    unittest.main(verbosity=2)
