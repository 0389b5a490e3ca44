#!/usr/bin/env bash
# Bounded memory: builds the store of a SIDE x SIDE 8-bit gray TIFF (default
# 32768, 1 GiB) and reports peak RSS (/usr/bin/time -v) and throughput.
# Target: peak RSS <= 1.5 GiB at 32768. Needs ~5 GiB of disk in $WORK.
#   usage: bench/big_image_rss.sh [SIDE] [WORK folder]   (ext=exr for the OpenEXR store)
set -euo pipefail
cd "$(dirname "$0")/.."
side=${1:-32768}
work=${2:-/tmp/lenswave_big}
mkdir -p "$work"
lw=build/cli/lenswave
[ -f "$work/big_$side.tif" ] || build/bench/make_big_image "$work/big_$side.tif" "$side"
ls -l "$work/big_$side.tif"
/usr/bin/time -v $lw build "$work/big_$side.tif" -o "$work/big_$side.${ext:-lws}" --stats --quiet 2>"$work/time.txt" || { cat "$work/time.txt"; exit 1; }
grep -E "MPix/s" "$work/time.txt"
rss_kb=$(grep "Maximum resident set size" "$work/time.txt" | awk '{print $NF}')
wall=$(grep "Elapsed (wall clock)" "$work/time.txt" | awk '{print $NF}')
echo "peak RSS: $((rss_kb / 1024)) MiB (target <= 1536 MiB), wall $wall, store $(du -h "$work/big_$side.${ext:-lws}" | cut -f1)"
