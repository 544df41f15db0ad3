#!/usr/bin/env bash
# Configures and builds into build/ (RelWithDebInfo, Ninja). Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBRT_WARNINGS_AS_ERRORS=ON "$@" >/dev/null
cmake --build build
