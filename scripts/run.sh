#!/usr/bin/env bash
# The main job: set up (packages, build), then compute a local hemicube visibility map at every
# vertex of the bundled default scene, and show the result:
#   out/default.<vertex>.vismap   one vismap per vertex (pbrt-vismap info/stats/decode read them)
#   out/default.ply               the mesh with per-vertex visible fractions (MeshLab, Blender)
#   out/default.png               a picture of the mesh coloured by cosine-weighted visibility
#   out/stats.json                what the run did
# scripts/run.sh SCENE.pbrt renders another scene instead (output in out/, no picture).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
mkdir -p "$root/out"
cd "$root/out"
if [ $# -gt 0 ]; then
  "$root/build/bin/pbrt" --stats "$root/out/stats.json" "$@"
  echo "run: output is in $root/out/"
  exit 0
fi
rm -f default.*.vismap
"$root/build/bin/pbrt" --stats stats.json "$root/scenes/default.pbrt"
"$root/build/bin/pbrt-vismap" ply "$root/scenes/default.pbrt" 0 default.vismap default.ply
"$root/build/bin/pbrt-vismap" render "$root/scenes/default.pbrt" 0 default.vismap default.png
echo "run: per-vertex vismaps in $root/out/default.<vertex>.vismap, mesh with visible fractions"
echo "run: in $root/out/default.ply, picture in $root/out/default.png, stats in $root/out/stats.json"
