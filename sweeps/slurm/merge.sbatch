#!/usr/bin/env bash
# Slurm job that merges the shards of a sweep written by sweep.sbatch into
# $OUT/merged (results.csv, summary.csv, provenance.json, plots/).
# submit.sh submits it with --dependency=afterok:<array job>, so it starts
# only once every array task has succeeded. To merge by hand after rerunning
# a failed task:
#   sbatch --export=ALL,OUT=$OUT,JCSWEEP=$JCSWEEP sweeps/slurm/merge.sbatch
#
# Environment (from sbatch --export):
#   OUT      output root holding shard-*/ (absolute path)
#   JCSWEEP  jcsweep binary (default: jcsweep on PATH)
#SBATCH --job-name=jcsweep-merge
#SBATCH --cpus-per-task=1
set -euo pipefail

: "${OUT:?OUT not set (submit through sweeps/slurm/submit.sh)}"
JCSWEEP=${JCSWEEP:-jcsweep}

shopt -s nullglob
shards=("$OUT"/shard-*)
if ((${#shards[@]} == 0)); then
  echo "merge.sbatch: no shard directories under $OUT" >&2
  exit 1
fi

echo "jcsweep merge of ${#shards[@]} shards on $(hostname):" \
  "$JCSWEEP merge ${shards[*]} --out $OUT/merged"
exec "$JCSWEEP" merge "${shards[@]}" --out "$OUT/merged"
