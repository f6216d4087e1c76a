#!/bin/bash
# One shard of a hevsize sweep per task of a Slurm job array. Submit both steps with
# deploy/slurm/submit.sh, or by hand from the repository root:
#   jid=$(sbatch --parsable --array=0-7 deploy/slurm/sweep.sbatch)
#   sbatch --dependency=afterok:"$jid" deploy/slurm/merge.sbatch
# The array must be numbered from 0 (--array=0-(N-1)): the task id is the shard index. A task
# that fails or is requeued rewrites its part-K-of-N/ whole. Settings, from the environment:
#   HEVSIZE  the hevsize binary (default: hevsize on PATH)
#   PLAN     the sweep plan (default: plans/table4.toml)
#   PARTS    where the shards write part-K-of-N/ (default: hevsize-out/<plan stem>/sweep-parts)
#   SHARDS   the number of shards (default: the array's task count)
#SBATCH --job-name=hevsize-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=hevsize-sweep-%A_%a.out
set -euo pipefail

HEVSIZE=${HEVSIZE:-hevsize}
PLAN=${PLAN:-plans/table4.toml}
stem=$(basename "$PLAN" .toml)
PARTS=${PARTS:-hevsize-out/$stem/sweep-parts}
SHARDS=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?set SHARDS or run as a job array}}
: "${SLURM_ARRAY_TASK_ID:?run as a Slurm job array task (or set SLURM_ARRAY_TASK_ID)}"

# One rayon thread per allocated CPU.
if [ -n "${SLURM_CPUS_PER_TASK:-}" ]; then
    export RAYON_NUM_THREADS=$SLURM_CPUS_PER_TASK
fi

# hevsize reads the shard index from SLURM_ARRAY_TASK_ID.
exec "$HEVSIZE" sweep --plan "$PLAN" --shards "$SHARDS" --out "$PARTS" --quiet
