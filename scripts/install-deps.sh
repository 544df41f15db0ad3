#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs, only those that are missing.
#   scripts/install-deps.sh [--bench]   (--bench: also what the benchmark reports need)
# Run as root on a fresh machine; does nothing (and needs no network) when all are present.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config python3
  # The Python vismap reader (python/pbrt_vismap.py) and its test.
  python3-numpy
  libglm-dev libembree-dev libopenexr-dev libtbb-dev libassimp-dev libpng-dev
  libgtest-dev
  # GL plugins (src/plugins/gl): glad 2 generates the loader at build time; EGL and OSMesa
  # headers; Mesa's EGL vendor library, DRI drivers (llvmpipe) and OSMesa, opened at run time.
  python3-glad libegl-dev libegl-mesa0 libgl1-mesa-dri libosmesa6-dev
  # Meshlets for the GL plugins' per-face culling.
  libmeshoptimizer-dev
  # The union of projected occluders in exact_visibility (src/beam): Clipper.
  libpolyclipping-dev
  # The libFuzzer targets (fuzz/, scripts/fuzz.sh, ctest fuzz_short): clang and its sanitizer
  # and fuzzer runtimes (--no-install-recommends leaves the runtimes out of clang alone).
  clang libclang-rt-14-dev
  # The single-node Slurm test of sharded sequences (tests/cluster/test_slurm.sh).
  slurm-wlm munge
)

# The benchmarks' plots (bench/report.py) also need Debian's matplotlib.
if [ "${1:-}" = "--bench" ]; then
  packages+=(python3-matplotlib strace)  # strace: the open files of the bundle benchmark
fi

missing=()
for p in "${packages[@]}"; do
  if [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" != "install ok installed" ]; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: error: missing packages and not root; run as root or install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
