#!/usr/bin/env python3
"""The command line as a user meets it: each subcommand's --help, the progress bar, --describe
and --list-plugins, the wording of messages, SIGTERM, and pbrt-vismap render's framing
(through the real executables)."""
import fcntl
import os
import pty
import re
import signal
import struct
import subprocess
import sys
import tempfile
import termios
import time
import unittest

from png_reader import read_png

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

PBRT = os.environ["PBRT"]
BIN = os.path.dirname(PBRT)
SOURCE = os.environ["PBRT_SOURCE_DIR"]
TOOLS = ["pbrt-vismap", "pbrt-image", "pbrt-prt"]


def run(args, cwd=None, env=None, timeout=300):
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


def commands_of(tool):
    """The commands a tool's full usage lists: lines of two spaces and a lower-case word."""
    r = run([os.path.join(BIN, tool), "--help"])
    assert r.returncode == 0, r.stderr
    return re.findall(r"^  ([a-z]+)\b", r.stdout, re.M)


class SubcommandHelp(unittest.TestCase):
    def test_every_subcommand_prints_its_own_usage_and_exits_0(self):
        for tool in TOOLS:
            commands = commands_of(tool)
            self.assertGreaterEqual(len(commands), 3, tool)
            for command in commands:
                for form in ([command, "--help"], [command, "-h"], ["help", command],
                             [command, "some-file", "--help"]):
                    with tempfile.TemporaryDirectory() as d:
                        r = run([os.path.join(BIN, tool)] + form, cwd=d)
                        what = " ".join([tool] + form)
                        self.assertEqual(r.returncode, 0, what + ": " + r.stderr)
                        self.assertEqual(r.stderr, "", what)
                        self.assertTrue(r.stdout.startswith("usage: %s %s" % (tool, command)),
                                        what + ": " + r.stdout)
                        # Only that command's entry, not the whole usage.
                        others = [c for c in commands if c != command]
                        self.assertFalse(any(re.search(r"^usage: .*\b%s\b" % o, r.stdout, re.M)
                                             for o in others), what)
                        self.assertLess(len(r.stdout.splitlines()), 20, what)
                        self.assertEqual(os.listdir(d), [], what + " wrote files")

    def test_help_for_an_unknown_command_is_a_usage_error(self):
        for tool in TOOLS:
            r = run([os.path.join(BIN, tool), "bogus", "--help"])
            self.assertEqual(r.returncode, 2, tool)
            self.assertIn("unknown command 'bogus'", r.stderr)


class Describe(unittest.TestCase):
    def documented_names(self):
        """(directive section, name) for every ### entry of docs/plugins.md."""
        names, section = [], None
        with open(os.path.join(SOURCE, "docs", "plugins.md")) as f:
            for line in f:
                if line.startswith("## "):
                    section = line[3:].strip()
                m = re.match(r"### `([^`]+)`", line)
                if m:
                    names.append((section, m.group(1)))
        return names

    def test_every_name_docs_plugins_md_documents_can_be_described(self):
        names = self.documented_names()
        sections = {s for s, _ in names}
        for wanted in ("Pixel filters", "Lights", "Materials", "Textures", "Camera"):
            self.assertIn(wanted, sections)
        for section, name in names:
            r = run([PBRT, "--describe", name])
            self.assertEqual(r.returncode, 0, "%s %s: %s" % (section, name, r.stderr))
            self.assertRegex(r.stdout, r'"%s"\n' % re.escape(name), section)

    def test_shapes_and_the_area_light_are_named_by_their_directives(self):
        r = run([PBRT, "--describe", "trianglemesh"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(r.stdout.startswith('Shape "trianglemesh"'), r.stdout)
        r = run([PBRT, "--describe", "cylinder"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("does not render", r.stdout)
        r = run([PBRT, "--describe", "area"])
        self.assertTrue(r.stdout.startswith('AreaLightSource "area"'), r.stdout)
        r = run([PBRT, "--describe", "box"])
        self.assertTrue(r.stdout.startswith('PixelFilter "box"'), r.stdout)

    def test_an_unknown_name_suggests_a_close_one_of_any_kind(self):
        r = run([PBRT, "--describe", "mate"])
        self.assertEqual(r.returncode, 2)
        self.assertIn("did you mean 'matte'", r.stderr)
        r = run([PBRT, "--describe", "trianglemsh"])
        self.assertIn("did you mean 'trianglemesh'", r.stderr)

    def test_list_plugins_columns_never_run_together(self):
        r = run([PBRT, "--list-plugins"])
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = [l for l in r.stdout.splitlines() if l.startswith("  ")]
        self.assertGreater(len(rows), 40)
        starts = set()
        for row in rows:
            m = re.match(r"  (\S+)( {2,})\S", row)
            self.assertIsNotNone(m, repr(row))  # a name, at least two spaces, the summary
            starts.add(len(m.group(1)) + len(m.group(2)))
        self.assertEqual(len(starts), 1, "the summaries start in one column")
        for section in ("PixelFilter", "LightSource", "Material", "Texture", "Shape"):
            self.assertRegex(r.stdout, r"(?m)^%s\b.*:$" % section)
        self.assertIn("  opengl_hemicube_visibility_fast_global  ", r.stdout)


WARNINGS_SCENE = """LookAt 0 0 0  0 0 1  0 1 0
Camera "perspective" "float fov" 90
Film "image" "integer xresolution" 8 "integer yresolution" 8 "string filename" "out.exr"
Sampler "stratified" "integer xsamples" 1 "integer ysamples" 1 "bool nosuchparameter" "true"
SurfaceIntegrator "directlighting"
WorldBegin
Material "measured" "string filename" "x.brdf"
Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-1 -1 3  1 -1 3  0 1 3]
Shape "cylinder"
WorldEnd
"""


def warning_lines(stderr):
    return [l for l in stderr.splitlines() if re.match(r"^\S.*\bwarning: ", l)]


class Messages(unittest.TestCase):
    def scene(self, d, text, name="s.pbrt"):
        path = os.path.join(d, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_check_counts_the_warnings_a_run_prints_in_plain_english(self):
        with tempfile.TemporaryDirectory() as d:
            scene = self.scene(d, WARNINGS_SCENE)
            check = run([PBRT, "--check", scene], cwd=d)
            self.assertEqual(check.returncode, 0, check.stderr)
            m = re.search(r"OK \((\d+) (mesh|meshes), (\d+) (triangle|triangles), "
                          r"(\d+) exact (quadric|quadrics), (\d+) (warning|warnings)\)",
                          check.stdout)
            self.assertIsNotNone(m, check.stdout)
            self.assertEqual(m.group(0), "OK (1 mesh, 1 triangle, 0 exact quadrics, 4 warnings)")
            full = run([PBRT, scene], cwd=d)
            self.assertEqual(full.returncode, 0, full.stderr)
            self.assertEqual(len(warning_lines(full.stderr)), 4, full.stderr)
            self.assertEqual(warning_lines(check.stderr), warning_lines(full.stderr))
            # The scene-wide warning points at the integrator's directive.
            self.assertIn("s.pbrt:5:1: warning: the scene has no light sources", full.stderr)

    def test_every_message_has_a_location_or_the_program_name(self):
        with tempfile.TemporaryDirectory() as d:
            scene = self.scene(d, WARNINGS_SCENE)
            for args in ([scene], ["--check", scene], ["--resolution", "7x7", scene],
                         ["missing.pbrt"], ["--frobnicate"]):
                r = run([PBRT] + args, cwd=d)
                for line in r.stderr.splitlines():
                    if line.startswith("    "):  # the source line and caret under a message
                        continue
                    self.assertRegex(line, r"^(pbrt: |\(pbrt --help|\S+:\d+:\d+: )", args)

    def test_an_option_a_plugin_refuses_is_named_with_its_value(self):
        r = run([PBRT, "--check", "--resolution", "7x7",
                 os.path.join(SOURCE, "scenes", "default.pbrt")])
        self.assertEqual(r.returncode, 2)
        self.assertIn("error: --resolution 7x7: ", r.stderr)
        self.assertIn("odd", r.stderr)

    def test_articles_follow_the_noun(self):
        with tempfile.TemporaryDirectory() as d:
            scene = self.scene(d, 'Camera "embree"\nWorldBegin\nWorldEnd\n')
            r = run([PBRT, "--check", scene], cwd=d)
            self.assertEqual(r.returncode, 1)
            self.assertIn("'embree' is an accelerator, not a camera", r.stderr)
            self.assertNotRegex(r.stderr, r"\ba [aeiou]")

    def test_a_path_is_named_once_per_message(self):
        with tempfile.TemporaryDirectory() as d:
            cases = [
                ([PBRT, self.scene(d, 'Include "gone.pbrt"\n')], "gone.pbrt"),
                ([PBRT, self.scene(d, 'WorldBegin\nShape "plymesh" "string filename" "gone.ply"'
                                      '\nWorldEnd\n', "p.pbrt")], "gone.ply"),
                ([os.path.join(BIN, "pbrt-image"), "info", "gone.exr"], "gone.exr"),
            ]
            with open(os.path.join(d, "bad.exr"), "w") as f:
                f.write("not an image")
            cases.append(([os.path.join(BIN, "pbrt-image"), "info", "bad.exr"], "bad.exr"))
            for args, path in cases:
                r = run(args, cwd=d)
                self.assertNotEqual(r.returncode, 0)
                first = r.stderr.splitlines()[0]
                self.assertEqual(first.count(path), 1, first)
                if "gone" in path:
                    self.assertIn("No such file or directory", first)


def on_terminal(args, cwd, columns=80, stop_after=None, sig=signal.SIGINT):
    """Runs args with stderr on a pseudo-terminal `columns` wide; sends `sig` once `stop_after`
    seconds have passed (None: never). Returns (returncode, what the terminal received)."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, columns, 0, 0))
    p = subprocess.Popen(args, cwd=cwd, stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    out, start, sent = b"", time.time(), False
    os.set_blocking(master, False)
    while True:
        if stop_after is not None and not sent and time.time() - start > stop_after:
            p.send_signal(sig)
            sent = True
        try:
            chunk = os.read(master, 65536)
            if not chunk:
                break
            out += chunk
        except BlockingIOError:
            if p.poll() is not None:
                time.sleep(0.1)
                try:
                    out += os.read(master, 65536)
                except OSError:
                    pass
                break
            time.sleep(0.02)
        except OSError:
            break
    p.wait(timeout=120)
    os.close(master)
    return p.returncode, out.decode()


def drawn_lines(text):
    """The lines as a terminal shows them, each redraw (after a carriage return) separately,
    with the clear-to-end-of-line sequence removed."""
    return [part.replace("\x1b[K", "") for line in text.split("\n") for part in line.split("\r")
            if part.replace("\x1b[K", "")]


# The bundled terrain's 2304 frames at 128x128 on one thread: several seconds, long enough to
# stop part way.
SEQUENCE = """Film "hemicube_vismap" "string filename" "t.vismap"
    "integer xresolution" 128 "integer yresolution" 128
Sampler "hemicube_sampler"
Camera "hemicube_camera"
SurfaceIntegrator "visibility"
Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "file"
WorldBegin
Include "%s"
WorldEnd
""" % os.path.join(SOURCE, "scenes", "geometry", "terrain.pbrt")


def sequence_in(d):
    path = os.path.join(d, "sequence.pbrt")
    with open(path, "w") as f:
        f.write(SEQUENCE)
    return path


class ProgressBar(unittest.TestCase):
    def test_a_stopped_sequence_shows_where_it_stopped_not_100_percent(self):
        with tempfile.TemporaryDirectory() as d:
            rc, text = on_terminal([PBRT, "--threads", "1", sequence_in(d)], d, stop_after=1.5)
            self.assertEqual(rc, 130, text)
            lines = drawn_lines(text)
            last = [l for l in lines if l.startswith("Frames")][-1]
            self.assertIn("stopped after", last)
            self.assertNotIn("100%", last)
            done, total = map(int, re.search(r"(\d+)/(\d+)", last).groups())
            self.assertEqual(total, 2304)
            self.assertGreater(done, 0)
            self.assertLess(done, total)
            # The count shown is the frames whose maps were written.
            self.assertEqual(done, len([f for f in os.listdir(d) if f.endswith(".vismap")]))
            # Every redraw clears the rest of the line: no stale characters.
            draws = re.findall(r"\rFrames[^\r\n]*", text)
            self.assertGreater(len(draws), 1)
            for draw in draws:
                self.assertTrue(draw.endswith("\x1b[K"), repr(draw))

    def test_the_line_fits_narrow_and_wide_terminals(self):
        for columns in (30, 50, 80, 200):
            with tempfile.TemporaryDirectory() as d:
                rc, text = on_terminal(
                    [PBRT, "--threads", "1", "--frames", "0:300", sequence_in(d)], d,
                    columns=columns)
                self.assertEqual(rc, 0, text)
                lines = [l for l in drawn_lines(text) if re.search(r"\d+/\d+", l)]
                self.assertTrue(lines, text)
                for l in lines:
                    self.assertLess(len(l), columns, repr(l))
                final = lines[-1]
                self.assertIn("300/300", final)
                self.assertIn("took", final)
                if columns >= 80:
                    self.assertIn("[", final)
                    self.assertRegex(final, r"\d+(\.\d+)?/s ")


STILL = """LookAt 0 0 0  0 0 1  0 1 0
Camera "perspective" "float fov" 90
Film "image" "integer xresolution" 1024 "integer yresolution" 1024 "string filename" "still.exr"
Sampler "stratified" "integer xsamples" 8 "integer ysamples" 8
SurfaceIntegrator "ambientocclusion" "integer nsamples" 64
WorldBegin
Shape "sphere" "float radius" 1
Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-9 -9 3  9 -9 3  0 9 3]
WorldEnd
"""


class Signals(unittest.TestCase):
    def test_sigterm_during_a_still_render_exits_130_with_a_message(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "still.pbrt"), "w") as f:
                f.write(STILL)
            for sig in (signal.SIGTERM, signal.SIGINT):
                p = subprocess.Popen([PBRT, "still.pbrt"], cwd=d, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True)
                time.sleep(1.5)
                self.assertIsNone(p.poll(), "the still render ended before the signal")
                p.send_signal(sig)
                _, err = p.communicate(timeout=30)
                self.assertEqual(p.returncode, 130, err)
                self.assertIn("pbrt: stopped by %s" % signal.Signals(sig).name, err)
                self.assertFalse(os.path.exists(os.path.join(d, "still.exr")))


# A closed box 4 long (x), 1 wide (y) and 2 high (z): standing on its middle extent, z is up.
BOX = """Film "hemicube_vismap" "string filename" "box.vismap"
    "integer xresolution" 8 "integer yresolution" 8
Sampler "hemicube_sampler"
Camera "hemicube_camera"
SurfaceIntegrator "visibility"
Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "auto"
WorldBegin
Shape "trianglemesh" "point P" [0 0 0  4 0 0  4 1 0  0 1 0  0 0 2  4 0 2  4 1 2  0 1 2]
  "integer indices" [0 2 1  0 3 2  4 5 6  4 6 7  0 1 5  0 5 4  1 2 6  1 6 5  2 3 7  2 7 6
                     3 0 4  3 4 7]
WorldEnd
"""


class Pictures(unittest.TestCase):
    VISMAP = os.path.join(BIN, "pbrt-vismap")

    def box(self, d):
        path = os.path.join(d, "box.pbrt")
        with open(path, "w") as f:
            f.write(BOX)
        r = run([PBRT, "--quiet", path], cwd=d)
        self.assertEqual(r.returncode, 0, r.stderr)
        return path

    def test_render_stands_a_closed_mesh_on_its_middle_extent_and_frames_it_whole(self):
        with tempfile.TemporaryDirectory() as d:
            scene = self.box(d)
            out = os.path.join(d, "box.png")
            r = run([self.VISMAP, "render", scene, "0", os.path.join(d, "box.vismap"), out])
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("up +z: the middle of the mesh's extents", r.stdout)
            width, height, rows = read_png(out)
            background = tuple(rows[0][0:3])
            # Nothing of the mesh on the picture's edges above the colour bar: framed whole.
            band = [y for y in range(height) if len(set(rows[y][3 * w:3 * w + 3]
                                                        for w in range(width))) > 1]
            self.assertTrue(band)
            mesh_rows = [y for y in band if y < height * 0.8]
            self.assertGreater(len(mesh_rows), height // 4)  # the mesh fills the view well
            for y in range(height):
                for x in (0, width - 1):
                    self.assertEqual(tuple(rows[y][3 * x:3 * x + 3]), background, (x, y))
            for x in range(width):
                self.assertEqual(tuple(rows[0][3 * x:3 * x + 3]), background, x)
            # --up overrides, and says so.
            r = run([self.VISMAP, "render", "--up", "0", "1", "0", scene, "0",
                     os.path.join(d, "box.vismap"), out])
            self.assertIn("up +y: --up", r.stdout)

    def test_render_puts_a_colour_bar_from_0_to_1_below_the_mesh(self):
        with tempfile.TemporaryDirectory() as d:
            scene = self.box(d)
            out = os.path.join(d, "box.png")
            r = run([self.VISMAP, "render", scene, "0", os.path.join(d, "box.vismap"), out])
            self.assertEqual(r.returncode, 0, r.stderr)
            width, height, rows = read_png(out)
            # The bar: the lowest run of at least width/4 pixels that all differ from their
            # neighbours' colour in a smooth ramp, from dark purple (0) to yellow (1).
            found = None
            for y in range(height - 1, height // 2, -1):
                row = [tuple(rows[y][3 * x:3 * x + 3]) for x in range(width)]
                coloured = [x for x in range(width) if len(set(row[x])) > 1]
                if len(coloured) >= width // 4:
                    found = (y, row, coloured)
                    break
            self.assertIsNotNone(found, "no colour bar")
            y, row, coloured = found
            left, right = row[coloured[0]], row[coloured[-1]]
            self.assertGreater(left[2], left[1])    # 0: purple, blue above green
            self.assertGreater(right[0], right[2])  # 1: yellow, red above blue
            self.assertGreater(right[1], left[1])
            # --plain shows no fractions, so no bar: every pixel is a grey.
            run([self.VISMAP, "render", "--plain", scene, "0", os.path.join(d, "box.vismap"),
                 out])
            width, height, rows = read_png(out)
            self.assertTrue(all(len(set(rows[y][3 * x:3 * x + 3])) == 1
                                for y in range(height) for x in range(width)))

    def test_decode_names_each_face_of_the_unfolded_cube(self):
        with tempfile.TemporaryDirectory() as d:
            self.box(d)
            vismap = os.path.join(d, "box.0.vismap")
            labelled, plain = os.path.join(d, "l"), os.path.join(d, "p")
            for prefix, extra in ((labelled, []), (plain, ["--no-labels"])):
                r = run([self.VISMAP, "decode", "--scale", "4"] + extra + [vismap, prefix])
                self.assertEqual(r.returncode, 0, r.stderr)
            # The EXR keeps every texel either way; the PNG differs only in the faces' corners.
            with open(labelled + ".cross.exr", "rb") as a, open(plain + ".cross.exr", "rb") as b:
                self.assertEqual(a.read(), b.read())
            width, height, a = read_png(labelled + ".cross.png")
            _, _, b = read_png(plain + ".cross.png")
            face = width // 4
            cells = {"+X": (2, 1), "-X": (0, 1), "+Y": (1, 0), "-Y": (1, 2), "+Z": (1, 1)}
            for name, (cx, cy) in cells.items():
                differ = [(x, y) for y in range(cy * face, (cy + 1) * face)
                          for x in range(cx * face, (cx + 1) * face)
                          if a[y][3 * x:3 * x + 3] != b[y][3 * x:3 * x + 3]]
                self.assertTrue(differ, name)
                self.assertTrue(all(x < cx * face + face // 2 and y < cy * face + face // 2
                                    for x, y in differ), name)
                # Orange ink: red well above blue.
                self.assertTrue(any(a[y][3 * x] > 200 and a[y][3 * x + 2] < 100
                                    for x, y in differ), name)


if __name__ == "__main__":
    unittest.main()
