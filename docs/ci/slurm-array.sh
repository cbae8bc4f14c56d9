#!/bin/bash
# Slurm: an array of 4 tasks; each reads SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (less the array's
# minimum, so --array=1-4 works as well as 0-3). Submit from a checkout built with ./hilbench.sh build:
#   sbatch docs/ci/slurm-array.sh
# and, when all four are done (or as a dependent job: sbatch --dependency=afterany:JOBID ...):
#   build/hilbench junit-merge results/junit.xml results/junit-*.xml
#SBATCH --job-name=hilbench-scenarios
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=results/slurm-%A_%a.out
set -euo pipefail
mkdir -p results
build/hilbench suite fixtures/scenarios -j "${SLURM_CPUS_PER_TASK:-2}" --no-plot \
  --durations tests/scenario/shipped_suite_durations.json \
  --junit "results/junit-${SLURM_ARRAY_TASK_ID}.xml" \
  --durations-out "results/durations-${SLURM_ARRAY_TASK_ID}.json" \
  --out "results/runs-${SLURM_ARRAY_TASK_ID}"
