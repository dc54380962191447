#!/usr/bin/env bash
# End-to-end test of sweeps/slurm/ under a REAL single-node Slurm.
#
#   tests/slurm/slurm_test.sh JCSWEEP SOURCE_DIR WORKDIR
#
# Starts munged, slurmctld and slurmd as root on 127.0.0.1, with every key,
# socket, config, state, spool, pid and log file under WORKDIR/run.XXXXXX,
# submits SOURCE_DIR/sweeps/smoke.toml through sweeps/slurm/submit.sh as a
# 4-task array plus the merge job, waits for them (bounded), and compares the
# merged results.csv with an unsharded local run's, time_* columns aside.
# On exit, also on failure, it cancels its jobs and stops every process it
# started, by pid. Needs third_party_notes/install-debian12.sh and root.
#
# Environment:
#   SLURM_TEST_TIMEOUT  seconds to wait for the jobs (default 420)
#   SLURM_TEST_SHARDS   array size (default 4)
#   SLURM_TEST_KEEP=1   keep WORKDIR/run.* also on success
#   SLURM_TEST_STANDIN=1  use a shell stand-in for jcsweep's --shard/merge
#                       (tests the Slurm plumbing only)
set -euo pipefail

if (($# != 3)); then
  echo "usage: $0 JCSWEEP SOURCE_DIR WORKDIR" >&2
  exit 2
fi
JCSWEEP=$(realpath "$1")
SRC=$(realpath "$2")
mkdir -p "$3"
WORKDIR=$(realpath "$3")
TIMEOUT=${SLURM_TEST_TIMEOUT:-420}
SHARDS=${SLURM_TEST_SHARDS:-4}
STANDIN=${SLURM_TEST_STANDIN:-0}
KEEP=${SLURM_TEST_KEEP:-0}
SPEC=$SRC/sweeps/smoke.toml

exec 3>&2 # fail's messages also reach the log from inside redirected polls
say() { echo "slurm_test: $*"; }
fail() { echo "slurm_test: FAIL: $*" >&3; exit 1; }
# Slurm/munge clients retry for minutes when a daemon is wedged: bound them.
S() { timeout 30 "$@"; }
daemons_alive() { kill -0 "$pid_ctld" 2> /dev/null && kill -0 "$pid_slurmd" 2> /dev/null; }

[ "$(id -u)" -eq 0 ] || fail "must run as root (slurmd/slurmctld/munged run as root here)"
for b in munged slurmctld slurmd sbatch squeue scontrol sinfo scancel; do
  command -v "$b" > /dev/null ||
    fail "$b not found: run third_party_notes/install-debian12.sh"
done
[ -x "$JCSWEEP" ] || fail "jcsweep binary not executable: $JCSWEEP"
[ -f "$SPEC" ] || fail "no spec $SPEC"

# Nothing from an outer Slurm (e.g. CI inside a Slurm job) may leak in.
while read -r v; do unset "$v"; done < <(compgen -e | grep '^SLURM_' || true)

rm -rf "$WORKDIR"/run.*
T=$(mktemp -d "$WORKDIR/run.XXXXXX")
chmod 700 "$T"
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log" "$T/out" "$T/local"
# Unix socket paths are limited to 107 bytes (slurmd puts its step sockets
# in the spool dir: spool/localhost_<job>.<step>).
if ((${#T} > 70)); then
  fail "WORKDIR path too long for unix sockets ($T); use a shorter build dir"
fi

# Every process started here (daemons, job steps, job scripts) carries this
# tag in its environment, so that leftovers can be found by pid on exit.
TAG="JCSWEEP_SLURM_TEST_TAG=$T"
pid_munged="" pid_ctld="" pid_slurmd="" jobids=()

stop_pid() { # PID NAME: TERM, bounded wait, then KILL
  local pid=$1 name=$2 i
  [ -n "$pid" ] || return 0
  kill -0 "$pid" 2> /dev/null || { wait "$pid" 2> /dev/null || true; return 0; }
  kill -TERM "$pid" 2> /dev/null || true
  for ((i = 0; i < 300; i++)); do
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2> /dev/null; then
    echo "slurm_test: $name ($pid) did not stop, killing it" >&2
    kill -KILL "$pid" 2> /dev/null || true
  fi
  wait "$pid" 2> /dev/null || true
}

tagged_pids() { # pids (other than the daemons) whose environment has $TAG
  local e pid
  for e in /proc/[0-9]*/environ; do
    pid=${e#/proc/}; pid=${pid%/environ}
    case " $pid_munged $pid_ctld $pid_slurmd $$ " in *" $pid "*) continue ;; esac
    if { tr '\0' '\n' < "$e"; } 2> /dev/null | grep -qxF "$TAG"; then echo "$pid"; fi
  done
}

cleanup() {
  local rc=$? i p
  trap - EXIT INT TERM
  set +e
  if ((${#jobids[@]})) && [ -n "$pid_ctld" ] && kill -0 "$pid_ctld" 2> /dev/null; then
    timeout 10 scancel "${jobids[@]}" 2> /dev/null
    for ((i = 0; i < 50; i++)); do
      [ -z "$(timeout 5 squeue -h -j "$(IFS=,; echo "${jobids[*]}")" 2> /dev/null)" ] && break
      sleep 0.2
    done
  fi
  local t0=$SECONDS
  stop_pid "$pid_slurmd" slurmd
  stop_pid "$pid_ctld" slurmctld
  # Leftovers: job steps or scripts that outlived scancel, slurmscriptd.
  for p in $(tagged_pids); do kill -TERM "$p" 2> /dev/null; done
  sleep 0.5
  for p in $(tagged_pids); do kill -KILL "$p" 2> /dev/null; done
  stop_pid "$pid_munged" munged
  echo "slurm_test: daemons stopped in $((SECONDS - t0))s"
  if ((rc != 0)); then
    for f in "$T"/log/* "$T"/out/logs/*; do
      [ -f "$f" ] || continue
      echo "----- $f (last 60 lines) -----" >&2
      tail -n 60 "$f" >&2
    done
    echo "slurm_test: FAILED (exit $rc); files kept in $T" >&2
  elif [ "$KEEP" != 1 ]; then
    rm -rf "$T"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

free_port() { # a TCP port nobody listens on, and not $1
  local p i
  for ((i = 0; i < 200; i++)); do
    p=$((20000 + RANDOM % 40000))
    [ "$p" != "${1:-}" ] || continue
    if [ -z "$(ss -Hltn "sport = :$p" 2> /dev/null)" ]; then echo "$p"; return 0; fi
  done
  fail "no free port found"
}

wait_for() { # SECONDS DESCRIPTION COMMAND...: poll until COMMAND succeeds
  local secs=$1 what=$2 i
  shift 2
  for ((i = 0; i < secs * 5; i++)); do
    "$@" > /dev/null 2>&1 && return 0
    sleep 0.2
  done
  fail "timed out after ${secs}s waiting for $what"
}

# ---------------------------------------------------------------- munge --
say "starting munged in $T/munge"
if command -v mungekey > /dev/null; then
  mungekey --create --keyfile="$T/munge/munge.key"
else
  dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
fi
chmod 600 "$T/munge/munge.key"
chmod 700 "$T/munge"
SOCK=$T/munge/sock
env "$TAG" munged --foreground --force \
  --key-file="$T/munge/munge.key" --socket="$SOCK" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/log/munged.log" \
  --seed-file="$T/munge/munged.seed" > "$T/log/munged.out" 2>&1 &
pid_munged=$!
wait_for 20 "munged socket $SOCK" test -S "$SOCK"
if command -v munge > /dev/null && command -v unmunge > /dev/null; then
  S munge -S "$SOCK" -n | S unmunge -S "$SOCK" > /dev/null || fail "munge round trip failed"
fi

# ---------------------------------------------------------------- slurm --
CPUS=$(nproc)
MEM_MB=$(awk '/^MemTotal:/ { m = int($2 / 1024 / 2); print (m > 100 ? m : 100) }' /proc/meminfo)
CTLD_PORT=$(free_port)
SLURMD_PORT=$(free_port "$CTLD_PORT")
export SLURM_CONF=$T/slurm.conf
cat > "$SLURM_CONF" << EOF
# Single-node test cluster written by tests/slurm/slurm_test.sh
ClusterName=jcsweeptest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
AuthInfo=socket=$SOCK
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
MailProg=/bin/true
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF

say "starting slurmctld (port $CTLD_PORT) and slurmd (port $SLURMD_PORT), $CPUS CPUs"
env "$TAG" slurmctld -D -c -f "$SLURM_CONF" > "$T/log/slurmctld.out" 2>&1 &
pid_ctld=$!
wait_for 30 "slurmctld to answer" S scontrol ping
env "$TAG" slurmd -D -N localhost -f "$SLURM_CONF" > "$T/log/slurmd.out" 2>&1 &
pid_slurmd=$!

node_idle() {
  daemons_alive || fail "a slurm daemon exited early"
  [ "$(S sinfo -h -n localhost -o %t)" = idle ]
}
wait_for 60 "the node to be idle in sinfo" node_idle
say "node idle: $(S sinfo -h -o '%P %D %t %c' | tr '\n' ' ')"

# ----------------------------------------------------------- stand-in --
if [ "$STANDIN" = 1 ]; then
  say "SLURM_TEST_STANDIN=1: using a shell stand-in for jcsweep"
  JCSWEEP=$T/jcsweep-standin
  cat > "$JCSWEEP" << 'EOF'
#!/usr/bin/env bash
# sweep SPEC --out D [--shard K/N] [--threads T] | merge D... --out D
set -euo pipefail
cmd=$1; shift
case $cmd in
  sweep)
    out="" shard=0/1
    while (($#)); do
      case $1 in --out) out=$2; shift ;; --shard) shard=$2; shift ;; esac
      shift
    done
    mkdir -p "$out"
    printf 'shard,time_s\n%s,%s\n' "$shard" "$RANDOM" > "$out/results.csv" ;;
  merge)
    dirs=()
    while (($#)); do
      case $1 in --out) out=$2; shift ;; *) dirs+=("$1") ;; esac
      shift
    done
    mkdir -p "$out"
    { echo shard,time_s; for d in "${dirs[@]}"; do tail -n +2 "$d/results.csv"; done; } \
      > "$out/results.csv" ;;
esac
EOF
  chmod +x "$JCSWEEP"
else
  "$JCSWEEP" sweep --help 2>&1 | grep -q -- '--shard' ||
    fail "$JCSWEEP sweep has no --shard option"
  "$JCSWEEP" merge --help > /dev/null 2>&1 ||
    fail "$JCSWEEP has no merge subcommand"
fi

# -------------------------------------------------------------- submit --
cd "$T"
say "submitting $SPEC as $SHARDS shards + merge"
ids=$(env "$TAG" timeout 120 bash "$SRC/sweeps/slurm/submit.sh" "$SPEC" "$SHARDS" "$T/out" "$JCSWEEP") ||
  fail "submit.sh failed"
read -r -d '' array_id merge_id <<< "$ids" || true
[[ "$array_id" =~ ^[0-9]+$ && "$merge_id" =~ ^[0-9]+$ ]] ||
  fail "submit.sh printed '$ids', not two job ids"
jobids=("$array_id" "$merge_id")
say "array job $array_id, merge job $merge_id"

# The reference: an unsharded local run, while Slurm works.
if [ "$STANDIN" != 1 ]; then
  say "local unsharded run"
  timeout 300 "$JCSWEEP" sweep "$SPEC" --out "$T/local" > "$T/log/local-run.log" 2>&1 ||
    { cat "$T/log/local-run.log" >&2; fail "local jcsweep sweep failed"; }
fi

# --------------------------------------------------------------- wait --
start=$SECONDS
while [ -n "$(S squeue -h -j "$array_id,$merge_id" -o %i 2> /dev/null)" ]; do
  ((SECONDS - start < TIMEOUT)) || {
    S squeue -j "$array_id,$merge_id" >&2 || true
    fail "jobs not finished after ${TIMEOUT}s"
  }
  daemons_alive || fail "a slurm daemon died"
  sleep 1
done
say "jobs left the queue after $((SECONDS - start))s"

# scontrol show job takes one id; ask for each array task and the merge.
states=""
for id in "$array_id" "$merge_id"; do
  states+=$(S scontrol show job -o "$id" | sed -E 's/.*JobId=([0-9]+) .*ArrayTaskId=([0-9]+).*JobState=([A-Z_]+).*/\1_\2 \3/; t; s/.*JobId=([0-9]+) .*JobState=([A-Z_]+).*/\1 \2/')$'\n'
done
echo "$states" | sed '/^$/d; s/^/slurm_test:   /'
ncompleted=$(echo "$states" | grep -c ' COMPLETED$' || true)
((ncompleted == SHARDS + 1)) ||
  fail "expected $SHARDS array tasks and the merge COMPLETED, got: $(echo "$states" | tr '\n' ';')"

# ------------------------------------------------------------ compare --
merged=$T/out/merged/results.csv
[ -f "$merged" ] || fail "no $merged"
for s in $(seq 0 $((SHARDS - 1))); do
  [ -f "$T/out/shard-$s/results.csv" ] || fail "no results.csv in shard-$s"
done

strip_time() { # CSV -> the CSV without time_* columns, rows sorted (header first)
  awk -F, -v OFS=, '
    NR == 1 { n = 0; for (i = 1; i <= NF; i++) if ($i !~ /^"?time_/) keep[++n] = i }
    { line = ""; for (j = 1; j <= n; j++) line = line (j > 1 ? OFS : "") $(keep[j]); print line }
  ' "$1" | { IFS= read -r header; echo "$header"; LC_ALL=C sort; }
}

if [ "$STANDIN" = 1 ]; then
  strip_time "$merged" > "$T/merged.cmp"
  printf 'shard\n' > "$T/local.cmp"
  for s in $(seq 0 $((SHARDS - 1))); do echo "$s/$SHARDS"; done | LC_ALL=C sort >> "$T/local.cmp"
else
  [ -f "$T/local/results.csv" ] || fail "no local results.csv"
  grep -q ',' "$T/local/results.csv" && grep -q '"' "$T/local/results.csv" &&
    say "note: results.csv has quoted fields; comparing with a plain comma split"
  strip_time "$merged" > "$T/merged.cmp"
  strip_time "$T/local/results.csv" > "$T/local.cmp"
  for f in summary.csv provenance.json; do
    [ -e "$T/out/merged/$f" ] || fail "merged output lacks $f"
  done
fi
if ! diff -u "$T/local.cmp" "$T/merged.cmp" > "$T/results.diff"; then
  head -n 40 "$T/results.diff" >&2
  fail "merged results.csv differs from the unsharded run (time_* columns aside)"
fi
rows=$(($(wc -l < "$T/merged.cmp") - 1))
say "PASS: merged results.csv of $SHARDS Slurm array tasks matches the unsharded run ($rows rows, $((SECONDS))s)"
