#!/usr/bin/env bash
# CPU time of a planned build's tasks against the one-machine build, and
# the merge's throughput, on a random 8-bit image (default 8192x8192); the
# peak RSS of the build, the largest task's and the merge's; whether the
# merged store is byte-identical to the build's. EXT=exr: an OpenEXR store.
# Usage: bench/distributed_build.sh [SIZE] [TASKS]   (run from the repository root)
set -euo pipefail
N=${1:-8192}
T=${2:-64}
L=${LENSWAVE:-build/cli/lenswave}
EXT=${EXT:-lws}
D=$(mktemp -d "${TMPDIR:-/tmp}/lenswave_distributed_XXXXXX")   # TMPDIR=/dev/shm: the merge without the disk
trap 'rm -rf "$D"' EXIT
/usr/bin/python3 - "$D/in.raw" "$N" <<'PY'
import sys, random
n = int(sys.argv[2]); r = random.Random(1)
row = bytes(r.randrange(256) for _ in range(n))
with open(sys.argv[1], "wb") as f:
    for y in range(n):  # smooth-ish content, not constant: each row shifted
        f.write(row[y % n:] + row[:y % n])
PY
RAW="--raw ${N}x${N}x1:uint8"
cpu() { awk '/User time/ {u=$4} /System time/ {s=$4} END {print u+s}' "$1"; }
rss() { awk '/Maximum resident set size/ {print int($NF / 1024)}' "$1"; }
/usr/bin/time -v "$L" build "$D/in.raw" $RAW -o "$D/one.$EXT" -q 2>"$D/one.time"
ONE=$(cpu "$D/one.time")
"$L" plan "$D/in.raw" $RAW -o "$D/out.$EXT" --tasks "$T" 2>&1
COUNT=$(/usr/bin/python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['tasks']))" "$D/out.$EXT.plan.json")
TASKS=0
TASK_RSS=0
for i in $(seq 0 $((COUNT - 1))); do
  /usr/bin/time -v "$L" build-task "$D/out.$EXT.plan.json" "$i" 2>"$D/task.time"
  TASKS=$(echo "$TASKS $(cpu "$D/task.time")" | awk '{print $1 + $2}')
  TASK_RSS=$(echo "$TASK_RSS $(rss "$D/task.time")" | awk '{print ($2 > $1 ? $2 : $1)}')
done
sync
S=$(date +%s.%N)
/usr/bin/time -v "$L" merge "$D/out.$EXT.plan.json" 2>"$D/merge.time"
E=$(date +%s.%N)
BYTES=$(stat -c %s "$D/out.$EXT")
echo "one-machine build CPU: $ONE s; $COUNT tasks CPU total: $TASKS s; ratio $(echo "$TASKS $ONE" | awk '{printf "%.3f", $1/$2}')"
echo "merge: $BYTES bytes in $(echo "$S $E" | awk '{printf "%.3f", $2-$1}') s wall, CPU $(cpu "$D/merge.time") s: $(echo "$S $E $BYTES" | awk '{printf "%.2f", $3/($2-$1)/1e9}') GB/s"
echo "peak RSS: build $(rss "$D/one.time") MiB, largest task $TASK_RSS MiB, merge $(rss "$D/merge.time") MiB"
if cmp -s "$D/one.$EXT" "$D/out.$EXT"; then echo "merged store byte-identical to build's: yes"; else echo "merged store byte-identical to build's: NO"; fi
