#!/bin/bash
# One OrchardLab batch as a Slurm job array: task I of N runs every N-th
# frame from frame I into the shared batch folder, so the array covers the
# dataset once. A task that is requeued or resubmitted (node failure, time
# limit) continues where it stopped: --resume skips frames already written.
#
#   sbatch --array=0-7 resources/slurm/orchardlab-batch.sbatch DATASET OUT [batch options]
#   orchardlab-cli merge OUT --out results.json      # when the array is done
#   orchardlab-cli eval --results results.json
#
# The array's task ids must be 0..N-1 (--array=0-7, optionally %K to run at
# most K at once). ORCHARDLAB_CLI names the binary when it is not on PATH.
# Every batch option passes through (--pipeline, --preset, --set, --seed, --gt).
#SBATCH --job-name=orchardlab-batch
#SBATCH --cpus-per-task=1
#SBATCH --output=orchardlab-batch-%A_%a.log
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-N $0 DATASET OUT [batch options]" >&2
  exit 2
fi
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  echo "$0: not a task of a job array; submit it with sbatch --array=0-N" >&2
  exit 2
fi
dataset=$1
out=$2
shift 2
exec "${ORCHARDLAB_CLI:-orchardlab-cli}" batch "$dataset" --out "$out" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --resume --progress lines "$@"
