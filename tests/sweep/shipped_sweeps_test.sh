#!/usr/bin/env bash
# The shipped sweeps: sweeps/smoke.toml runs and writes every output;
# sweeps/table1.toml gives exactly `jcsweep table1`'s numbers, and passes
# the Table 1 accuracy gates of sweeps/gates/table1.toml.
# Usage: shipped_sweeps_test.sh JCSWEEP SOURCE_DIR WORKDIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"
jcsweep=$1 source=$2 work=$3
rm -rf "$work"
mkdir -p "$work"

"$jcsweep" sweep "$source/sweeps/smoke.toml" --out "$work/smoke" --threads 2 > "$work/smoke.log" 2>&1 \
  || { cat "$work/smoke.log"; fail "smoke sweep exited non-zero"; }
for f in results.csv summary.csv provenance.json; do
  [ -s "$work/smoke/$f" ] || fail "smoke sweep wrote no $f"
done
rows=$(($(wc -l < "$work/smoke/results.csv") - 1))
[ "$rows" -eq 8 ] || fail "smoke results.csv has $rows rows, expected 4 grid points x 2 replicates"
# 2 axes: an RMSE and a coverage (SOM states intervals) plot per axis and one heat-map figure.
plots=$(ls "$work/smoke/plots"/*.png 2> /dev/null | wc -l)
[ "$plots" -eq 5 ] || fail "smoke sweep drew $plots plots, expected 5"
echo "smoke: $rows rows, $plots plots"

# sweeps/table1.toml against `jcsweep table1`, at table1.csv's 6 digits.
"$jcsweep" sweep "$source/sweeps/table1.toml" --out "$work/t1sweep" --no-plots > /dev/null 2>&1 \
  || fail "table1 sweep exited non-zero"
"$jcsweep" table1 --out "$work/t1" > /dev/null 2>&1 || fail "jcsweep table1 exited non-zero"
columns="sfo_rmse_mm sfo_r_x sfo_r_y sfo_unfiltered_rmse_mm som_rmse_mm windowed_som_rmse_mm batch_rmse_mm batch_r_x batch_r_y batch_rigid_rmse_mm"
pick() {  # pick FILE KEYCOLUMN: "key column=value(6 digits) ..." per row
  awk -F, -v key="$2" -v columns="$columns" '
    NR == 1 { for (i = 1; i <= NF; i++) index_of[$i] = i; next }
    { line = $(index_of[key]); n = split(columns, c, " ")
      for (k = 1; k <= n; k++) { v = $(index_of[c[k]]); line = line " " c[k] "=" (v == "" ? "" : sprintf("%.6g", v)) }
      print line }' "$1" | sort
}
pick "$work/t1sweep/results.csv" case > "$work/sweep.txt"
pick "$work/t1/table1.csv" case > "$work/table1.txt"
diff "$work/sweep.txt" "$work/table1.txt" || fail "sweeps/table1.toml results differ from jcsweep table1"
echo "table1 sweep equals jcsweep table1 in $(wc -l < "$work/table1.txt") cases"

"$jcsweep" gate "$source/sweeps/gates/table1.toml" "$work/t1sweep" > "$work/gate.log" 2>&1 \
  || { cat "$work/gate.log"; fail "the Table 1 gates failed"; }
tail -n 1 "$work/gate.log"
