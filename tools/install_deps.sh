#!/usr/bin/env bash
# Installs every Debian package Lenswave needs to build, test and benchmark.
# Quick when they are already there (no apt-get update then).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libopenimageio-dev openimageio-tools libopenexr-dev openexr
  libcli11-dev libnifti2-dev libniftiio-dev zlib1g-dev libzstd-dev libgtest-dev libgmock-dev libbenchmark-dev
  libglfw3-dev libglm-dev libimgui-dev nlohmann-json3-dev libgl-dev libgl1-mesa-dri xvfb xauth xdotool
  python3-numpy python3-pywt python3-pytest pybind11-dev python3-pybind11 python3-zarr time
  libtiff-dev libpng-dev libnetpbm-dev gdal-bin libgdal-dev python3-gdal libopenjp2-tools
  openjph-tools libjxl-tools netpbm   # bench/store_vs_jpeg2000.sh: HTJ2K, JPEG XL, 16-bit PGM from PNG
  libcurl4-openssl-dev libssl-dev nginx libnginx-mod-http-lua openssl
  clang libclang-rt-14-dev
  slurm-wlm munge python3-distributed   # the engines' tests: a single-node Slurm, a Dask scheduler and workers
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
