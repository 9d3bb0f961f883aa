#!/bin/bash
# A study as a Slurm job array: one array task per point (`lidarbench sweep STUDY --point I`),
# then a merge job that runs after every task (docs/sweeps.md). Submit through the wrapper
# mode, which sizes the array from the study:
#
#   tools/slurm/sweep.sbatch submit studies/beams_and_rate.yaml /shared/sweeps/beams
#
# OUT must be on a file system every node sees. LIDARBENCH (default: lidarbench on PATH)
# names the binary. Rerunning the same command resumes: complete points are skipped.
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
  n=$("$LIDARBENCH" sweep "$study" --count)  # validates the whole study first (exit 2)
  array=$(sbatch --parsable --array="0-$((n - 1))" "$0" point "$study" "$out")
  sbatch --dependency="afterany:${array}" --job-name=lidarbench-sweep-merge \
    --wrap="$LIDARBENCH sweep merge '$out'"
  echo "submitted $n points as job array $array; merge runs after it"
  exit 0
fi

if [ "${1:-}" = point ]; then
  # One array task: point SLURM_ARRAY_TASK_ID of the study, one simulation process.
  "$LIDARBENCH" sweep "$2" --out "$3" --point "${SLURM_ARRAY_TASK_ID:?not an array task}"
  exit 0
fi

echo "usage: sweep.sbatch submit STUDY OUT" >&2
exit 2
