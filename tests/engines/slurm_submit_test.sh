#!/usr/bin/env bash
# tools/slurm/submit.sh on a real single-node Slurm (Debian's slurm-wlm and
# munge), started here in a temporary folder: munged on its own socket and
# key, slurmctld and slurmd on free ports (ProctrackType=proctrack/linuxproc,
# TaskPlugin=task/none, no slurmdbd), stopped on exit.
#
# Asserts: every stage is one array chained to the previous one with afterok
# and the merge comes last; every job completes; the store equals the input
# pixel for pixel (lenswave verify) and has the one-machine build's header
# (info --json); a failing task leaves the later stages and the merge
# cancelled and no store; the store is byte-identical to the one-machine
# build.
#
# Usage: slurm_submit_test.sh LENSWAVE_BIN
set -euo pipefail
real_cli=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
submit="$repo/tools/slurm/submit.sh"

# Debian's python3 (the one the project uses) before any other on PATH.
export PATH="/usr/bin:$PATH"
fail() { echo "FAIL: $*" >&2; exit 1; }
for p in munged slurmctld slurmd sbatch squeue sinfo scontrol scancel python3 setpriv; do
  command -v "$p" >/dev/null || fail "$p not found: install slurm-wlm and munge (tools/install_deps.sh)"
done
[ "$(id -u)" = 0 ] || fail "needs root (slurmd starts the jobs; SlurmUser=root)"

tmp=$(mktemp -d /tmp/lenswave-slurm-test.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  local rc=$?
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then
    scancel --quiet --user=root --partition=debug 2>/dev/null || true
  fi
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  if [ $rc -ne 0 ]; then
    for f in "$tmp"/log/*.log "$tmp"/work/*.slurm/*.out; do
      [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }
    done >&2
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP PIPE  # so that cleanup runs on these too
# Starts a daemon in the background, logging to LOG. It dies with this
# script even when the script is killed outright (a ctest timeout): setpriv
# --pdeathsig (util-linux), forked by this shell itself (a function run with
# & would be a subshell, and the signal would follow that one).
start_daemon() {  # LOG COMMAND...
  local log=$1; shift
  setpriv --pdeathsig KILL -- "$@" > "$log" 2>&1 &
  pids+=($!)
}

# --- munged: its own key and socket, so nothing on the machine is touched.
mkdir -m 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
start_daemon "$tmp/munge/out" munged --foreground --force --socket="$tmp/munge/socket" \
  --key-file="$tmp/munge/munge.key" --log-file="$tmp/munge/log" --pid-file="$tmp/munge/pid" --seed-file="$tmp/munge/seed"
for _ in $(seq 50); do [ -S "$tmp/munge/socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge/socket" ] || fail "munged did not start: $(cat "$tmp/munge/log" 2>/dev/null)"

# --- slurm.conf: one node, this host, 2 CPUs; free ports for both daemons.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/work"
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=lenswavetest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=500 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
start_daemon "$tmp/log/slurmctld.out" slurmctld -D -i
start_daemon "$tmp/log/slurmd.out" slurmd -D
for _ in $(seq 150); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break
  sleep 0.2
done
[ "$(sinfo -h -o %T 2>/dev/null)" = idle ] || fail "the node did not come up idle: $(sinfo 2>&1 | tail -n 1)"

# --- the jobs' lenswave: this build's.
"$real_cli" --help | grep -E "^  plan " >/dev/null || fail "$real_cli has no 'plan' command"  # not -q: SIGPIPE under pipefail
export LENSWAVE="$real_cli"

# Two 512x512 8-bit slices, smooth with a little texture: with --tasks 4,
# `lenswave plan` cuts each slice into bands, in two stages.
cd "$tmp/work"
python3 -c '
import math
W, H, D = 512, 512, 2
b = bytearray(int(127 + 100 * math.sin(x / 7 + z) * math.cos(y / 11)) + (x * y * (z + 1)) % 7
              for z in range(D) for y in range(H) for x in range(W))
open("volume.raw", "wb").write(b)'
raw=512x512x2:uint8
"$real_cli" build volume.raw --raw $raw --threads 1 --quiet -o reference.lws
# --min-task-samples 0: a small volume still splits into bands and stages.
opts=(--raw $raw --threads 1 --min-task-samples 0)

# Waits until none of the given jobs is queued or running (60 s at most).
wait_jobs() {
  for _ in $(seq 300); do
    [ -z "$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  squeue >&2
  fail "jobs $* still queued after 60 s"
}
# The states of a job (one line per array element).
job_states() { scontrol show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' '; }
job_dependency() { scontrol show job "$1" | sed -n 's/.*Dependency=\([^ ]*\).*/\1/p' | head -n 1; }

# --- usage: no -o is one line and a non-zero exit.
if out=$("$submit" volume.raw --tasks 2 2>&1); then fail "submit.sh without -o succeeded"; fi
[ "$(echo "$out" | wc -l)" = 1 ] || fail "submit.sh without -o: not one line: $out"

# --- sbatch refusing the jobs (no such partition): non-zero exit, nothing left queued.
if LENSWAVE_SBATCH_ARGS=--partition=nosuch "$submit" volume.raw "${opts[@]}" -o "$tmp/work/refused.lws" --tasks 2 \
     > refused.txt 2>&1; then
  fail "submit.sh succeeded although sbatch refused the jobs: $(cat refused.txt)"
fi
grep -q "^submit.sh: sbatch failed" refused.txt || fail "submit.sh: no message for sbatch's refusal: $(cat refused.txt)"
[ -z "$(squeue -h)" ] || fail "jobs left queued after a refused submission: $(squeue)"

# --- a build in 4 tasks a stage: one array per stage, afterok between them, merge last.
jobs=$("$submit" volume.raw "${opts[@]}" -o "$tmp/work/store.lws" --tasks 4)
echo "$jobs"
mapfile -t names < <(echo "$jobs" | cut -d' ' -f1)
mapfile -t ids < <(echo "$jobs" | cut -d' ' -f2)
n=${#ids[@]}
[ "$n" -ge 3 ] || fail "expected two stages or more and the merge, got: $jobs"
[ "${names[n-1]}" = merge ] || fail "the merge is not the last job: $jobs"
for ((k = 1; k < n; k++)); do
  dep=$(job_dependency "${ids[k]}")
  # Pending: "afterok:ID_*(unfulfilled)"; started: gone ("(null)"), checked by its own start below.
  if [ "$dep" != "(null)" ]; then
    case "$dep" in
      afterok:"${ids[k-1]}"_\**|afterok:"${ids[k-1]}"\(*) ;;
      *) fail "job ${names[k]} (${ids[k]}) depends on '$dep', not afterok on ${ids[k-1]}" ;;
    esac
  fi
done
wait_jobs "${ids[@]}"
for ((k = 0; k < n; k++)); do
  [ "$(job_states "${ids[k]}")" = "COMPLETED " ] || fail "job ${names[k]} (${ids[k]}): $(job_states "${ids[k]}")"
done
# Each stage started after the previous one ended (seconds: ties allowed).
for ((k = 1; k < n; k++)); do
  ended=$(scontrol show job "${ids[k-1]}" | sed -n 's/.*EndTime=\([^ ]*\).*/\1/p' | sort | tail -n 1)
  started=$(scontrol show job "${ids[k]}" | sed -n 's/.*StartTime=\([^ ]*\).*/\1/p' | sort | head -n 1)
  [[ ! "$started" < "$ended" ]] || fail "${names[k]} started $started, before ${names[k-1]} ended $ended"
done

[ -f store.lws ] || fail "no store after the merge"
"$real_cli" verify volume.raw --raw $raw store.lws > verify.txt ||
  fail "verify: $(cat verify.txt)"
[ "$(grep -c 'max abs error 0 ' verify.txt)" = 2 ] || fail "not exact: $(cat verify.txt)"
info() { "$real_cli" info --json "$1" | python3 -c 'import json, sys; d = json.load(sys.stdin); d.pop("file"); print(json.dumps(d, sort_keys=True))'; }
[ "$(info store.lws)" = "$(info reference.lws)" ] || fail "header differs from the one-machine build: $(info store.lws)"
[ "$(sha256sum < store.lws)" = "$(sha256sum < reference.lws)" ] ||
  fail "store.lws differs from the one-machine build (SHA-256)"

# --- a task that fails: the stages after it and the merge are cancelled, no store.
cat > failing_cli.sh <<EOF
#!/usr/bin/env bash
[ "\$1" = build-task ] && [ "\$3" = 1 ] && { echo "lenswave: build-task: injected failure" >&2; exit 1; }
exec "$LENSWAVE" "\$@"
EOF
chmod +x failing_cli.sh
jobs=$(LENSWAVE="$tmp/work/failing_cli.sh" "$submit" volume.raw "${opts[@]}" -o "$tmp/work/failed.lws" --tasks 4)
mapfile -t ids < <(echo "$jobs" | cut -d' ' -f2)
n=${#ids[@]}
[ "$n" -ge 3 ] || fail "expected two stages or more and the merge, got: $jobs"
wait_jobs "${ids[@]}"
case "$(job_states "${ids[0]}")" in *FAILED*) ;; *) fail "the first stage did not fail: $(job_states "${ids[0]}")" ;; esac
for ((k = 1; k < n; k++)); do
  [ "$(job_states "${ids[k]}")" = "CANCELLED " ] || fail "job ${ids[k]} after the failure: $(job_states "${ids[k]}")"
done
[ ! -e failed.lws ] || fail "a store was written although a task failed"
grep -q "injected failure" "$tmp/work/failed.lws.slurm/"*_1.out || fail "the failed task's log lacks its message"
echo "PASS"
