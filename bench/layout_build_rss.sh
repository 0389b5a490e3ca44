#!/usr/bin/env bash
# Issue 20: `build --layout standard`, `--layout nonstandard` and
# `--fit resample` of a WIDTH x HEIGHT 8-bit TIFF (channels=3 for RGB),
# this build's against BASE_BUILD's (e.g. main's, which holds each slice
# whole), interleaved round by round: peak RSS and CPU time (user + system,
# /usr/bin/time -v) of each, the new/old CPU ratio (median over rounds), and
# whether both wrote the same store (SHA-256). The old binary runs under a
# cap of $old_limit_gib GiB of address space (12 by default) so a whole-slice
# build that cannot fit fails fast instead of swapping the machine.
#   usage: bench/layout_build_rss.sh WIDTH HEIGHT [BASE_BUILD [WORK [ROUNDS]]]
#   (ext=exr for the OpenEXR store, cases="standard nonstandard resample")
set -euo pipefail
cd "$(dirname "$0")/.."
width=${1:?width}
height=${2:?height}
base=${3:-/work/main/build}
work=${4:-/tmp/lenswave_layout_build}
rounds=${5:-3}
channels=${channels:-1}
ext=${ext:-lws}
cases=${cases:-standard nonstandard resample}
old_limit_gib=${old_limit_gib:-12}
mkdir -p "$work"
image="$work/in_${width}x${height}x$channels.tif"
[ -f "$image" ] || build/bench/make_big_image "$image" "$width" "$height" "$channels"
uptime
args_of() {
  case $1 in
    standard) echo "--layout standard" ;;
    nonstandard) echo "--layout nonstandard" ;;
    resample) echo "--fit resample" ;;
  esac
}
# run NAME BIN LIMIT_KB ARGS...: prints "rss_mib cpu_s" or "failed"
run() {
  local name=$1 bin=$2 limit=$3
  shift 3
  local out="$work/$name.time"
  if (ulimit -v "$limit"; /usr/bin/time -v "$bin" build "$image" -o "$work/$name.$ext" --quiet "$@") >"$out" 2>&1; then
    echo "$(grep -m1 'Elapsed (wall' "$out" | awk '{print $NF}') wall" >"$work/$name.wall"
    awk -F': ' '/Maximum resident/ {rss=$2} /User time/ {u=$2} /System time/ {s=$2}
                END {printf "%d %.2f\n", rss / 1024, u + s}' "$out"
  else
    echo "failed: $(grep -m1 -i -E 'lenswave|error|memory' "$out" || tail -1 "$out")"
  fi
}
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
for c in $cases; do
  : >"$work/ratios_$c"
  for r in $(seq "$rounds"); do
    new=$(run "new_$c" build/cli/lenswave unlimited $(args_of "$c"))
    old=$(run "old_$c" "$base/cli/lenswave" $((old_limit_gib * 1024 * 1024)) $(args_of "$c"))
    same="-"
    if [[ $new != failed* && $old != failed* ]]; then
      cmp -s "$work/new_$c.$ext" "$work/old_$c.$ext" && same=identical || same=DIFFERENT
      echo "${new#* } ${old#* }" | awk '{printf "%.4f\n", $1 / $2}' >>"$work/ratios_$c"
    fi
    printf '%-12s round %d: new %s MiB %s s CPU %s | old %s | store %s\n' "$c" "$r" "${new% *}" "${new#* }" \
      "$(cat "$work/new_$c.wall" 2>/dev/null)" "$old" "$same"
  done
  [ -s "$work/ratios_$c" ] && echo "$c: CPU new/old median $(median <"$work/ratios_$c") over $(wc -l <"$work/ratios_$c") rounds"
  sha256sum "$work/new_$c.$ext" | cut -c1-16
done
uptime
