#!/usr/bin/env bash
# Bounded memory: builds the store of a SIDE x SIDE 8-bit gray TIFF (default
# 32768, 1 GiB), then runs every bounded command on it and reports each
# one's peak RSS and wall time (/usr/bin/time -v): reconstruct to a TIFF,
# verify against the input, compress --keep 0.1, compress --l2-error 5
# (step compress_l2), roi --keep 0.1 of a
# (SIDE/2)^2 window (two levels up from level 2), contours at level 0.
# height=H channels=3 make it SIDE x H RGB (65536x32768 RGB: ~25 GiB of disk).
# Target: peak RSS <= 1.5 GiB at 32768 for each. Needs ~8 GiB of disk in
# $WORK. lw=PATH picks another lenswave binary; old=PATH also runs that one
# (e.g. main's) before each step, on the same store, for a side-by-side
# table (old runs are capped at $old_limit_gib GiB of address space, 12 by
# default, so that a whole-image path fails fast instead of swapping the
# machine). steps="reconstruct verify" runs only those.
#   usage: bench/big_image_rss.sh [SIDE] [WORK folder]   (ext=exr for the OpenEXR store)
set -euo pipefail
cd "$(dirname "$0")/.."
side=${1:-32768}
work=${2:-/tmp/lenswave_big}
mkdir -p "$work"
lw=${lw:-build/cli/lenswave}
old=${old:-}
steps=${steps:-reconstruct verify compress compress_l2 roi contours}
height=${height:-$side}
channels=${channels:-1}
name=big_$side
[ "$height" = "$side" ] && [ "$channels" = 1 ] || name=big_${side}x${height}x$channels
store="$work/$name.${ext:-lws}"
[ -f "$work/$name.tif" ] || build/bench/make_big_image "$work/$name.tif" "$side" "$height" "$channels"
ls -l "$work/$name.tif"
if [ ! -f "$store" ]; then
  /usr/bin/time -v $lw build "$work/$name.tif" -o "$store" --stats --quiet 2>"$work/time.txt" || { cat "$work/time.txt"; exit 1; }
  grep -E "MPix/s" "$work/time.txt" || true
  rss_kb=$(grep "Maximum resident set size" "$work/time.txt" | awk '{print $NF}')
  wall=$(grep "Elapsed (wall clock)" "$work/time.txt" | awk '{print $NF}')
  echo "build: peak RSS $((rss_kb / 1024)) MiB (target <= 1536 MiB), wall $wall, store $(du -h "$store" | cut -f1)"
fi
# One command under /usr/bin/time: "name: peak RSS ... wall ..." or its error.
measure() {
  local name=$1 bin=$2 limit=$3
  shift 3
  local out="$work/$name.txt"
  if (ulimit -v "$limit"; /usr/bin/time -v "$bin" "$@") >"$out" 2>&1; then
    rss_kb=$(grep "Maximum resident set size" "$out" | awk '{print $NF}')
    wall=$(grep "Elapsed (wall clock)" "$out" | awk '{print $NF}')
    printf '%-22s peak RSS %6d MiB (target <= 1536 MiB), wall %s\n' "$name:" $((rss_kb / 1024)) "$wall"
  else
    printf '%-22s failed: %s\n' "$name:" "$(grep -m1 lenswave "$out" || tail -1 "$out")"
  fi
}
half=$(( (side < height ? side : height) / 8 ))  # level-2 samples of a (SIDE/2)^2 level-0 window
for step in $steps; do
  case $step in
    reconstruct) args=(reconstruct "$store" -o "$work/back_$name.tif" --quiet) ;;
    verify) args=(verify "$work/$name.tif" "$store") ;;
    compress) args=(compress "$store" --keep 0.1 -o "$work/lossy_$name.${ext:-lws}") ;;
    compress_l2) args=(compress "$store" --l2-error 5 -o "$work/lossy_l2_$name.${ext:-lws}") ;;
    roi) args=(roi "$store" --context-level 2 --at 0,0 --size "$half" --levels 2 --keep 0.1 -o "$work/window_$name.exr") ;;
    contours) args=(contours "$store" --iso 128 -o "$work/contours_$name.json") ;;
    *) echo "unknown step $step"; exit 2 ;;
  esac
  [ -z "$old" ] || measure "$step (old)" "$old" $(( ${old_limit_gib:-12} << 20 )) "${args[@]}"
  measure "$step" "$lw" unlimited "${args[@]}"
  rm -f "$work/back_$name.tif" "$work/window_$name.exr"
done
