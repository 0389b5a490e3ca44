#!/usr/bin/env bash
# Open-to-screenshot time and peak memory of the viewer (the whole process,
# under Xvfb + llvmpipe) on a 32768x32768 8-bit store, at the default
# context level and at --context-level 2 (an 8192x8192 context), for each
# viewer given in VIEW, interleaved, two rounds. Prints wall seconds, CPU
# seconds (user + system: far steadier than wall time on a loaded machine)
# and maximum resident set size.
#   usage: bench/viewer_open.sh [WORK folder (default /tmp/lenswave_viewer_open)]
#   VIEW="/work/main/build/viewer/lenswave-view build/viewer/lenswave-view" bench/viewer_open.sh
# The store (a smooth synthetic image, ~160 MB) is built once, a few minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/lenswave_viewer_open}
views=${VIEW:-build/viewer/lenswave-view}
mkdir -p "$work"
store=$work/big.lws
if [ ! -f "$store" ]; then
  /usr/bin/python3 - "$work/big.raw" <<'PY'
import sys, numpy as np
n = 32768
x = np.arange(n, dtype=np.float32)
with open(sys.argv[1], 'wb') as f:
    for y0 in range(0, n, 1024):
        y = np.arange(y0, y0 + 1024, dtype=np.float32)[:, None]
        v = (127.5 + 60 * np.sin(x[None, :] / 900.0) * np.cos(y / 1300.0) + 40 * np.sin((x[None, :] + y) / 5000.0)
             + 20 * np.sin(x[None, :] / 37.0 + y / 53.0))
        f.write(np.clip(v, 0, 255).astype(np.uint8).tobytes())
PY
  build/cli/lenswave build --raw 32768x32768x1:uint8 "$work/big.raw" -o "$store" --quiet
  rm -f "$work/big.raw"
fi
for round in 1 2; do
  for view in $views; do
    for args in "" "--context-level 2"; do
      /usr/bin/time -f "%e %U %S %M" -o "$work/time.txt" \
        xvfb-run -a -s '-screen 0 1600x1000x24' "$view" "$store" --screenshot "$work/shot.png" $args > /dev/null
      read -r wall user sys rss < "$work/time.txt"
      printf '%-50s %-18s round %d: %6.2f s wall, %5.2f s CPU, %5d MiB\n' "$view" "${args:-default level}" "$round" \
        "$wall" "$(echo "$user + $sys" | bc)" "$((rss / 1024))"
    done
  done
done
