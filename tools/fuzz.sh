#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, build-fuzz/: only the
# libraries they need) and runs each for SECONDS (default 60).
# Usage: tools/fuzz.sh [SECONDS] [TARGET...]   TARGET: store codec image contours curve
# Each run starts from tests/fuzz/<target>/corpus/ plus what earlier runs
# kept (build-fuzz/corpus/<target>/). A crash (sanitizer report, deadly
# signal, uncaught exception) stops the target, leaves its input in
# build-fuzz/artifacts/<target>/ and makes the script exit 1: copy it to
# tests/fuzz/<target>/regressions/ (replayed by fuzz_regression_tests) and
# fix. Slow inputs (over 10 s) and ones over 2 GB are kept there too and
# reported, but do not fail the run (known ones wait in pending/).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(store codec image contours curve)
dir=${FUZZ_BUILD_DIR:-build-fuzz}  # a fresh folder measures a clean build
CC=clang CXX=clang++ cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLENSWAVE_FUZZ=ON \
  -DLENSWAVE_TESTS=OFF -DLENSWAVE_BENCH=OFF -DLENSWAVE_VIEWER=OFF >/dev/null
cmake --build "$dir" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"
# Leak checks stay off: OpenImageIO's and OpenEXR's global thread pools and
# caches outlive an input by design.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
for t in "${targets[@]}"; do
  mkdir -p "$dir/corpus/$t" "$dir/artifacts/$t"
  dict=()
  [ -f "tests/fuzz/$t/dictionary" ] && dict=(-dict="tests/fuzz/$t/dictionary")
  echo "fuzz_$t: ${seconds}s" >&2
  # -fork=1: inputs run in a child, so a slow or huge one is recorded and the run goes on.
  if ! "$dir/tests/fuzz/fuzz_$t" "$dir/corpus/$t" "tests/fuzz/$t/corpus" "${dict[@]}" -max_total_time="$seconds" \
      -fork=1 -ignore_timeouts=1 -ignore_ooms=1 -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -artifact_prefix="$dir/artifacts/$t/" >"$dir/fuzz_$t.log" 2>&1; then
    failed+=("$t")
    grep -E -A 30 "ERROR: |runtime error|uncaught exception|deadly signal" "$dir/fuzz_$t.log" | head -n 50 >&2 || true  # head may close the pipe early
  fi
  grep -E "^#[0-9]+: cov:" "$dir/fuzz_$t.log" | tail -n 1 >&2 || true
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in: ${failed[*]} (inputs in $dir/artifacts/)" >&2
  exit 1
fi
