#!/bin/bash
# One shard of a 1,600-match tournament per array task: sbatch --array=0-15 tournament.sbatch
# Then: cmunited tournament merge out/shard-*.json
#SBATCH --job-name=cmunited-tournament
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
#SBATCH --output=out/shard-%a.log
set -euo pipefail
SHARDS=16
mkdir -p out
./target/release/cmunited tournament \
    --us full --them chaser --matches 1600 --seed 100000 --half-s 120 --robots 5 --preset robocup99 \
    --jobs "${SLURM_CPUS_PER_TASK}" --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" --json \
    > "out/shard-${SLURM_ARRAY_TASK_ID}.json"
