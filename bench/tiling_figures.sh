#!/bin/bash
# Regenerates Meyers' Figures 8-10 (data and PNG plots) into DIR (default
# bench/out/tiling). Run from the repository root after tools/build.sh.
#   bash bench/tiling_figures.sh [DIR] [MAX_N]
set -euo pipefail
out=${1:-bench/out/tiling}
max_n=${2:-65536}
mkdir -p "$out"
/usr/bin/python3 -c "import matplotlib" 2>/dev/null || apt-get install -y python3-matplotlib
build/bench/tiling_figures samples/head_phantom "$out" "$max_n" | tee "$out/summary.txt"
/usr/bin/python3 bench/plot_tiling_figures.py "$out"
