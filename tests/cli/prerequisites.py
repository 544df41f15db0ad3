"""A test whose prerequisite is missing is skipped where the machine lacks it and fails where
PBRT_REQUIRE_ALL is set (CI and the project's own machines, on which scripts/install-deps.sh
installs every prerequisite); the C++ tests do the same (tests/support/prerequisites.h)."""
import os
import sys


def every_prerequisite_required():
    return os.environ.get("PBRT_REQUIRE_ALL", "") not in ("", "0")


def skip_or_fail(testcase, reason):
    if every_prerequisite_required():
        testcase.fail(reason + " (PBRT_REQUIRE_ALL is set, so a missing prerequisite fails)")
    # ctest shows a Python test's output only on failure; scripts/test.sh lists these lines.
    print("SKIPPED: %s: %s (PBRT_REQUIRE_ALL=1 makes this a failure)" % (testcase.id(), reason),
          file=sys.stderr, flush=True)
    testcase.skipTest(reason)
