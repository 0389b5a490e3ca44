#!/usr/bin/env bash
# Peak RSS and wall time of `reconstruct` (to .tif) and `verify` of
# standard-layout, nonstandard-layout and --fit resample stores, this
# build's band paths beside main's whole-slice ones (old=PATH, capped at
# $old_limit_gib GiB of address space, 8 by default), interleaved.
# Those builds hold the image (they do not stream): at WIDTH x HEIGHT with
# HEIGHT below WIDTH they fit a shared machine, and the band paths' memory
# depends on the width, the levels and the channels, not the height (a
# band is full-width rows): LEVELS (default 11, the default depth at
# 32768x32768 8-bit) keeps the depth of the square image.
#   usage: bench/layout_bands_rss.sh [WIDTH] [HEIGHT] [WORK folder]
#   variants="standard nonstandard resample" picks the builds.
set -euo pipefail
cd "$(dirname "$0")/.."
width=${1:-32768}
height=${2:-4096}
work=${3:-/tmp/lenswave_layout_bands}
levels=${LEVELS:-11}
lw=${lw:-build/cli/lenswave}
old=${old:-}
variants=${variants:-standard nonstandard resample}
mkdir -p "$work"
image="$work/in_${width}x${height}.tif"
[ -f "$image" ] || build/bench/make_big_image "$image" "$width" "$height" 1
uptime
measure() {
  local name=$1 bin=$2 limit=$3
  shift 3
  local out="$work/$name.txt"
  if (ulimit -v "$limit"; /usr/bin/time -v "$bin" "$@") >"$out" 2>&1; then :; fi
  if grep -q "Maximum resident" "$out" && ! grep -q "^lenswave: .*\(memory\|bad_alloc\)" "$out"; then
    rss_kb=$(grep "Maximum resident set size" "$out" | awk '{print $NF}')
    wall=$(grep "Elapsed (wall clock)" "$out" | awk '{print $NF}')
    printf '%-32s peak RSS %6d MiB, wall %s %s\n' "$name:" $((rss_kb / 1024)) "$wall" "$(grep -m1 '^slice' "$out" | cut -c1-40 || true)"
  else
    printf '%-32s failed: %s\n' "$name:" "$(grep -m1 lenswave "$out" || tail -1 "$out")"
  fi
}
for v in $variants; do
  case $v in
    standard) opts=(--layout standard --levels "$levels") ;;
    nonstandard) opts=(--layout nonstandard --levels "$levels") ;;
    resample) opts=(--fit resample --levels "$levels") ;;
    *) echo "unknown variant $v"; exit 2 ;;
  esac
  store="$work/$v.exr"
  [ -f "$store" ] || $lw build "$image" "${opts[@]}" -o "$store" --compression none --quiet
  $lw info "$store" | grep transform
  for step in reconstruct verify; do
    case $step in
      reconstruct) args=(reconstruct "$store" -o "$work/back.tif" --quiet) ;;
      verify) args=(verify "$image" "$store") ;;
    esac
    [ -z "$old" ] || measure "$v $step (main)" "$old" $(( ${old_limit_gib:-8} << 20 )) "${args[@]}"
    measure "$v $step" "$lw" unlimited "${args[@]}"
    rm -f "$work/back.tif"
  done
done
