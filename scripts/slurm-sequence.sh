#!/bin/bash
# A Slurm job array that renders a pbrt sequence, one shard per array task:
#
#   sbatch --array=0-63 scripts/slurm-sequence.sh SCENE.pbrt OUTDIR [pbrt options...]
#
# Task I of N runs `pbrt --shard I/N --resume --manifest OUTDIR/shard-I-of-N.manifest` in
# OUTDIR (the film's relative file names land there). --resume makes a requeued or rerun task
# continue where it stopped: frames whose files are complete and hold their frame are kept.
# When the array is done, `pbrt-vismap verify OUTDIR` checks every shard and prints the frames
# to rerun (docs/cluster.md). PBRT names the pbrt executable; by default `pbrt` on the PATH,
# else build/bin/pbrt below the directory sbatch was run from (sbatch runs a copy of this
# script, so its own location says nothing).
#SBATCH --job-name=pbrt-sequence
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 SCENE.pbrt OUTDIR [pbrt options...]" >&2
  exit 2
fi
scene=$(realpath "$1")
outdir=$2
shift 2

index=${SLURM_ARRAY_TASK_ID:?"not a Slurm array task (run it with sbatch --array)"}
if [ -n "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  count=$SLURM_ARRAY_TASK_COUNT
else
  count=$(( SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1 ))
fi
# Arrays that do not start at 0 (--array=1-8) still give shards 0..N-1.
index=$(( index - ${SLURM_ARRAY_TASK_MIN:-0} ))

pbrt=${PBRT:-$(command -v pbrt || echo "${SLURM_SUBMIT_DIR:-.}/build/bin/pbrt")}
mkdir -p "$outdir"
cd "$outdir"
exec "$pbrt" --quiet --resume --shard "$index/$count" \
  --manifest "shard-$index-of-$count.manifest" "$@" "$scene"
