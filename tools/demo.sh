#!/usr/bin/env bash
# Sets everything up and runs the main job on the bundled samples: builds the
# compact store (reversible integer balanced transform, coded tiles) of
# samples/astronaut.png, reconstructs the coarse context, a 32x32 query
# window 3 levels up, and the full image (which must equal the input pixel
# for pixel), compares its size with the float32 OpenEXR store; then builds
# and verifies the head phantom volume and the monthly time-lapse, and takes
# a viewer screenshot. Results go to out/. Installs the Python module
# `lenswave` for /usr/bin/python3.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
bash tools/install_python.sh
lw=build/cli/lenswave
mkdir -p out
$lw build samples/astronaut.png -o out/astronaut.lws --levels 5
$lw reconstruct out/astronaut.lws --level 3 -o out/astronaut_context_level3.tif
$lw roi out/astronaut.lws --context-level 3 --at 20,6 --levels 3 -o out/astronaut_window.png
$lw reconstruct out/astronaut.lws -o out/astronaut_back.png
# oiiotool --diff exits non-zero when any pixel differs.
oiiotool samples/astronaut.png out/astronaut_back.png --diff >/dev/null
echo "round trip: every pixel of samples/astronaut.png came back exactly"
# The same store from Python: the window above, as a numpy array.
/usr/bin/python3 -c "import lenswave; s = lenswave.open('out/astronaut.lws'); w = s.roi(3, 20, 6, levels_up=3)
print('python:', s, '- window', w.shape, w.dtype)"
$lw build samples/astronaut.png -o out/astronaut.exr --levels 5 --quiet
echo "store sizes: compact $(stat -c %s out/astronaut.lws) bytes, float32 OpenEXR $(stat -c %s out/astronaut.exr) bytes, PNG $(stat -c %s samples/astronaut.png) bytes"
# A 16-bit slice stack and a time-lapse: build, describe, verify (exact).
$lw build samples/head_phantom -o out/head_phantom.lws --spacing 1,1,3 --quiet --stats
$lw info out/head_phantom.lws
$lw verify samples/head_phantom out/head_phantom.lws | tail -n 2
$lw build 'samples/monthly_globe/month_*.png' -o out/monthly_globe.lws --quiet --stats
$lw roi out/monthly_globe.lws --slice 6 --context-level 3 --at 4,4 --size 16 --levels 3 -o out/globe_july_window.png
$lw verify samples/monthly_globe out/monthly_globe.lws | tail -n 2
# The viewer: a screenshot in a real window (Xvfb + Mesa where there is no display).
view=build/viewer/lenswave-view
args=(out/astronaut.lws --screenshot out/viewer.png --size 1400x800 --context-level 3 --roi 10,12,1 --roi 30,3,2 --roi 22,30,3)
if [ -n "${DISPLAY:-}" ]; then $view "${args[@]}"; else xvfb-run -a -s "-screen 0 1600x1000x24" $view "${args[@]}"; fi
echo "viewer screenshot: out/viewer.png (interactive: $view out/head_phantom.lws)"
ls -l out/
