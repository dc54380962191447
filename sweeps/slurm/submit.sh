#!/usr/bin/env bash
# Submits a jcsweep sweep to Slurm as an array of SHARDS tasks (sweep.sbatch)
# plus a merge job (merge.sbatch) that runs once all of them succeeded.
#
#   sweeps/slurm/submit.sh SPEC SHARDS OUT [JCSWEEP_BINARY] [SBATCH_OPTION...]
#
# SPEC, OUT and the binary are made absolute, so the jobs do not depend on the
# directory they start in. Site options go to both sbatch calls, either as the
# arguments after JCSWEEP_BINARY or in SBATCH_EXTRA (split on spaces), e.g.
#   SBATCH_EXTRA="--partition=short --account=lab --time=02:00:00" \
#     sweeps/slurm/submit.sh sweeps/table1.toml 16 /scratch/$USER/t1 \
#     "$PWD/build/src/jcsweep" --cpus-per-task=8
# Options only for the array: SBATCH_ARRAY_EXTRA; only for the merge:
# SBATCH_MERGE_EXTRA. SHARDS_LIMIT=N runs at most N array tasks at once
# (--array=0-<SHARDS-1>%N).
# Job logs: OUT/logs/sweep-<job>_<task>.out and OUT/logs/merge-<job>.out.
# Prints the array job id and the merge job id, one a line.
set -euo pipefail

if (($# < 3)); then
  echo "usage: $0 SPEC SHARDS OUT [JCSWEEP_BINARY] [SBATCH_OPTION...]" >&2
  exit 2
fi
spec=$1 shards=$2 out=$3
shift 3
jcsweep=jcsweep
if (($# > 0)); then jcsweep=$1; shift; fi

if ! [[ "$shards" =~ ^[0-9]+$ ]] || ((shards < 1)); then
  echo "$0: SHARDS must be a positive integer, got '$shards'" >&2
  exit 2
fi
if [ ! -f "$spec" ]; then
  echo "$0: no such spec: $spec" >&2
  exit 2
fi
spec=$(realpath "$spec")
mkdir -p "$out/logs"
out=$(realpath "$out")
if [[ "$jcsweep" == */* ]]; then
  jcsweep=$(realpath "$jcsweep")
else
  jcsweep=$(command -v "$jcsweep") || { echo "$0: $jcsweep not on PATH" >&2; exit 2; }
fi
for v in "$spec" "$out" "$jcsweep"; do
  if [[ "$v" == *,* ]]; then
    echo "$0: paths passed through sbatch --export may not contain commas: $v" >&2
    exit 2
  fi
done

here=$(cd "$(dirname "$0")" && pwd)
read -r -a extra <<< "${SBATCH_EXTRA:-}"
read -r -a array_extra <<< "${SBATCH_ARRAY_EXTRA:-}"
read -r -a merge_extra <<< "${SBATCH_MERGE_EXTRA:-}"
array=0-$((shards - 1))
if [ -n "${SHARDS_LIMIT:-}" ]; then array+="%$SHARDS_LIMIT"; fi

array_id=$(sbatch --parsable --array="$array" \
  --output="$out/logs/sweep-%A_%a.out" \
  --export="ALL,SPEC=$spec,OUT=$out,JCSWEEP=$jcsweep,SHARDS=$shards" \
  "${extra[@]}" "${array_extra[@]}" "$@" "$here/sweep.sbatch")
array_id=${array_id%%;*}   # --parsable prints "id[;cluster]"

merge_id=$(sbatch --parsable --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
  --output="$out/logs/merge-%j.out" \
  --export="ALL,OUT=$out,JCSWEEP=$jcsweep" \
  "${extra[@]}" "${merge_extra[@]}" "$@" "$here/merge.sbatch")
merge_id=${merge_id%%;*}

echo "$array_id"
echo "$merge_id"
