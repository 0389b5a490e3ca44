#!/usr/bin/env bash
# Configures and builds Lenswave. Usage: tools/build.sh [--sanitize]
#   default:     build/       (Release, optimised for this CPU)
#   --sanitize:  build-asan/  (AddressSanitizer + UndefinedBehaviorSanitizer)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  # The viewer stays out: Mesa's GL driver is not built for the sanitizers.
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLENSWAVE_SANITIZE=ON -DLENSWAVE_BENCH=OFF -DLENSWAVE_VIEWER=OFF)
else
  dir=build
  flags=(-DCMAKE_BUILD_TYPE=Release -DLENSWAVE_BENCH=ON -DLENSWAVE_VIEWER=ON)
fi
# ccache, where installed, shares compiled objects between checkouts (base_dir).
command -v ccache >/dev/null && flags+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$dir" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$dir" -j "$(nproc)"
