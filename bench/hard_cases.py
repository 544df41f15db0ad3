#!/usr/bin/env python3
"""Captures the figures the tests print into results files, for the generated docs.

    python3 bench/hard_cases.py [--build DIR]        (about 30 s on 2 cores; any python3)

Runs the built test binaries (nothing is rebuilt: build them first, e.g. `cmake --build build
--target pipeline_tests beam_tests pbrt pbrt-vismap`) and writes

- bench/results/hard_cases.json: every `[ hard     ]` and `[ vismap   ]` line of
  `pipeline_tests --gtest_filter='HardCase*:Vismap*:*/Vismap*'` (tests/integration/
  hard_cases_test.cpp and vismap_references_test.cpp), and the means tests/cli/test_frames.py
  prints for explicit frames at 150 bunny vertices;
- bench/results/exact.json: the `[ exact    ]` lines of the same run (the exact method against
  the point-sampled back ends) and what build/bin/beam_tests prints (the closed forms' largest
  errors, the quadric outlines' error against their number of sides).

Each line is kept as printed ("line") and parsed into fields where it has the form of a
measured case. bench/report.py writes docs/accuracy.md, docs/exact.md and docs/hardware.md from
these files (with bench/results/accuracy.csv and bench/results/hardware.json); after a capture,
run `/usr/bin/python3 bench/report.py --docs-only` and commit the results with the docs.
A test that fails stops the capture: the figures of a failing run are not recorded.
"""
import argparse
import ast
import json
import os
import re
import subprocess
import sys

from results_json import dumps

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, "bench", "results")
PIPELINE_FILTER = "HardCase*:Vismap*:*/Vismap*"

# Longest first: "gl global" and "embree-fast" before "gl" and "embree".
BACKENDS = sorted(["core", "embree", "embree-fast", "objectlist", "gl", "gl global", "gl-osmesa",
                   "exact"], key=len, reverse=True)

EVALUATION = re.compile(
    r"^(?P<case>.*?)(?:\s+(?P<axis>[RH])=(?P<R>\d+))?\s+cos err (?P<cos_err>\S+) <= "
    r"(?P<cos_bound>\S+)\s+solid err (?P<solid_err>\S+) <= (?P<solid_bound>\S+)"
    r"(?:\s+wrong (?P<wrong>\d+) of (?P<decided>\d+))?(?:\s+boundary texels (?P<boundary>\d+))?$")
CROSS_CHECK = re.compile(
    r"^(?P<camera>\S+)\s+R=(?P<R>\d+)\s+frame (?P<frame>\d+): (?P<decided>\d+) decided texels, "
    r"(?P<differ>\d+) differ; (?P<partly>\d+) partly covered$")
TEXEL_COSINE = re.compile(
    r"^(?P<case>.*?)\s+R=(?P<R>\d+)\s+cosine from texels err (?P<err>\S+) <= (?P<bound>\S+)$")
CLOSED_FORM = re.compile(r"^closed form (?P<case>.*?)\s+largest \|error\| (?P<error>\S+)$")
OUTLINE = re.compile(r"^\[ exact    \] quadric outline table n = (?P<n>\d+): disk cosine error "
                     r"(?P<disk>\S+), tilted sphere (?P<sphere>\S+)$")


def number(text):
    return int(text) if re.fullmatch(r"-?\d+", text) else float(text)


def parse_tagged(line):
    """A `[ tag ] backend text` line as a record: tag, backend, text and, for the measured
    forms, their fields."""
    m = re.match(r"^\[ (\w+)\s*\] (.*)$", line)
    tag, rest = m.group(1), m.group(2)
    record = {"tag": tag, "line": line}
    for b in BACKENDS:
        if rest.startswith(b + " "):
            record["backend"] = b
            rest = rest[len(b):].strip()
            break
    record["text"] = rest
    for pattern in (EVALUATION, CROSS_CHECK, TEXEL_COSINE):
        m = pattern.match(rest)
        if m:
            for key, value in m.groupdict().items():
                if value is not None:
                    record[key] = value.strip() if key in ("case", "camera", "axis") else \
                        number(value)
            break
    return record


def run(args, env=None, timeout=900):
    r = subprocess.run(args, capture_output=True, text=True, env=env, timeout=timeout)
    if r.returncode != 0:
        sys.exit("hard_cases: %s failed (exit %d):\n%s" % (
            " ".join(args), r.returncode, (r.stdout + r.stderr)[-4000:]))
    return r.stdout


def frames_on_surfaces(build):
    """The means tests/cli/test_frames.py prints for explicit frames at 150 bunny vertices."""
    env = dict(os.environ, PBRT=os.path.join(build, "bin", "pbrt"),
               PBRT_VISMAP=os.path.join(build, "bin", "pbrt-vismap"), PBRT_SOURCE_DIR=ROOT,
               PBRT_SHARED_SCENES_DIR=os.environ.get(
                   "PBRT_SHARED_SCENES_DIR", os.path.join(ROOT, "..", "shared", "scenes")))
    # The test also compares docs/accuracy.md with what it measured; the capture takes the
    # figures it prints whether or not the page is stale (the page is regenerated from them).
    r = subprocess.run([sys.executable, os.path.join(ROOT, "tests", "cli", "test_frames.py"),
                        "FramesOnSurfaces.test_explicit_frames_at_bunny_vertices"],
                       capture_output=True, text=True, env=env, timeout=900)
    prefix = "mean cosine-weighted visible fraction at 150 bunny vertices: "
    for line in (r.stdout + r.stderr).splitlines():
        if line.startswith(prefix):
            return {"vertices": 150, "means": ast.literal_eval(line[len(prefix):]), "line": line}
    sys.exit("hard_cases: tests/cli/test_frames.py printed no means:\n" + (r.stdout + r.stderr))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = parser.parse_args()
    build = os.path.abspath(args.build)

    pipeline = run([os.path.join(build, "bin", "pipeline_tests"),
                    "--gtest_filter=" + PIPELINE_FILTER])
    hard, exact = [], []
    for line in pipeline.splitlines():
        if re.match(r"^\[ (hard|vismap) +\] ", line):
            hard.append(parse_tagged(line))
        elif line.startswith("[ exact    ] "):
            exact.append(parse_tagged(line))
    beam = run([os.path.join(build, "bin", "beam_tests")])
    closed_forms, outlines = {}, []
    for line in beam.splitlines():
        m = CLOSED_FORM.match(line)
        if m:
            closed_forms[m.group("case")] = float(m.group("error"))
        m = OUTLINE.match(line)
        if m:
            outlines.append({"segments": int(m.group("n")), "disk": float(m.group("disk")),
                             "sphere": float(m.group("sphere"))})
    if not hard or not exact or len(closed_forms) < 4 or not outlines:
        sys.exit("hard_cases: the tests printed fewer lines than expected (%d hard, %d exact, "
                 "%d closed forms, %d outlines)" % (len(hard), len(exact), len(closed_forms),
                                                    len(outlines)))

    hard_results = {
        "command": "build/bin/pipeline_tests --gtest_filter='%s'; tests/cli/test_frames.py "
                   "FramesOnSurfaces" % PIPELINE_FILTER,
        "lines": hard,
        "frames_on_surfaces": frames_on_surfaces(build),
    }
    exact_results = {
        "command": "build/bin/pipeline_tests --gtest_filter='%s'; build/bin/beam_tests"
                   % PIPELINE_FILTER,
        "lines": exact,
        "closed_forms": closed_forms,
        "quadric_outlines": outlines,
    }
    os.makedirs(RESULTS, exist_ok=True)
    for name, data in (("hard_cases.json", hard_results), ("exact.json", exact_results)):
        with open(os.path.join(RESULTS, name), "w") as f:
            f.write(dumps(data))
    print("hard_cases: wrote bench/results/hard_cases.json (%d lines) and "
          "bench/results/exact.json (%d lines, %d closed forms, %d outline rows)" % (
              len(hard), len(exact), len(closed_forms), len(outlines)))


if __name__ == "__main__":
    main()
