#!/usr/bin/env bash
# Sets everything up and runs the main job on the bundled sample: builds the
# balanced wavelet transform of samples/astronaut.png, then reconstructs the
# coarse context, a 32x32 query window 3 levels up, and the full image
# (which must equal the input pixel for pixel). Results go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
lw=build/cli/lenswave
mkdir -p out
$lw build samples/astronaut.png -o out/astronaut.exr --levels 5
$lw reconstruct out/astronaut.exr --level 3 -o out/astronaut_context_level3.tif
$lw roi out/astronaut.exr --context-level 3 --at 20,6 --levels 3 -o out/astronaut_window.png
$lw reconstruct out/astronaut.exr -o out/astronaut_back.png
# oiiotool --diff exits non-zero when any pixel differs.
oiiotool samples/astronaut.png out/astronaut_back.png --diff >/dev/null
echo "round trip: every pixel of samples/astronaut.png came back exactly"
ls -l out/
