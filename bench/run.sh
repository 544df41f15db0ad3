#!/usr/bin/env bash
# Regenerates the accuracy-against-time report: the sweep (bench/results/accuracy.csv), the
# figures (docs/images/accuracy-*.png) and docs/accuracy.md. About 15 minutes on 2 cores.
#   bench/run.sh [--quick]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh" --bench
"$root/scripts/build.sh"
python3 "$root/bench/accuracy.py" "$@"
/usr/bin/python3 "$root/bench/report.py"
