#!/usr/bin/env bash
# Bounded memory: builds the store of a SIDE x SIDE 8-bit gray TIFF (default
# 32768, 1 GiB), then reconstructs it to a TIFF and verifies it against the
# input, and reports each one's peak RSS (/usr/bin/time -v) and time.
# Target: peak RSS <= 1.5 GiB at 32768 for all three. Needs ~5 GiB of disk
# in $WORK. lw=PATH picks another lenswave binary (e.g. main's, to compare).
#   usage: bench/big_image_rss.sh [SIDE] [WORK folder]   (ext=exr for the OpenEXR store)
set -euo pipefail
cd "$(dirname "$0")/.."
side=${1:-32768}
work=${2:-/tmp/lenswave_big}
mkdir -p "$work"
lw=${lw:-build/cli/lenswave}
[ -f "$work/big_$side.tif" ] || build/bench/make_big_image "$work/big_$side.tif" "$side"
ls -l "$work/big_$side.tif"
/usr/bin/time -v $lw build "$work/big_$side.tif" -o "$work/big_$side.${ext:-lws}" --stats --quiet 2>"$work/time.txt" || { cat "$work/time.txt"; exit 1; }
grep -E "MPix/s" "$work/time.txt"
rss_kb=$(grep "Maximum resident set size" "$work/time.txt" | awk '{print $NF}')
wall=$(grep "Elapsed (wall clock)" "$work/time.txt" | awk '{print $NF}')
echo "peak RSS: $((rss_kb / 1024)) MiB (target <= 1536 MiB), wall $wall, store $(du -h "$work/big_$side.${ext:-lws}" | cut -f1)"
for step in reconstruct verify; do
  if [ $step = reconstruct ]; then args=(reconstruct "$work/big_$side.${ext:-lws}" -o "$work/back_$side.tif" --quiet)
  else args=(verify "$work/big_$side.tif" "$work/big_$side.${ext:-lws}"); fi
  /usr/bin/time -v $lw "${args[@]}" >"$work/$step.txt" 2>&1 || { tail -3 "$work/$step.txt"; continue; }
  rss_kb=$(grep "Maximum resident set size" "$work/$step.txt" | awk '{print $NF}')
  wall=$(grep "Elapsed (wall clock)" "$work/$step.txt" | awk '{print $NF}')
  echo "$step: peak RSS $((rss_kb / 1024)) MiB (target <= 1536 MiB), wall $wall"
done
