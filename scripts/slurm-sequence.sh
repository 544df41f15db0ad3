#!/bin/bash
# A Slurm job array that renders a pbrt sequence, one shard per array task:
#
#   sbatch --array=0-63 scripts/slurm-sequence.sh SCENE.pbrt OUTDIR [pbrt options...]
#
# Task I of N runs `pbrt --shard I/N --resume --manifest OUTDIR/shard-I-of-N.manifest` in
# OUTDIR (the film's relative file names land there). --resume makes a requeued or rerun task
# continue where it stopped: frames whose files are complete and hold their frame are kept.
# When the array is done, `pbrt-vismap verify OUTDIR` checks every shard and prints the frames
# to rerun (docs/cluster.md). For a large sequence pass `--outfile NAME.vismaps`: every task
# writes its chunks into the one bundle OUTDIR/NAME.vismaps (their ranges never overlap), and
# `pbrt-vismap merge OUTDIR/NAME.vismaps FINAL.vismaps` gives the bundle one run writes. PBRT names the pbrt executable; by default `pbrt` on the PATH,
# else build/bin/pbrt below the directory sbatch was run from (sbatch runs a copy of this
# script, so its own location says nothing).
#SBATCH --job-name=pbrt-sequence
#SBATCH --requeue
#SBATCH --open-mode=append
# SIGTERM two minutes before a time limit, to the batch shell, which exec's pbrt: it finishes
# the frames in flight and writes its manifest before Slurm's SIGKILL (KillWait).
#SBATCH --signal=B:TERM@120
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 SCENE.pbrt OUTDIR [pbrt options...]" >&2
  exit 2
fi
scene=$(realpath "$1")
outdir=$2
shift 2

task=${SLURM_ARRAY_TASK_ID:?"not a Slurm array task (run it with sbatch --array)"}
min=${SLURM_ARRAY_TASK_MIN:?} max=${SLURM_ARRAY_TASK_MAX:?}
# The shard count: SHARDS if set (resubmitting a few tasks of a bigger array:
# SHARDS=64 sbatch --array=5,17 ...), else the array's own range, which must then be whole
# (--array=0-63 or 1-64; not 0-63:2 or 1,3,5, which would leave frames to no task).
if [ -n "${SHARDS:-}" ]; then
  count=$SHARDS
  index=$task
else
  count=$(( max - min + 1 ))
  if [ -n "${SLURM_ARRAY_TASK_COUNT:-}" ] && [ "$SLURM_ARRAY_TASK_COUNT" != "$count" ]; then
    echo "slurm-sequence: the array $min-$max has gaps or a step ($SLURM_ARRAY_TASK_COUNT tasks);" \
      "set SHARDS=N to name the shard count" >&2
    exit 2
  fi
  index=$(( task - min ))
fi
if [ "$index" -lt 0 ] || [ "$index" -ge "$count" ]; then
  echo "slurm-sequence: shard $index is not in 0..$((count - 1))" >&2
  exit 2
fi

pbrt=${PBRT:-$(command -v pbrt || echo "${SLURM_SUBMIT_DIR:-$PWD}/build/bin/pbrt")}
pbrt=$(realpath "$pbrt")
mkdir -p "$outdir"
cd "$outdir"
exec "$pbrt" --quiet --resume --shard "$index/$count" \
  --manifest "shard-$index-of-$count.manifest" "$@" "$scene"
