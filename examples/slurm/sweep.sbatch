#!/bin/bash
# A drumline sweep as a Slurm job array: each array task runs one shard of the sweep
# into its own directory; a last step merges the shards into one table.
#
#   sbatch --array=1-8 examples/slurm/sweep.sbatch cases/ocean/heave-600s.toml
#   # when all tasks are done (or as a dependent job: --dependency=afterok:<jobid>):
#   drumline sweep --merge sweep-shards/* --out sweep
#
# Every task gets the same command (the same grid), so shard I/N of the same plan; a
# task that is requeued or rerun resumes its shard (finished runs are skipped).
#SBATCH --job-name=drumline-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=sweep-%A_%a.log

set -euo pipefail
CASE=${1:?usage: sbatch --array=1-N sweep.sbatch CASE.toml}
I=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N)}
N=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=1-N)}

drumline sweep "$CASE" \
    --grid cable.length=500,1000,1500,2000 \
    --grid end.mass=500,1000,2000 \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$I/$N" \
    --out "sweep-shards/$I"
