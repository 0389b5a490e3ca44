#!/usr/bin/env bash
# Issue 21's targets in one run: the 4096x2048 photograph mosaic built and
# reconstructed by Lenswave beside OpenJPH (HTJ2K, ojph_compress /
# ojph_expand, 1 thread), whole processes, wall time and peak RSS from
# /usr/bin/time, median of ROUNDS interleaved rounds; Python's
# Store.reconstruct() from its first call (in a fresh process, no
# environment variable) with that process's peak; a 512x512 window from
# disk in process (`lenswave bench store`, empty tile cache).
#   usage: bench/throughput_vs_htj2k.sh [WORK] [BASE_BUILD]
# WORK holds mosaic.ppm and photo_4096x2048.png (bench/store_vs_jpeg2000.sh
# makes them; default bench/out/store). BASE_BUILD, another build folder
# (say main's), runs interleaved with this one, round by round, so that the
# ratios between them come from the same load on a shared machine.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-bench/out/store}
base=${2:-}
rounds=${ROUNDS:-5}
ppm=$work/mosaic.ppm
png=$work/photo_4096x2048.png
[ -f "$ppm" ] && [ -f "$png" ] || { echo "no $ppm / $png: run bench/store_vs_jpeg2000.sh $work first" >&2; exit 1; }
command -v ojph_compress >/dev/null || apt-get install -y -qq --no-install-recommends openjph-tools >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
builds=(build)
[ -n "$base" ] && builds=("$base" build)

# "seconds peak_KiB" of one whole process.
timed() { /usr/bin/time -f "%e %M" "$@" 2>&1 >/dev/null | tail -n 1; }
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
# Python's first reconstruct(), in process: "seconds peak_KiB interpreter_KiB".
py_first() {
  /usr/bin/python3 - "$1/python" "$2" <<'EOF'
import resource, sys, time
sys.path.insert(0, sys.argv[1])
import numpy, lenswave
s = lenswave.open(sys.argv[2])
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t = time.perf_counter()
a = s.reconstruct()
dt = time.perf_counter() - t
print(f"{dt:.4f} {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss} {before}")
EOF
}

declare -A t m
add() { t[$1]+="$2"$'\n'; m[$1]+="$3"$'\n'; }
for ((r = 0; r < rounds; r++)); do
  read -r s k < <(timed ojph_compress -i "$ppm" -o "$out/m.j2c" -reversible true -num_decomps 5); add "ojph_compress" "$s" "$k"
  read -r s k < <(timed ojph_expand -i "$out/m.j2c" -o "$out/back.ppm"); add "ojph_expand" "$s" "$k"
  for b in "${builds[@]}"; do
    lw=$b/cli/lenswave
    read -r s k < <(timed "$lw" build "$ppm" -o "$out/m.lws" --quiet); add "$b build ppm" "$s" "$k"
    read -r s k < <(timed "$lw" build "$png" -o "$out/p.lws" --quiet); add "$b build png" "$s" "$k"
    read -r s k < <(timed "$lw" reconstruct "$out/m.lws" -o "$out/x.exr"); add "$b reconstruct exr" "$s" "$k"
    read -r s k < <(timed "$lw" reconstruct "$out/m.lws" -o "$out/x.tif"); add "$b reconstruct tif" "$s" "$k"
    read -r s k i < <(py_first "$b" "$out/m.lws"); add "$b python reconstruct()" "$s" "$k"; add "$b python interpreter" 0 "$i"
    w=$("$lw" bench store "$out/m.lws" --context-level 4 --levels 4 --size 32 --windows 20)
    add "$b window 512x512 ms" "$(echo "$w" | sed 's/.*"roi_ms": \([0-9.]*\).*/\1/')" 0
    sha256sum "$out/m.lws" | cut -c1-16 > "$out/sha.$(echo "$b" | tr / _)"
  done
done

row() {
  local s k
  s=$(printf '%s' "${t[$1]}" | median)
  k=$(printf '%s' "${m[$1]}" | median)
  printf '%-34s %8s s %7.0f MiB' "$1" "$s" "$(awk -v k="$k" 'BEGIN {print k / 1024}')"
  [ -n "${2:-}" ] && printf '   %5.2fx %s' "$(awk -v a="$s" -v b="$2" 'BEGIN {print a / b}')" "$3"
  echo
}
enc=$(printf '%s' "${t[ojph_compress]}" | median)
dec=$(printf '%s' "${t[ojph_expand]}" | median)
echo "== $(basename "$ppm") 4096x2048 RGB, median of $rounds rounds, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
row ojph_compress
row ojph_expand
for b in "${builds[@]}"; do
  echo "-- $b (store sha256 $(cat "$out/sha.$(echo "$b" | tr / _)"))"
  row "$b build ppm" "$enc" "ojph_compress (target <= 1, peak <= 64 MiB)"
  row "$b build png" "$enc" "ojph_compress"
  row "$b reconstruct exr" "$dec" "ojph_expand (target <= 1.5)"
  row "$b reconstruct tif" "$dec" "ojph_expand (target <= 1.5)"
  row "$b python reconstruct()" "$dec" "ojph_expand (target <= 1, peak <= 2 x 24 + 64 MiB)"
  row "$b python interpreter"
  printf '%-34s %8s ms (target <= 4)\n' "$b window 512x512" "$(printf '%s' "${t[$b window 512x512 ms]}" | median)"
done
