#!/usr/bin/env bash
# The main job: set up (packages, build), then render the bundled default scene.
#   scripts/run.sh [scene.pbrt]     (default: scenes/default.pbrt; output in out/)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
scene="${1:-$root/scenes/default.pbrt}"
mkdir -p "$root/out"
cd "$root/out"
"$root/build/bin/pbrt" --stats "$root/out/stats.json" "$scene"
echo "run: output is in $root/out/ (stats in out/stats.json)"
