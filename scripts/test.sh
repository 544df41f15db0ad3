#!/usr/bin/env bash
# Set up (packages, build) and run the whole test suite through ctest, then list every test that
# was skipped, with its reason. A test skips only where a prerequisite is missing (the shared
# scenes, a GL context, root, Slurm, clang); where PBRT_REQUIRE_ALL=1 (.ci/run sets it) a missing
# prerequisite fails instead, since scripts/install-deps.sh installs them all.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
cd "$root/build"
status=0
ctest --output-on-failure -j"$(nproc)" "$@" || status=$?
log=Testing/Temporary/LastTest.log
if [ -f "$log" ]; then
  # gtest prints "<file>:<line>: Skipped" and the reason on the next line; the Python and shell
  # tests print "SKIPPED: <reason>"; scripts/fuzz.sh "fuzz.sh: skipped: <reason>".
  skipped=$(awk '/: Skipped$/ { getline reason; print "  " $0 " " reason; next }
                 /SKIPPED: |fuzz\.sh: skipped:/ { print "  " $0 }' "$log")
  if [ -n "$skipped" ]; then
    echo "scripts/test.sh: skipped tests (PBRT_REQUIRE_ALL=1 turns these into failures):"
    echo "$skipped"
  else
    echo "scripts/test.sh: no test was skipped"
  fi
fi
exit "$status"
