#!/bin/bash
# Slurm job array: the seed's Table 1 in 8 shards (one per array task), merged by a dependent job.
#   sbatch docs/examples/table1-array.sbatch
#   sbatch --dependency=afterok:<array job id> --wrap \
#     'sensei experiment merge runs/table1/shard-* --out runs/table1/merged'
#SBATCH --job-name=sensei-table1
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=12:00:00
#SBATCH --output=runs/table1/slurm-%A_%a.log
set -euo pipefail
SHARDS=${SLURM_ARRAY_TASK_COUNT:-8}
mkdir -p runs/table1
# The tasks and demonstrations of an active-learning run made first (sensei demo --out runs/demo,
# or sensei active cube6 --expert oracle --out runs/demo/active). Every shard uses the same
# --seed, --trials and --time: trial k's seed depends on k only.
sensei experiment table1 --from-active runs/demo/active --trials 30 --time 1800 --seed 1 \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" --out "runs/table1/shard-${SLURM_ARRAY_TASK_ID}"
