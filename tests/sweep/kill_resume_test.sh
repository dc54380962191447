#!/usr/bin/env bash
# kill -9 a running sweep at several moments, --resume it, and check that the
# result equals an uninterrupted run's (timing columns aside). Also checks
# the command-line errors of `jcsweep sweep`.
# Usage: kill_resume_test.sh JCSWEEP SPEC WORKDIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"
jcsweep=$1 spec=$2 work=$3
rm -rf "$work"
mkdir -p "$work"


start=$(date +%s.%N)
"$jcsweep" sweep "$spec" --out "$work/full" --threads 2 --no-plots > /dev/null 2>&1
took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
total=$(($(wc -l < "$work/full/results.csv") - 1))
untimed "$work/full/results.csv" > "$work/full.untimed"

# Kill at fractions of the uninterrupted run's wall time: before the first
# row, mid-run, and near the end (while summary and plots are written).
interrupted=0
mid_run=0
for fraction in 0.05 0.4 0.55 0.7 0.85 0.97; do
  delay=$(awk -v t="$took" -v f="$fraction" 'BEGIN { print t * f }')
  out="$work/killed_$fraction"
  "$jcsweep" sweep "$spec" --out "$out" --threads 2 --no-plots > /dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -9 "$pid" 2> /dev/null || true
  wait "$pid" 2> /dev/null || true
  rows=0
  if [ -f "$out/results.csv" ]; then rows=$(($(wc -l < "$out/results.csv") - 1)); fi
  if [ "$rows" -lt "$total" ]; then interrupted=$((interrupted + 1)); fi
  if [ "$rows" -gt 0 ] && [ "$rows" -lt "$total" ]; then mid_run=$((mid_run + 1)); fi
  "$jcsweep" sweep "$spec" --out "$out" --threads 2 --no-plots --resume > "$out.log" 2>&1 || {
    echo "FAIL: resume after kill at $delay s exited non-zero"; cat "$out.log"; exit 1; }
  if ! diff -q <(untimed "$out/results.csv") "$work/full.untimed" > /dev/null; then
    echo "FAIL: resumed results after kill at $delay s ($rows rows) differ from the uninterrupted run"
    diff <(untimed "$out/results.csv") "$work/full.untimed" | head -5
    exit 1
  fi
  cmp -s "$out/summary.csv" "$work/full/summary.csv" || { echo "FAIL: summary differs ($delay s)"; exit 1; }
  printf 'kill at %.3f s (%s of the run): %s of %s rows written; resumed to equality\n' \
    "$delay" "$fraction" "$rows" "$total"
done
if [ "$mid_run" -eq 0 ]; then
  echo "FAIL: no kill landed mid-run (with some rows written); the test proved nothing"
  exit 1
fi

# Command-line errors: exit 2 and a message naming the problem.
expect_exit 2 "exists: use --resume" "$jcsweep" sweep "$spec" --out "$work/full"
printf 'name = "bad"\n[base]\nsample_rate_hz = -5\n' > "$work/bad.toml"
expect_exit 2 "bad.toml:3:18: key 'base.sample_rate_hz'" "$jcsweep" sweep "$work/bad.toml" --out "$work/bad"
[ ! -e "$work/bad" ] || { echo "FAIL: a rejected spec created its output directory"; exit 1; }
expect_exit 2 "cannot\|No such\|open" "$jcsweep" sweep "$work/missing.toml" --out "$work/missing"
echo "$interrupted of 6 kills interrupted the sweep ($mid_run mid-run); all resumed runs equal the uninterrupted one"
