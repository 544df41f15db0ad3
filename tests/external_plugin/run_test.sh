#!/usr/bin/env bash
# Installs pbrt into a temporary prefix, builds tests/external_plugin against it with
# find_package(pbrt), and renders with the out-of-tree film loaded into the installed pbrt.
#   run_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"; source="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/tests/external_plugin" -B "$work/ext" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/ext" >/dev/null
pbrt="$work/prefix/bin/pbrt"

# The installed pbrt finds its own plugins without any environment variable...
env -u PBRT_PLUGIN_PATH "$pbrt" --version | grep -q "$work/prefix/lib/pbrt/plugins" \
  || { echo "FAIL: installed pbrt does not use its installed plugin directory"; exit 1; }
# (The list is read whole first: grep -q stopping at the first match would make pbrt's
# further writes fail, and pipefail report that.)
listed="$(env -u PBRT_PLUGIN_PATH "$pbrt" --list-plugins)"
grep -q "still_renderer" <<<"$listed" \
  || { echo "FAIL: installed pbrt lists no built-in plugins"; exit 1; }

# ...and loads the external one from PBRT_PLUGIN_PATH.
cat > "$work/scene.pbrt" <<'SCENE'
LookAt 0 0 0  0 0 1  0 1 0
Camera "perspective" "float fov" 90
Film "counting" "integer xresolution" 4 "integer yresolution" 4 "string filename" "count.txt"
Sampler "stratified" "integer xsamples" 1 "integer ysamples" 1 "bool jitter" "false"
WorldBegin
# Covers the left half of the view: x < 0 at z = 1.
Shape "trianglemesh" "integer indices" [0 1 2 0 2 3] "point P" [-9 -9 1  0 -9 1  0 9 1  -9 9 1]
SCENE
cd "$work"
PBRT_PLUGIN_PATH="$work/ext/plugins" "$pbrt" --quiet --stats stats.json scene.pbrt
grep -q '^samples 16$' count.txt || { echo "FAIL: wrong sample count"; cat count.txt; exit 1; }
grep -q '^mean 0.5$' count.txt || { echo "FAIL: wrong mean"; cat count.txt; exit 1; }
grep -q '"counting"' stats.json || { echo "FAIL: stats do not list the plugin"; exit 1; }
echo "external plugin: OK"
