#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang into build-fuzz/, makes their seed corpora,
# replays the committed crash regressions (fuzz/regressions/<target>/) and fuzzes each target.
#
#   scripts/fuzz.sh [--seconds N] [--target NAME]... [--jobs N] [--skip-code N]
#
#   --seconds N    fuzz each target for N seconds (default 600, the documented long run; ctest's
#                  fuzz_short uses 20; 0 only builds, seeds and replays the regressions)
#   --target NAME  only this target (repeatable): fuzz_scene_parser, fuzz_vismap_decoder,
#                  fuzz_scene_geometry (default: all three)
#   --jobs N       build parallelism (default: nproc; PBRT_FUZZ_JOBS also sets it)
#   --skip-code N  exit status when clang++ or its libFuzzer runtime is missing (default 0;
#                  ctest passes 77, its SKIP_RETURN_CODE); 1 where PBRT_REQUIRE_ALL is set
#
# Environment: PBRT_FUZZ_CXX (default clang++, then clang++-14), PBRT_SHARED_SCENES_DIR (default
# ../shared/scenes), PBRT_FUZZ_RUNS_PER_PROCESS (default 200000; see below).
#
# Layout under build-fuzz/: bin/ the targets; seeds/<scenes|vismaps>/ the seed corpora (remade
# each run); corpus/<target>/ the working corpus, kept between runs so that fuzzing accumulates;
# artifacts/<target>/ what libFuzzer saves for a finding (crash-*, timeout-*, oom-*, leak-*);
# logs/<target>.log the fuzzer output of the last run.
#
# The scene targets keep every parsed text alive (core/runtime/error.h: SourceRegistry never frees, so
# that locations outlive the parse), so one fuzzer process grows by what it has parsed (about
# 15 MB/s). Their run is therefore split into processes of at most PBRT_FUZZ_RUNS_PER_PROCESS
# inputs each, one after the other on the same corpus, so that -rss_limit_mb catches real memory
# blow-ups only.
#
# Exit status: 0 no finding (or skipped), 1 a finding (artifacts kept, named on stderr) or a
# failed regression replay, 2 usage or build error.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-fuzz"

seconds=600
skip_code=0
jobs="${PBRT_FUZZ_JOBS:-$(nproc)}"
all_targets=(fuzz_scene_parser fuzz_vismap_decoder fuzz_scene_geometry)
targets=()
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="${2:?}"; shift 2 ;;
    --target) targets+=("${2:?}"); shift 2 ;;
    --jobs) jobs="${2:?}"; shift 2 ;;
    --skip-code) skip_code="${2:?}"; shift 2 ;;
    -h|--help) usage ;;
    *) echo "fuzz.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: --seconds needs a whole number" >&2; exit 2; }
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  [[ " ${all_targets[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t'" >&2; exit 2; }
done
runs_per_process="${PBRT_FUZZ_RUNS_PER_PROCESS:-200000}"
shared_scenes="${PBRT_SHARED_SCENES_DIR:-$root/../shared/scenes}"

# --- clang++ with libFuzzer, or skip ---------------------------------------------------------
skip() {
  if [ -n "${PBRT_REQUIRE_ALL:-}" ] && [ "${PBRT_REQUIRE_ALL}" != 0 ]; then
    echo "fuzz.sh: clang++ with libFuzzer not found ($1), and PBRT_REQUIRE_ALL is set: install" \
      "clang and libclang-rt-14-dev (scripts/install-deps.sh)" >&2
    exit 1
  fi
  echo "fuzz.sh: skipped: clang++ with libFuzzer not found ($1); install clang and" \
    "libclang-rt-14-dev (scripts/install-deps.sh); PBRT_REQUIRE_ALL=1 makes this a failure"
  exit "$skip_code"
}
cxx="${PBRT_FUZZ_CXX:-}"
if [ -z "$cxx" ]; then
  for c in clang++ clang++-14; do
    if command -v "$c" >/dev/null 2>&1; then cxx="$(command -v "$c")"; break; fi
  done
fi
[ -n "$cxx" ] || skip "no clang++ on PATH"
command -v "$cxx" >/dev/null 2>&1 || skip "'$cxx' does not exist"
probe_dir="$(mktemp -d)"
trap 'rm -rf "$probe_dir"' EXIT
printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' \
  >"$probe_dir/probe.cpp"
"$cxx" -fsanitize=fuzzer,address,undefined "$probe_dir/probe.cpp" -o "$probe_dir/probe" \
  >"$probe_dir/log" 2>&1 || skip "$cxx cannot link -fsanitize=fuzzer: $(head -c 300 "$probe_dir/log")"

# --- build ------------------------------------------------------------------------------------
# One run at a time per build-fuzz/ (a second waits): they share the corpus and the seeds.
mkdir -p "$build"
exec 9>"$build/.fuzz.lock"
if command -v flock >/dev/null 2>&1 && ! flock -n 9; then
  echo "fuzz.sh: waiting for another fuzz.sh run on build-fuzz/ to finish"
  flock 9
fi
start=$(date +%s)
echo "fuzz.sh: building ${targets[*]} with $cxx in build-fuzz/ (-j$jobs)"
if ! cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBRT_BUILD_FUZZERS=ON -DBUILD_TESTING=OFF \
    -DPBRT_BUILD_BENCHMARKS=OFF >"$probe_dir/configure.log" 2>&1; then
  cat "$probe_dir/configure.log" >&2
  echo "fuzz.sh: error: configuring build-fuzz/ failed" >&2
  exit 2
fi
if ! cmake --build "$build" --target "${targets[@]}" -j "$jobs" >"$probe_dir/build.log" 2>&1; then
  tail -n 60 "$probe_dir/build.log" >&2
  echo "fuzz.sh: error: building the fuzz targets failed" >&2
  exit 2
fi
echo "fuzz.sh: built in $(( $(date +%s) - start )) s"

# --- seed corpora -----------------------------------------------------------------------------
seeds="$build/seeds"
rm -rf "$seeds" "$build/tmp"
mkdir -p "$seeds/scenes" "$seeds/vismaps" "$build/tmp" "$build/logs"
# A seed's name is its path with / turned into _, so that equal names in two places both stay.
add_seed() {  # add_seed DIR FILE
  local rel="${2#"$root"/}"
  cp "$2" "$1/$(printf '%s' "$rel" | tr -c 'A-Za-z0-9._-' '_')"
}
is_vismap() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "895649534d41500a" ]; }
for dir in "$root/scenes" "$root/tests/data" "$shared_scenes"; do
  [ -d "$dir" ] || continue
  while IFS= read -r -d '' f; do
    add_seed "$seeds/scenes" "$f"
  done < <(find "$dir" -type f -name '*.pbrt' -size -1025k -print0)
done
# Test data that is a vismap (tests/data/malformed/ and the like) seeds the decoder.
if [ -d "$root/tests/data" ]; then
  while IFS= read -r -d '' f; do
    if is_vismap "$f"; then add_seed "$seeds/vismaps" "$f"; fi
  done < <(find "$root/tests/data" -type f -size -1025k -print0)
fi
# Valid files of every frame type from the encoder, and real renders when pbrt is built.
if [ -x "$build/bin/fuzz_vismap_decoder" ]; then
  PBRT_FUZZ_WRITE_SEEDS="$seeds/vismaps" "$build/bin/fuzz_vismap_decoder" >/dev/null 2>&1 || {
    echo "fuzz.sh: error: fuzz_vismap_decoder could not write its seeds" >&2; exit 2; }
fi
if [ -x "$root/build/bin/pbrt" ]; then
  render="$probe_dir/render"
  mkdir -p "$render"
  terrain="$root/scenes/geometry/terrain.pbrt"
  cat >"$render/global.pbrt" <<EOF
Film "hemicube_vismap" "string filename" "pbrt-global.vismap" "integer xresolution" 16 "integer yresolution" 16
Sampler "hemicube_sampler"
Camera "hemicube_camera_global"
SurfaceIntegrator "visibility"
Accelerator "embree"
Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "file"
WorldBegin
Include "$terrain"
WorldEnd
EOF
  cat >"$render/image.pbrt" <<EOF
Film "vismap" "string filename" "pbrt-image.vismap" "integer xresolution" 24 "integer yresolution" 12
Camera "hemisphere_camera"
SurfaceIntegrator "visibility"
Accelerator "embree"
Renderer "sequence_renderer" "integer meshshape" 0 "string orientation" "file"
WorldBegin
Include "$terrain"
WorldEnd
EOF
  (cd "$render" &&
    "$root/build/bin/pbrt" --quiet --frames 0:5 "$root/scenes/default.pbrt" &&
    "$root/build/bin/pbrt" --quiet --frames 0:3 global.pbrt &&
    "$root/build/bin/pbrt" --quiet --frames 0:3 image.pbrt) >/dev/null 2>&1 ||
    echo "fuzz.sh: note: build/bin/pbrt could not render the vismap seeds; using the encoder's"
  find "$render" -name '*.vismap' -exec cp {} "$seeds/vismaps/" \;
fi
echo "fuzz.sh: seeds: $(ls "$seeds/scenes" | wc -l) scenes, $(ls "$seeds/vismaps" | wc -l) vismaps"

runs_of() { case "$1" in fuzz_vismap_decoder) ;; *) echo "-runs=$runs_per_process" ;; esac; }
seed_dir_of() { case "$1" in fuzz_vismap_decoder) echo "$seeds/vismaps" ;; *) echo "$seeds/scenes" ;; esac; }
flags_of() {
  case "$1" in
    fuzz_vismap_decoder) echo "-max_len=65536" ;;
    *) echo "-max_len=16384 -dict=$root/fuzz/pbrt.dict" ;;
  esac
}

# --- regressions: every committed input must pass -----------------------------------------------
# TMPDIR: the scene targets' sandboxes (fuzz_common.h) go there, so that a crash leaves nothing
# in /tmp.
export TMPDIR="$build/tmp"
failed=0
for t in "${targets[@]}"; do
  dir="$root/fuzz/regressions/$t"
  [ -d "$dir" ] || continue
  mapfile -d '' files < <(find "$dir" -type f ! -name 'README*' -print0 | sort -z)
  [ ${#files[@]} -gt 0 ] || continue
  if "$build/bin/$t" "${files[@]}" >"$build/logs/$t.regressions.log" 2>&1; then
    echo "fuzz.sh: $t: ${#files[@]} regression input(s) pass"
  else
    tail -n 40 "$build/logs/$t.regressions.log" >&2
    echo "fuzz.sh: FAILED: $t fails on a regression input in fuzz/regressions/$t/" \
      "(log: build-fuzz/logs/$t.regressions.log)" >&2
    failed=1
  fi
done

# --- fuzzing ------------------------------------------------------------------------------------
for t in "${targets[@]}"; do
  [ "$seconds" -gt 0 ] || break
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  log="$build/logs/$t.log"
  : >"$log"
  marker="$probe_dir/marker-$t"
  touch "$marker"
  t0=$(date +%s)
  runs=0 processes=0 status=0
  while :; do
    left=$(( seconds - ($(date +%s) - t0) ))
    [ "$left" -gt 0 ] || break
    processes=$((processes + 1))
    # shellcheck disable=SC2046
    timeout --kill-after=30 $((left + 120)) "$build/bin/$t" -max_total_time="$left" \
      $(runs_of "$t") -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" $(flags_of "$t") "$corpus" "$(seed_dir_of "$t")" \
      >"$log.part" 2>&1 || status=$?
    n=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log.part" | grep -o '[0-9]*$' || true)
    runs=$((runs + ${n:-0}))
    cat "$log.part" >>"$log" && rm -f "$log.part"
    [ "$status" -eq 0 ] || break
  done
  new_artifacts=$(find "$artifacts" -type f -newer "$marker" | sort)
  if [ "$status" -ne 0 ] || [ -n "$new_artifacts" ]; then
    grep -E 'ERROR|SUMMARY|==[0-9]+==|runtime error|deadly signal|property violated|Test unit written' \
      "$log" | tail -n 20 >&2 || true
    echo "fuzz.sh: FINDING: $t stopped with status $status after $(( $(date +%s) - t0 )) s." >&2
    if [ -n "$new_artifacts" ]; then
      echo "fuzz.sh: the input(s) that show it are kept in build-fuzz/artifacts/$t/:" >&2
      printf '    %s\n' $new_artifacts >&2
      echo "fuzz.sh: reproduce with build-fuzz/bin/$t <file>; once fixed, commit the file to" \
        "fuzz/regressions/$t/ (docs/reliability.md)." >&2
    fi
    echo "fuzz.sh: full output: build-fuzz/logs/$t.log" >&2
    failed=1
  else
    echo "fuzz.sh: $t: $(( $(date +%s) - t0 )) s, $runs inputs in $processes process(es)," \
      "corpus $(ls "$corpus" | wc -l) files, no finding"
  fi
done

echo "fuzz.sh: done in $(( $(date +%s) - start )) s"
exit "$failed"
