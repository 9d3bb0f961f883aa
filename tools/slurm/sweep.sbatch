#!/bin/bash
# A study as a Slurm job array: one array task per point (`lidarbench sweep STUDY --point I`),
# then a merge job that runs after every task, whatever their outcome (docs/sweeps.md). Submit
# through the wrapper mode, which validates the study and sizes the array:
#
#   tools/slurm/sweep.sbatch submit studies/beams_and_rate.yaml /shared/sweeps/beams
#
# OUT must be on a file system every node sees. LIDARBENCH (default: lidarbench on PATH) names
# the binary. Resubmitting the same command submits only the points that are not complete yet
# (`sweep --missing`): a cancelled or failed point is rerun alone, and the merge reports any
# point still missing with its index and reason (exit 1). Progress lines (done/total, rate,
# time left) appear in every task's log every LB_PROGRESS_INTERVAL_S seconds (default 10).
# Tested on a local one-node cluster by tests/e2e/slurm_test.cpp (tools/slurm/local_cluster.sh).
#SBATCH --job-name=lidarbench-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=00:30:00
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail
LIDARBENCH=${LIDARBENCH:-lidarbench}

if [ "${1:-}" = submit ]; then
  study=${2:?usage: sweep.sbatch submit STUDY OUT}
  out=${3:?usage: sweep.sbatch submit STUDY OUT}
  "$LIDARBENCH" validate "$study" >/dev/null  # every point's scenario, before anything is queued
  n=$("$LIDARBENCH" sweep "$study" --count)
  todo=$("$LIDARBENCH" sweep "$study" --out "$out" --missing)
  dependency=()
  if [ -n "$todo" ]; then
    array=$(sbatch --parsable --array="$todo" "$0" point "$study" "$out")
    dependency=(--dependency="afterany:${array}")
    echo "submitted points $todo of $n as job array $array"
  else
    echo "all $n points are complete: only the merge is submitted"
  fi
  merge=$(sbatch --parsable "${dependency[@]}" --job-name=lidarbench-sweep-merge \
    --cpus-per-task=1 --output=slurm-%x-%j.out --wrap="exec '$LIDARBENCH' sweep merge '$out'")
  echo "merge job $merge"
  exit 0
fi

if [ "${1:-}" = point ]; then
  # One array task: point SLURM_ARRAY_TASK_ID of the study, one simulation process. exec, so
  # that scancel's SIGTERM reaches the sweep, which stops its run and leaves NNNN.tmp marked
  # incomplete (the merge then names the point as interrupted).
  exec "$LIDARBENCH" sweep "$2" --out "$3" --point "${SLURM_ARRAY_TASK_ID:?not an array task}"
fi

echo "usage: sweep.sbatch submit STUDY OUT" >&2
exit 2
