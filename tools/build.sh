#!/usr/bin/env bash
# Configures and builds Lenswave. Usage: tools/build.sh [--sanitize]
#   default:     build/       (Release, optimised for this CPU)
#   --sanitize:  build-asan/  (AddressSanitizer + UndefinedBehaviorSanitizer)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLENSWAVE_SANITIZE=ON -DLENSWAVE_BENCH=OFF)
else
  dir=build
  flags=(-DCMAKE_BUILD_TYPE=Release -DLENSWAVE_BENCH=ON)
fi
cmake -S . -B "$dir" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$dir" -j "$(nproc)"
