#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every test.
# Usage: tools/test.sh [--sanitize]   (--sanitize: the ASan+UBSan build)
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh "$@"
dir=build
[ "${1:-}" = "--sanitize" ] && dir=build-asan
# intercept_tls_get_addr=0: GCC 12's LeakSanitizer can take a malloc'd
# dynamic-TLS block for a pre-2.25 glibc header and crash its tracer at exit
# ("Tracer caught signal 11"; fixed in GCC 14 / LLVM 17). OpenImageIO's
# resize threads trip it.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$dir" --output-on-failure -j "$(nproc)"
