#!/usr/bin/env bash
# Slurm array job: one array task runs one shard of a jcsweep sweep.
# Submit it through submit.sh (which sets the variables below), e.g.
#   sweeps/slurm/submit.sh sweeps/table1.toml 16 /scratch/$USER/table1
# Site options (partition, account, time, cpus) go on the sbatch command line
# (submit.sh passes SBATCH_EXTRA and its extra arguments through), not here.
#
# Environment (from sbatch --export):
#   SPEC     sweep spec (absolute path)
#   OUT      output root; this task writes $OUT/shard-$SLURM_ARRAY_TASK_ID
#   JCSWEEP  jcsweep binary (default: jcsweep on PATH)
#   SHARDS   total number of shards; the shard is TASK_ID/SHARDS, so array
#            index K is always shard K, also when one task is resubmitted
#            alone (--array=K). Unset: jcsweep takes the shard from Slurm's
#            SLURM_ARRAY_TASK_ID/_MIN/_COUNT itself.
#   RESUME   1: pass --resume (rerun of a failed or cut-off task)
#SBATCH --job-name=jcsweep
#SBATCH --cpus-per-task=1
set -euo pipefail

: "${SPEC:?SPEC not set (submit through sweeps/slurm/submit.sh)}"
: "${OUT:?OUT not set (submit through sweeps/slurm/submit.sh)}"
: "${SLURM_ARRAY_TASK_ID:?not running as a Slurm array task}"
JCSWEEP=${JCSWEEP:-jcsweep}

args=(sweep "$SPEC" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID")
if [ -n "${SHARDS:-}" ]; then
  args+=(--shard "$SLURM_ARRAY_TASK_ID/$SHARDS")
fi
if [ -n "${SLURM_CPUS_PER_TASK:-}" ]; then
  args+=(--threads "$SLURM_CPUS_PER_TASK")
fi
if [ "${RESUME:-0}" = 1 ]; then
  args+=(--resume)
fi

echo "jcsweep array task $SLURM_ARRAY_JOB_ID/$SLURM_ARRAY_TASK_ID on $(hostname):" \
  "$JCSWEEP ${args[*]}"
exec "$JCSWEEP" "${args[@]}"
