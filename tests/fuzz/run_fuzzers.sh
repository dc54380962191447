#!/usr/bin/env bash
# Runs each libFuzzer target of a fuzz build for a bounded time and fails on
# any finding.
#
#   tests/fuzz/run_fuzzers.sh [-j JOBS] BUILD_DIR SECONDS_EACH [TARGET...]
#
# TARGET is recording_csv, spec, gates or summary_csv (default: all four; the
# executable is BUILD_DIR/tests/fuzz/TARGET_fuzz, built by `cmake --preset fuzz
# && cmake --build --preset fuzz`). JOBS targets run at once (default: the
# number of cores), each for SECONDS_EACH. Each target starts from a copy of its seed
# corpus tests/fuzz/corpus/TARGET/ in a temporary directory, so a run never
# grows the committed corpus, and uses tests/fuzz/TARGET.dict. A crash, a
# sanitizer report, an unexpected exception, a leak, an input slower than 10 s
# or one needing more than 2 GB is a finding: the script prints the input's
# path (under BUILD_DIR/fuzz-findings/TARGET/, kept with the run's log) and how
# to reproduce it, and exits 1 after running the remaining targets.
set -euo pipefail

jobs=$(nproc)
if [ "${1:-}" = "-j" ]; then
  jobs=${2:-}
  shift 2 || true
fi
if [ $# -lt 2 ] || ! [[ "$jobs" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: $0 [-j JOBS] BUILD_DIR SECONDS_EACH [TARGET...]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd)
seconds=$2
shift 2
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(recording_csv spec gates summary_csv); fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

# One target: its report goes to $work/$target.report, a finding marks
# $work/$target.failed, and $work/$target.done says that it ran to the end.
run_target() {
  local target=$1 exe="$build/tests/fuzz/$1_fuzz" out="$build/fuzz-findings/$1"
  local report="$work/$target.report"
  mkdir -p "$work/$target" "$out"
  rm -f "$out"/crash-* "$out"/timeout-* "$out"/oom-* "$out"/leak-* "$out"/log.txt
  cp -R "$here/corpus/$target/." "$work/$target/"

  echo "+ $target: ${seconds} s" >"$report"
  local rc=0
  "$exe" "$work/$target" -dict="$here/$target.dict" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$out/" -print_final_stats=1 >"$out/log.txt" 2>&1 || rc=$?

  # The last status line: "#RUNS DONE cov: C ft: F corp: N/SIZEb ... exec/s: E rss: R".
  local status
  status=$(grep -E '^#[0-9]+' "$out/log.txt" | tail -n 1 || true)
  echo "  ${status:-(stopped while loading the seed corpus)}" >>"$report"
  shopt -s nullglob
  local findings=("$out"/crash-* "$out"/timeout-* "$out"/oom-* "$out"/leak-*)
  shopt -u nullglob
  if [ "$rc" -ne 0 ] || [ ${#findings[@]} -gt 0 ]; then
    touch "$work/$target.failed"
    {
      echo "  FAILED (libFuzzer exit code $rc); the end of $out/log.txt:"
      tail -n 60 "$out/log.txt" | sed 's/^/  | /'
      for f in "${findings[@]}"; do
        echo "  finding: $f"
        for seed in "$here/corpus/$target"/*; do
          if cmp -s "$f" "$seed"; then
            echo "  (it is the seed tests/fuzz/corpus/$target/$(basename "$seed"):" \
              "a known finding or a regression)"
          fi
        done
        echo "  reproduce: $exe $f"
      done
    } >>"$report"
  fi
  touch "$work/$target.done"
}

for target in "${targets[@]}"; do
  if [ ! -x "$build/tests/fuzz/${target}_fuzz" ]; then
    echo "run_fuzzers: no $build/tests/fuzz/${target}_fuzz; build the fuzz preset first" >&2
    exit 2
  fi
done

# Each libFuzzer process is single-threaded: up to JOBS targets at once, each
# for its full SECONDS_EACH; the reports are printed in the targets' order.
running=0
for target in "${targets[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  run_target "$target" &
  running=$((running + 1))
done
wait || true

failed=()
for target in "${targets[@]}"; do
  cat "$work/$target.report" 2>/dev/null || echo "+ $target: no report"
  if [ ! -e "$work/$target.done" ]; then
    echo "  FAILED: run_fuzzers stopped before the end of this target's run"
    failed+=("$target")
  elif [ -e "$work/$target.failed" ]; then
    failed+=("$target")
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "run_fuzzers: findings in: ${failed[*]}" >&2
  exit 1
fi
echo "run_fuzzers: no findings (${targets[*]}, ${seconds} s each, ${jobs} at a time)"
