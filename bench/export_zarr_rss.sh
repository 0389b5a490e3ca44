#!/usr/bin/env bash
# Bounded memory of `lenswave export STORE -o out.zarr` (OME-Zarr): builds the
# store of a SIDE x SIDE 8-bit gray TIFF (bench/make_big_image), exports it,
# and reports peak RSS (/usr/bin/time -v) and wall time beside those of
# `lenswave reconstruct` of level 0 (which holds the whole image) on the same
# store, and the export's size. Run it for two sides: the export's peak
# should grow with the width (a 256-row band) and the tile cache, not the area.
#   usage: bench/export_zarr_rss.sh [SIDE (default 16384)] [WORK folder]
set -euo pipefail
cd "$(dirname "$0")/.."
side=${1:-16384}
work=${2:-/tmp/lenswave_export_zarr}
mkdir -p "$work"
lw=build/cli/lenswave
[ -f "$work/big_$side.tif" ] || build/bench/make_big_image "$work/big_$side.tif" "$side"
[ -f "$work/big_$side.lws" ] || $lw build "$work/big_$side.tif" -o "$work/big_$side.lws" --quiet
peak() {  # runs "$@", prints "peak_MiB wall"
  /usr/bin/time -v "$@" 2>"$work/time.txt" >/dev/null || { cat "$work/time.txt"; exit 1; }
  echo "$(($(grep "Maximum resident set size" "$work/time.txt" | awk '{print $NF}') / 1024)) $(grep "Elapsed (wall clock)" "$work/time.txt" | awk '{print $NF}')"
}
rm -rf "$work/big_$side.zarr"
read -r e_rss e_wall < <(peak $lw export "$work/big_$side.lws" -o "$work/big_$side.zarr" -q)
read -r r_rss r_wall < <(peak $lw reconstruct "$work/big_$side.lws" -o "$work/back_$side.tif")
echo "side $side: export .zarr peak RSS $e_rss MiB, wall $e_wall, $(du -sh "$work/big_$side.zarr" | cut -f1);" \
     "reconstruct level 0 peak RSS $r_rss MiB, wall $r_wall; ratio export/reconstruct RSS" \
     "$(awk -v a="$e_rss" -v b="$r_rss" 'BEGIN {printf "%.2f", a / b}')"
