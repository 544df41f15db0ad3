#!/usr/bin/env bash
# Runs clang-tidy (checks in .clang-tidy) over the project's sources, using build/'s
# compile_commands.json; prints only diagnostics. Exit status 1 if there are any.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
[ -f build/compile_commands.json ] || scripts/build.sh
out=$(clang-tidy -p build --quiet $(git ls-files 'src/*.cpp') 2>/dev/null | grep -E "warning:|error:" || true)
if [ -n "$out" ]; then echo "$out"; exit 1; fi
echo "clang-tidy: clean"
