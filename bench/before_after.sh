#!/usr/bin/env bash
# Two builds side by side in one run, for a change that must not move the
# figures (a refactor): the build of a 4096x2048 photograph mosaic (median
# wall of 3, peak RSS), `bench store` on its .lws and .exr stores, `bench
# transform`, and the viewer's frame times (bench/viewer_frames.sh).
#   usage: bench/before_after.sh OLD_BUILD_DIR [NEW_BUILD_DIR (default build)] [FRAMES (default 120)]
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1 new=${2:-build} frames=${3:-120}
work=${WORK:-/tmp/lenswave_before_after}
mkdir -p "$work"
img=$work/astronaut_4096x2048.png
[ -f "$img" ] || oiiotool $(for i in $(seq 32); do echo samples/astronaut.png; done) --mosaic 8x4 -o "$img"
wall_rss() {  # prints "wall_s peak_MiB" of one run of "$@"
  /usr/bin/time -f "%e %M" -o "$work/t" "$@" >/dev/null
  awk '{printf "%s %.0f", $1, $2 / 1024}' "$work/t"
}
for ext in lws exr; do
  for b in "$old" "$new"; do
    runs=()
    for i in 1 2 3; do runs+=("$(wall_rss "$b/cli/lenswave" build "$img" -o "$work/m_$(basename "$b").$ext" --quiet)"); done
    printf 'build .%s  %-28s wall %s s (median of 3), peak %s MiB\n' "$ext" "$b" \
      "$(printf '%s\n' "${runs[@]}" | awk '{print $1}' | sort -n | sed -n 2p)" "$(printf '%s\n' "${runs[@]}" | awk '{print $2}' | sort -n | sed -n 2p)"
  done
done
for ext in lws exr; do
  for b in "$old" "$new"; do
    printf 'bench store .%s %-24s ' "$ext" "$b"
    "$b/cli/lenswave" bench store "$work/m_$(basename "$old").$ext" --context-level 4 --levels 4 --windows 40
  done
done
for b in "$old" "$new"; do
  printf 'bench transform %-24s ' "$b"
  "$b/cli/lenswave" bench transform --width 4096 --height 2048
done
VIEW="$old/viewer/lenswave-view $new/viewer/lenswave-view" bash bench/viewer_frames.sh "$frames" "$work/viewer"
