#!/bin/bash
# Submits a sweep as a Slurm job array of SHARDS tasks and its merge after it:
#   PLAN=plans/table4.toml SHARDS=8 deploy/slurm/submit.sh
# HEVSIZE, PARTS and OUT pass through to the jobs (see sweep.sbatch and merge.sbatch).
set -euo pipefail

here=$(dirname "$0")
SHARDS=${SHARDS:-8}
export PLAN=${PLAN:-plans/table4.toml} SHARDS
jid=$(sbatch --parsable --export=ALL --array=0-$((SHARDS - 1)) "$here/sweep.sbatch")
sbatch --parsable --export=ALL --dependency=afterok:"${jid%%;*}" "$here/merge.sbatch"
