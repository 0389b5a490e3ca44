#!/usr/bin/env bash
# Viewer frame time while scrubbing, 8 query windows at r = 3, under Xvfb +
# llvmpipe, on two stacks in the same run:
#   large: 1528x1056 RGB slices (the seed's Visible Human head size), the
#          bundled head phantom upscaled and coloured with oiiotool;
#   small: 300x370 16-bit slices, 300 of them (an MRI-sized volume),
#          synthetic: results complete within a frame, so what the UI does
#          per completed result shows up here.
# Each run also prints CPU per frame of the UI thread and of llvmpipe's
# rasterizer threads (steadier than wall time on a loaded machine).
#   usage: bench/viewer_frames.sh [FRAMES (default 120)] [WORK folder]
#   ext=exr bench/viewer_frames.sh   the same on float32 OpenEXR stores (default .lws)
#   VIEW="old/lenswave-view build/viewer/lenswave-view"   several viewers, each on both stacks (before/after in one run)
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-120}
work=${2:-/tmp/lenswave_viewer_bench}
views=${VIEW:-build/viewer/lenswave-view}
mkdir -p "$work/slices"
for f in samples/head_phantom/slice_*.png; do
  out="$work/slices/$(basename "$f")"
  [ -f "$out" ] || oiiotool "$f" --resize 1528x1056 --ch Y,Y,Y --chnames R,G,B --mulc 0.9,0.75,0.6 --mulc 16 -d uint8 -o "$out"
done
large=$work/head.${ext:-lws}
[ -f "$large" ] || build/cli/lenswave build "$work/slices" -o "$large" --quiet --stats
# 300x370x300 uint16: a smooth ellipsoid whose radius changes with z, plus noise.
raw=$work/small_300x370x300.u16
[ -f "$raw" ] || /usr/bin/python3 - "$raw" <<'PY'
import sys, numpy as np
rng = np.random.default_rng(12)
y, x = np.mgrid[0:370, 0:300].astype(np.float32)
with open(sys.argv[1], "wb") as f:
    for z in range(300):
        r = 0.35 + 0.1 * np.sin(z / 300 * np.pi)
        d = ((x - 150) / (300 * r)) ** 2 + ((y - 185) / (370 * r)) ** 2
        v = 3000 * np.exp(-2 * d) + 400 * np.sin(x / 9 + z / 20) * (d < 1) + rng.normal(0, 60, d.shape)
        f.write(np.clip(v + 500, 0, 65535).astype("<u2").tobytes())
PY
small=$work/small.${ext:-lws}
[ -f "$small" ] || build/cli/lenswave build "$raw" --raw 300x370x300:uint16 -o "$small" --quiet
for store in "$large" "$small"; do
  echo "== $store"
  build/cli/lenswave info "$store" | sed -n '2,4p'
  for view in $views; do
    echo "-- $view"
    xvfb-run -a -s "-screen 0 1920x1080x24" "$view" "$store" --context-level 3 --size 1600x900 --bench-frames "$frames"
  done
done
