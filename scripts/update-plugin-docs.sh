#!/usr/bin/env bash
# Regenerates docs/plugins.md from the plugins' own parameter tables.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/build/bin/pbrt" --plugin-reference > "$root/docs/plugins.md"
echo "wrote docs/plugins.md"
