#!/usr/bin/env bash
# Regenerates the performance report: the benchmarks (bench/results/performance.json), the
# figures (docs/images/performance-*.png) and docs/performance.md. About 10 minutes on 2 cores.
#   bench/perf.sh [--quick | --full]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh" --bench
"$root/scripts/build.sh"
python3 "$root/bench/performance.py" "$@"
/usr/bin/python3 "$root/bench/performance_report.py"
