#!/usr/bin/env bash
# --shard K/N by hand for N = 1, 3 and 7, merged, equals an unsharded run
# (timing columns aside); merge refuses other seeds and duplicated runs and
# reports missing ones.
# Usage: shard_test.sh JCSWEEP SPEC WORKDIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"
jcsweep=$1 spec=$2 work=$3
rm -rf "$work"
mkdir -p "$work"

"$jcsweep" sweep "$spec" --out "$work/full" --no-plots > /dev/null 2>&1 || fail "unsharded run"
untimed "$work/full/results.csv" > "$work/full.untimed"
for n in 1 3 7; do
  dirs=()
  for ((k = 0; k < n; k++)); do
    "$jcsweep" sweep "$spec" --shard "$k/$n" --out "$work/n$n/shard-$k" --no-plots > /dev/null 2>&1 \
      || fail "shard $k/$n"
    dirs+=("$work/n$n/shard-$k")
  done
  "$jcsweep" merge "${dirs[@]}" --out "$work/n$n/merged" > /dev/null || fail "merge of $n shards"
  diff <(untimed "$work/n$n/merged/results.csv") "$work/full.untimed" > /dev/null \
    || fail "merged results of $n shards differ from the unsharded run"
  cmp -s "$work/n$n/merged/summary.csv" "$work/full/summary.csv" \
    || fail "merged summary of $n shards differs"
  echo "N = $n: merged shards equal the unsharded run"
done

sed 's/^seed = .*/seed = 99/' "$spec" > "$work/other_seed.toml"
"$jcsweep" sweep "$work/other_seed.toml" --shard 1/3 --out "$work/other" --no-plots > /dev/null 2>&1
expect_exit 2 "with seed 99" "$jcsweep" merge "$work/n3/shard-0" "$work/other" --out "$work/bad1"
expect_exit 2 "in both" "$jcsweep" merge "$work/n3/shard-0" "$work/n3/shard-0" --out "$work/bad2"
expect_exit 2 "runs are in no shard" "$jcsweep" merge "$work/n3/shard-0" "$work/n3/shard-1" --out "$work/bad3"
cp -r "$work/n3/shard-0" "$work/corrupt"
echo "0,1" >> "$work/corrupt/results.csv"
expect_exit 2 "results.csv:$(wc -l < "$work/corrupt/results.csv"): 2 fields, the header has" \
  "$jcsweep" merge "$work/corrupt" "$work/n3/shard-1" "$work/n3/shard-2" --out "$work/bad5"
expect_exit 2 "expected K/N" "$jcsweep" sweep "$spec" --shard 3/3 --out "$work/bad4"
# The shard from a Slurm array's environment (an array starting at 4).
SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=4 SLURM_CPUS_PER_TASK=1 \
  "$jcsweep" sweep "$spec" --out "$work/slurm-env" --no-plots > /dev/null 2>&1 || fail "slurm-env run"
diff <(untimed "$work/slurm-env/results.csv") <(untimed "$work/n3/shard-1/results.csv") > /dev/null \
  || fail "SLURM_ARRAY_TASK_ID 5 of an array starting at 4 is not shard 1/3"
grep -q '"threads": 1,' "$work/slurm-env/provenance.json" || fail "SLURM_CPUS_PER_TASK not used"
echo "merge refusals and the Slurm environment behave"
