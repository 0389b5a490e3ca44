#!/usr/bin/env bash
# Reads from the same stores by two binaries, interleaved rounds, medians:
# for a change that must not slow decoding (issue 21: the depthwise reader
# beside the per-slice one). Each STORE:D:R is timed with `bench store
# --context-level D --levels R --size 32` (context_ms: the level-D image
# from cold, D = 0 the whole slice; roi_ms: a window R levels up from cold).
#   usage: bench/store_read_before_after.sh OLD_LENSWAVE NEW_LENSWAVE STORE:D:R... [ROUNDS=7 in env]
set -euo pipefail
old=$1 new=$2; shift 2
rounds=${ROUNDS:-7}
med() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
field() { sed "s/.*\"$1\": \([0-9.]*\).*/\1/"; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.3f", b / a}'; }
uptime
for st in "$@"; do
  IFS=: read -r s d r <<<"$st"
  ca=(); cb=(); ra=(); rb=()
  for ((i = 0; i < rounds; i++)); do
    ja=$($old bench store "$s" --context-level "$d" --levels "$r" --size 32 --windows 20)
    jb=$($new bench store "$s" --context-level "$d" --levels "$r" --size 32 --windows 20)
    ca+=("$(echo "$ja" | field context_ms)"); cb+=("$(echo "$jb" | field context_ms)")
    ra+=("$(echo "$ja" | field roi_ms)"); rb+=("$(echo "$jb" | field roi_ms)")
  done
  a1=$(printf "%s\n" "${ca[@]}" | med); b1=$(printf "%s\n" "${cb[@]}" | med)
  a2=$(printf "%s\n" "${ra[@]}" | med); b2=$(printf "%s\n" "${rb[@]}" | med)
  echo "$s: level-$d context old $a1 ms, new $b1 ms ($(ratio "$a1" "$b1")x); window old $a2 ms, new $b2 ms ($(ratio "$a2" "$b2")x)"
done
uptime
