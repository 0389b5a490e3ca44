#!/usr/bin/env bash
# A store format change side by side: each build writes its own .lws of the
# 4096x2048 photograph mosaic (the one bench/before_after.sh uses), then
# `bench store` reads it, rounds interleaved so that machine load hits both
# alike; the new build also reads the old build's store (the old format's
# read path). Prints every run's JSON and the median roi_ms of each line.
#   usage: bench/store_format.sh OLD_BUILD_DIR [NEW_BUILD_DIR (default build)] [ROUNDS (default 5)]
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1 new=${2:-build} rounds=${3:-5}
work=${WORK:-/tmp/lenswave_store_format}
mkdir -p "$work"
img=$work/astronaut_4096x2048.png
[ -f "$img" ] || oiiotool $(for i in $(seq 32); do echo samples/astronaut.png; done) --mosaic 8x4 -o "$img"
"$old/cli/lenswave" build "$img" -o "$work/old.lws" --quiet
"$new/cli/lenswave" build "$img" -o "$work/new.lws" --quiet
ls -l "$work/old.lws" "$work/new.lws"
runs=("$old/cli/lenswave old.lws" "$new/cli/lenswave old.lws" "$new/cli/lenswave new.lws")
for r in $(seq "$rounds"); do
  for i in "${!runs[@]}"; do
    read -r bin store <<<"${runs[$i]}"
    "$bin" bench store "$work/$store" --context-level 4 --levels 4 --windows 40 | tee -a "$work/run_$i.json"
  done
done
for i in "${!runs[@]}"; do
  printf '%-60s median roi_ms %s, roi_from_context_ms %s, context_ms %s\n' "${runs[$i]}" \
    "$(grep -o '"roi_ms": [0-9.]*' "$work/run_$i.json" | awk '{print $2}' | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')" \
    "$(grep -o '"roi_from_context_ms": [0-9.]*' "$work/run_$i.json" | awk '{print $2}' | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')" \
    "$(grep -o '"context_ms": [0-9.]*' "$work/run_$i.json" | awk '{print $2}' | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')"
done
rm -f "$work"/run_*.json
