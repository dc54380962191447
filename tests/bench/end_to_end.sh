#!/usr/bin/env bash
# End-to-end performance figures of jcsweep against its targets, as a table.
#
#   tests/bench/end_to_end.sh [--full] [--sweep-runs N] JCSWEEP_BINARY [WORKDIR]
#
# Measures, each line carrying the core count (nproc) and `jcsweep --version`
# so that figures from different machines and builds are not confused:
#   - `jcsweep table1 --threads 2` wall time, best and median of 3 (<= 1.0 s);
#   - a 1,000-case sweep (case 4, 10 x 10 x 10 grid, --no-plots) with
#     --threads 1 and --threads 2: cases/s (>= 25 with 2 threads) and the
#     2-thread / 1-thread throughput ratio (>= 1.8);
#   - peak resident memory (<= 150 MB) of the 1,000-case sweep and of a
#     3,000-case sweep (the same grid x 3 replicates), to show it does not
#     grow with the case count; --full adds the 10,000-case sweep (x 10
#     replicates; several minutes).
# --sweep-runs N repeats each 1,000-case sweep N times and keeps the best
# (default 1: a run takes a minute or more).
#
# Wall time is measured around the process (date +%s%N), so it includes
# start-up and writing results. Peak memory is GNU time's maximum resident
# set size when /usr/bin/time is GNU time, else VmHWM polled from
# /proc/PID/status. On a loaded machine every figure is pessimistic; the
# load averages before and after are printed for that reason.
#
# A report, not a test: exits 0 whatever the figures (2 for a bad command line).
set -u

usage() {
  echo "usage: $0 [--full] [--sweep-runs N] JCSWEEP_BINARY [WORKDIR]" >&2
  exit 2
}

full=0
sweep_runs=1
positional=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --full) full=1 ;;
    --sweep-runs)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || usage
      sweep_runs="$2"
      shift
      ;;
    -h | --help) usage ;;
    -*) usage ;;
    *) positional+=("$1") ;;
  esac
  shift
done
[[ ${#positional[@]} -ge 1 && ${#positional[@]} -le 2 ]] || usage

binary="${positional[0]}"
if [[ ! -x "$binary" ]]; then
  echo "$0: not an executable: $binary" >&2
  exit 2
fi
binary="$(cd "$(dirname "$binary")" && pwd)/$(basename "$binary")"
if [[ ${#positional[@]} -eq 2 ]]; then
  workdir="${positional[1]}"
  mkdir -p "$workdir" || exit 2
else
  workdir="$(mktemp -d "${TMPDIR:-/tmp}/jcsweep_e2e.XXXXXX")" || exit 2
fi
workdir="$(cd "$workdir" && pwd)"

cores="$(nproc)"
version="$("$binary" --version 2>/dev/null | head -n 1)"
[[ -n "$version" ]] || version="unknown"

gnu_time=0
if [[ -x /usr/bin/time ]] && /usr/bin/time -v true >/dev/null 2>&1; then
  gnu_time=1
fi

# --- Measurement helpers -----------------------------------------------------

# run_measured LOG CMD...: runs CMD (stdout and stderr to LOG) and sets
# WALL_S (seconds), PEAK_KB (peak RSS in KiB), CPU_S (user + system
# seconds) and CPU_PCT (CPU_S / WALL_S in %), the last three empty if
# unknown, and RC.
run_measured() {
  local log="$1"
  shift
  local start end
  PEAK_KB=""
  CPU_S=""
  CPU_PCT=""
  if [[ $gnu_time -eq 1 ]]; then
    local tfile="$log.time"
    start=$(date +%s%N)
    /usr/bin/time -v -o "$tfile" "$@" >"$log" 2>&1
    RC=$?
    end=$(date +%s%N)
    PEAK_KB=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$tfile")
    CPU_S=$(awk -F': ' '/User time|System time/ {s += $2} END {printf "%.2f", s}' "$tfile")
  else
    # VmHWM is the process's own high-water mark, so a coarse poll loses
    # nothing but the last interval before exit.
    start=$(date +%s%N)
    "$@" >"$log" 2>&1 &
    local pid=$!
    local hwm
    while kill -0 "$pid" 2>/dev/null; do
      hwm=$(awk '/^VmHWM:/ {print $2}' "/proc/$pid/status" 2>/dev/null)
      [[ -n "$hwm" ]] && PEAK_KB="$hwm"
      sleep 0.05
    done
    wait "$pid"
    RC=$?
    end=$(date +%s%N)
  fi
  WALL_S=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.3f", (b - a) / 1e9}')
  if [[ -n "$CPU_S" ]]; then
    CPU_PCT=$(awk -v c="$CPU_S" -v w="$WALL_S" 'BEGIN {printf "%.0f", 100 * c / w}')
  fi
}

# Prints the minimum / median of the numbers given.
min_of() { printf '%s\n' "$@" | sort -g | head -n 1; }
median_of() {
  printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {
    if (NR % 2) print v[(NR + 1) / 2]; else printf "%.3f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
max_of() { printf '%s\n' "$@" | sort -g | tail -n 1; }

kb_to_mb() { awk -v k="$1" 'BEGIN {printf "%.1f", k * 1024 / 1e6}'; }

# verdict VALUE OP LIMIT -> PASS / MISS (OP is <= or >=); "-" if no value.
verdict() {
  [[ -n "$1" ]] || { echo "-"; return; }
  awk -v v="$1" -v op="$2" -v l="$3" 'BEGIN {
    ok = (op == "<=") ? (v <= l) : (v >= l); print ok ? "PASS" : "MISS" }'
}

rows=()
# row FIGURE VALUE UNIT TARGET VERDICT
row() {
  rows+=("$(printf '%-46s %10s %-7s %-8s %-8s %5s  %s' \
    "$1" "$2" "$3" "$4" "$5" "$cores" "$version")")
}

load() { awk '{print $1, $2, $3}' /proc/loadavg; }

# write_spec FILE NAME REPLICATES: case 4 on a 10 x 10 x 10 grid; all 1,000
# points differ in their physics, so none is deduplicated.
write_spec() {
  cat >"$1" <<EOF
# Written by tests/bench/end_to_end.sh: 1000 grid points x $3 replicate(s).
name = "$2"
seed = 1
replicates = $3

[base]
case = "4"

[grid]
spring_amplitude_m = [0.0, 0.005, 0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.045]
rotation_amplitude_deg = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
noise_scale = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]
EOF
}

failures=()
note_failure() { failures+=("$1 exited $2; log: $3"); }

# run_sweep SPEC CASES THREADS TAG: one sweep into a fresh directory; sets
# WALL_S, PEAK_KB, RC.
run_sweep() {
  local out="$workdir/out_$4"
  rm -rf "$out"
  run_measured "$workdir/$4.log" "$binary" sweep "$1" --out "$out" \
    --threads "$3" --no-plots
  [[ $RC -eq 0 ]] || note_failure "sweep $4" "$RC" "$workdir/$4.log"
  rm -rf "$out"  # results of 10,000 runs are not worth keeping here
}

echo "jcsweep end-to-end figures: $version, $cores cores, workdir $workdir"
echo "load average (1/5/15 min) before: $(load)"
[[ $gnu_time -eq 1 ]] || echo "GNU time not found: peak memory from polled VmHWM"

# --- table1 ------------------------------------------------------------------

t1_times=()
for i in 1 2 3; do
  rm -rf "$workdir/t1"
  run_measured "$workdir/table1_$i.log" "$binary" table1 --threads 2 --out "$workdir/t1"
  if [[ $RC -eq 0 ]]; then
    t1_times+=("$WALL_S")
  else
    note_failure "table1 run $i" "$RC" "$workdir/table1_$i.log"
  fi
done
if [[ ${#t1_times[@]} -gt 0 ]]; then
  best=$(min_of "${t1_times[@]}")
  row "table1 --threads 2, best of ${#t1_times[@]}" "$best" "s" "<= 1.0" \
    "$(verdict "$best" "<=" 1.0)"
  row "table1 --threads 2, median" "$(median_of "${t1_times[@]}")" "s" "(info)" ""
else
  row "table1 --threads 2" "failed" "" "<= 1.0" "MISS"
fi

# --- 1,000-case sweeps -------------------------------------------------------

spec1k="$workdir/sweep_1k.toml"
write_spec "$spec1k" "e2e_1k" 1

# Besides the wall-clock rate, the CPU share the sweep got and its cases per
# CPU-second: on a shared machine a 2-thread run that gets ~100 % CPU was
# starved of its second core, and only the per-CPU-second rate says whether
# the code (rather than the load) limits the scaling.
declare -A rate
declare -A peak1k
declare -A cpu_pct
declare -A cpu_rate
for threads in 1 2; do
  rates=()
  peaks=()
  for ((i = 1; i <= sweep_runs; i++)); do
    run_sweep "$spec1k" 1000 "$threads" "sweep1k_t${threads}_$i"
    if [[ $RC -eq 0 ]]; then
      r="$(awk -v w="$WALL_S" 'BEGIN {printf "%.2f", 1000 / w}')"
      rates+=("$r")
      [[ -n "$PEAK_KB" ]] && peaks+=("$PEAK_KB")
      # The CPU figures of the best (fastest) run.
      if [[ -n "$CPU_S" && "$r" == "$(max_of "${rates[@]}")" ]]; then
        cpu_pct[$threads]="$CPU_PCT"
        cpu_rate[$threads]=$(awk -v c="$CPU_S" 'BEGIN {printf "%.2f", 1000 / c}')
      fi
    fi
  done
  if [[ ${#rates[@]} -gt 0 ]]; then
    rate[$threads]=$(max_of "${rates[@]}")
  else
    rate[$threads]=""
  fi
  if [[ ${#peaks[@]} -gt 0 ]]; then
    peak1k[$threads]=$(max_of "${peaks[@]}")
  else
    peak1k[$threads]=""
  fi
done

runs_note="best of $sweep_runs"
row "sweep 1000 cases --threads 1 ($runs_note)" "${rate[1]:-failed}" "case/s" "(info)" ""
row "sweep 1000 cases --threads 2 ($runs_note)" "${rate[2]:-failed}" "case/s" ">= 25" \
  "$(verdict "${rate[2]}" ">=" 25)"
ratio=""
if [[ -n "${rate[1]}" && -n "${rate[2]}" ]]; then
  ratio=$(awk -v a="${rate[1]}" -v b="${rate[2]}" 'BEGIN {printf "%.2f", b / a}')
fi
row "throughput ratio 2 threads / 1 thread" "${ratio:-n/a}" "x" ">= 1.8" \
  "$(verdict "$ratio" ">=" 1.8)"
for threads in 1 2; do
  [[ -n "${cpu_pct[$threads]:-}" ]] || continue
  row "  CPU share got, --threads $threads" "${cpu_pct[$threads]}" "%" "(info)" ""
  row "  cases per CPU-second, --threads $threads" "${cpu_rate[$threads]}" "case/s" "(info)" ""
done

# --- Peak memory -------------------------------------------------------------

mb=""
[[ -n "${peak1k[2]}" ]] && mb=$(kb_to_mb "${peak1k[2]}")
row "peak RSS, 1000-case sweep, 2 threads" "${mb:-n/a}" "MB" "<= 150" \
  "$(verdict "$mb" "<=" 150)"
mb=""
[[ -n "${peak1k[1]}" ]] && mb=$(kb_to_mb "${peak1k[1]}")
row "peak RSS, 1000-case sweep, 1 thread" "${mb:-n/a}" "MB" "(info)" ""

if [[ $full -eq 1 ]]; then
  big_cases=10000
  big_replicates=10
else
  big_cases=3000
  big_replicates=3
fi
specbig="$workdir/sweep_${big_cases}.toml"
write_spec "$specbig" "e2e_${big_cases}" "$big_replicates"
run_sweep "$specbig" "$big_cases" 2 "sweep${big_cases}_t2"
mb=""
if [[ $RC -eq 0 && -n "$PEAK_KB" ]]; then
  mb=$(kb_to_mb "$PEAK_KB")
  big_rate=$(awk -v w="$WALL_S" -v n="$big_cases" 'BEGIN {printf "%.2f", n / w}')
fi
row "peak RSS, ${big_cases}-case sweep, 2 threads" "${mb:-n/a}" "MB" "<= 150" \
  "$(verdict "$mb" "<=" 150)"
[[ -n "$mb" ]] && row "sweep ${big_cases} cases --threads 2 (1 run)" "$big_rate" "case/s" "(info)" ""
[[ $full -eq 1 ]] || row "peak RSS, 10000-case sweep" "skipped" "" "<= 150" "(--full)"

# --- Report ------------------------------------------------------------------

echo
printf '%-46s %10s %-7s %-8s %-8s %5s  %s\n' "figure" "value" "unit" "target" "" "nproc" "version"
printf '%s\n' "${rows[@]}"
echo
echo "load average (1/5/15 min) after: $(load)"
for f in "${failures[@]}"; do echo "FAILED: $f"; done
exit 0
