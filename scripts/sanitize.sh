#!/usr/bin/env bash
# Builds the "asan" preset (CMakePresets.json: build-asan/, AddressSanitizer +
# UndefinedBehaviorSanitizer on every target) and runs the test suite there, with the sanitizers'
# options set so that any report fails the test that shows it.
#
#   scripts/sanitize.sh [--jobs N] [--subset] [-- CTEST_ARGS...]
#
#   --jobs N   build and ctest parallelism (default: nproc)
#   --subset   only the core, pipeline and command-line tests (ctest labels core, pipeline, cli):
#              what CI runs when the whole suite would take too long (docs/reliability.md)
#   CTEST_ARGS passed to ctest (e.g. -R Parser)
#
# fuzz_short is left out (it builds its own clang targets; scripts/fuzz.sh). Leaks inside the GL
# drivers are suppressed by tests/sanitizers/lsan.supp; every other leak, memory error or UB
# fails. Prints the build and test times.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

jobs="$(nproc)"
subset=0
ctest_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs="${2:?}"; shift 2 ;;
    --subset) subset=1; shift ;;
    --) shift; ctest_args+=("$@"); break ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) ctest_args+=("$1"); shift ;;
  esac
done

# The options of the "asan" test preset, plus log_path: every report of every process goes to
# build-asan/sanitizer-logs/, so that a report from a process whose exit status a test does not
# look at (a pbrt the CLI tests expect to fail with status 1, ASan's own exit status) still fails
# the run. The reports are printed at the end.
logs="$root/build-asan/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"
common="halt_on_error=1:print_stacktrace=1:log_path=$logs/report"
# intercept_tls_get_addr=0: LeakSanitizer's tracer otherwise crashes now and then at exit
# ("Tracer caught signal 11", a bogus dynamic-TLS range of a worker thread with this glibc;
# google/sanitizers#1322); static TLS is still scanned.
export ASAN_OPTIONS="$common:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:intercept_tls_get_addr=0"
export UBSAN_OPTIONS="$common"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"

t0=$(date +%s)
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$jobs"
t1=$(date +%s)
echo "sanitize.sh: asan build: $((t1 - t0)) s (-j$jobs)"

# Left out: fuzz_short (clang targets of its own) and cli_malformed, which runs every pbrt under
# RLIMIT_AS = 4 GiB: ASan reserves terabytes of address space for its shadow memory and cannot
# start under that limit (the malformed inputs are covered under ASan by the fuzz targets and by
# core_tests), and cluster_slurm: its job array runs pbrt, which the rest of the suite already
# runs under ASan, through Debian's Slurm daemons. PBRT_SANITIZE_EXCLUDE replaces this regex.
filter=(-E "${PBRT_SANITIZE_EXCLUDE:-^(fuzz_short|cli_malformed|cluster_slurm)\$}")
if [ "$subset" -eq 1 ]; then
  filter+=(-L '^(core|pipeline|cli)$')
fi
status=0
# ctest would take the preset's environment over ours: pass ours with --test-dir instead.
ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs" "${filter[@]}" \
  "${ctest_args[@]}" || status=$?
t2=$(date +%s)
echo "sanitize.sh: asan tests$([ "$subset" -eq 1 ] && echo ' (subset)'): $((t2 - t1)) s;" \
  "total $((t2 - t0)) s"
reports=$(find "$logs" -type f | sort)
if [ -n "$reports" ]; then
  for r in $reports; do
    echo "==== $r"
    head -n 60 "$r"
  done
  echo "sanitize.sh: FAILED: $(echo "$reports" | wc -l) sanitizer report(s) in build-asan/sanitizer-logs/" >&2
  status=1
elif [ "$status" -eq 0 ]; then
  echo "sanitize.sh: clean: no sanitizer report"
fi
exit "$status"
