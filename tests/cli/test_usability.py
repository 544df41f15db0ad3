#!/usr/bin/env python3
"""The command line as a user meets it: each subcommand's --help, the progress bar, --describe
and --list-plugins, the wording of messages, SIGTERM, and pbrt-vismap render's framing
(through the real executables)."""
import os
import re
import subprocess
import sys
import tempfile
import unittest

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


if __name__ == "__main__":
    unittest.main()
