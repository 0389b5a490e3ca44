#!/usr/bin/env bash
# Viewer frame time while scrubbing: 1528x1056 RGB slices (the seed's
# Visible Human head size), 8 query windows at r = 3, under Xvfb + llvmpipe.
# The slices are the bundled head phantom upscaled and coloured with oiiotool.
#   usage: bench/viewer_frames.sh [FRAMES (default 40)] [WORK folder]
#   ext=exr bench/viewer_frames.sh   the same on the float32 OpenEXR store (default .lws)
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-40}
work=${2:-/tmp/lenswave_viewer_bench}
mkdir -p "$work/slices"
for f in samples/head_phantom/slice_*.png; do
  out="$work/slices/$(basename "$f")"
  [ -f "$out" ] || oiiotool "$f" --resize 1528x1056 --ch Y,Y,Y --chnames R,G,B --mulc 0.9,0.75,0.6 --mulc 16 -d uint8 -o "$out"
done
store=$work/head.${ext:-lws}
[ -f "$store" ] || build/cli/lenswave build "$work/slices" -o "$store" --quiet --stats
build/cli/lenswave info "$store" | sed -n '2,6p'
xvfb-run -a -s "-screen 0 1920x1080x24" build/viewer/lenswave-view "$store" --context-level 3 --size 1600x900 --bench-frames "$frames"
