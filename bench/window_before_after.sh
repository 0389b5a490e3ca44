#!/usr/bin/env bash
# Issue 21's 512x512 window from disk (`lenswave bench store`: 32x32 at
# level 4, 4 levels up, empty tile cache, median of WINDOWS random windows)
# for two builds, interleaved round by round, on 1 thread
# (LENSWAVE_THREADS=1: the work) and on all cores (the wall time); per
# round the ratio new / old, and the median of those ratios over ROUNDS, so
# that a shared machine's load cancels as far as it can.
#   usage: bench/window_before_after.sh STORE OLD_BUILD [NEW_BUILD (default build)]
set -euo pipefail
cd "$(dirname "$0")/.."
store=$1 old=$2 new=${3:-build}
rounds=${ROUNDS:-7} windows=${WINDOWS:-30}
ms() {  # roi_ms of one run: build, threads
  LENSWAVE_THREADS=$2 "$1/cli/lenswave" bench store "$store" --context-level 4 --levels 4 --size 32 --windows "$windows" |
    sed 's/.*"roi_ms": \([0-9.]*\).*/\1/'
}
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
threads_all=$(nproc)
for t in 1 "$threads_all"; do
  o=() n=() r=()
  for ((i = 0; i < rounds; i++)); do
    a=$(ms "$old" "$t") b=$(ms "$new" "$t")
    o+=("$a") n+=("$b") r+=("$(awk -v a="$a" -v b="$b" 'BEGIN {printf "%.3f", b / a}')")
  done
  printf '%d thread(s): old %s ms, new %s ms (medians), new/old per round: %s; median %s\n' "$t" \
    "$(printf '%s\n' "${o[@]}" | median)" "$(printf '%s\n' "${n[@]}" | median)" "${r[*]}" \
    "$(printf '%s\n' "${r[@]}" | median)"
done
echo "load $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
