#!/usr/bin/env bash
# Start-up of the lenswave command, whole process: store commands (info,
# roi and reconstruct to .exr) load no OpenImageIO (io/image_backend.h);
# a 512x512 window from a compact store against opj_decompress -d of the
# same region from a 512-tiled JPEG 2000 of the same image, side by side.
# Median wall time (s), CPU time (user + sys, s: the figure that a loaded
# machine does not inflate) and peak RSS (MiB) of N runs each.
#   usage: bench/startup_vs_jpeg2000.sh [IMAGE [RUNS [WORK]]]
# IMAGE defaults to the 4096x2048 photograph mosaic of
# bench/store_vs_jpeg2000.sh (bench/out/store/photo_4096x2048.png) when it
# is there, else a 4096x2048 mosaic of samples/astronaut.png.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${3:-bench/out/startup}
runs=${2:-11}
mkdir -p "$work"
lw=build/cli/lenswave
command -v opj_decompress >/dev/null || apt-get install -y -qq --no-install-recommends libopenjp2-tools >/dev/null
img=${1:-bench/out/store/photo_4096x2048.png}
if [ ! -f "$img" ]; then
  img=$work/astronaut_4096x2048.png
  [ -f "$img" ] || oiiotool $(for i in $(seq 32); do echo samples/astronaut.png; done) --mosaic 8x4 -o "$img"
fi
[ -f "$work/m.lws" ] || $lw build "$img" -o "$work/m.lws" --quiet
if [ ! -f "$work/m_tiled.j2k" ]; then
  oiiotool "$img" -o "$work/m.ppm"  # opj_compress misreads some 8-bit PNGs (bench/store_vs_jpeg2000.sh)
  opj_compress -i "$work/m.ppm" -o "$work/m_tiled.j2k" -n 6 -t 512,512 >/dev/null 2>&1
fi

# "wall cpu peak" medians of `runs` runs of the command: wall from a
# monotonic clock around it, CPU (user + sys) from its rusage (microseconds;
# /usr/bin/time prints 10 ms steps), peak RSS from /usr/bin/time (a forked
# Python's own pages would count in the rusage's).
measure() {
  /usr/bin/python3 - "$runs" "$@" <<'PY'
import os, statistics, subprocess, sys, tempfile, time
runs, cmd = int(sys.argv[1]), sys.argv[2:]
wall, cpu, peak = [], [], []
with tempfile.NamedTemporaryFile() as rss:
    for _ in range(runs):
        t0 = time.perf_counter()
        p = subprocess.Popen(["/usr/bin/time", "-f", "%M", "-o", rss.name] + cmd,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, status, ru = os.wait4(p.pid, 0)
        wall.append(time.perf_counter() - t0)
        cpu.append(ru.ru_utime + ru.ru_stime)
        peak.append(int(open(rss.name).read().split()[-1]) / 1024)
        if status != 0:
            sys.exit("failed: " + " ".join(cmd))
print("%6.3f s %6.3f s %7.1f MiB" % (statistics.median(wall), statistics.median(cpu), statistics.median(peak)), end="")
PY
}
oiio() {  # the loader's own list (dlopen included); grep reads all of it (pipefail)
  local n
  n=$(LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -c 'libOpenImageIO\.so' || true)
  [ "$n" -gt 0 ] && echo yes || echo no
}

echo "image: $img ($(stat -c %s "$work/m.lws") bytes as .lws), median of $runs runs"
printf "%-58s %8s %8s %11s   %s\n" command wall cpu peak "loads OIIO"
for c in "--help" "filters" "info $work/m.lws" "info --json $work/m.lws"; do
  printf "%-58s %s   %s\n" "lenswave $c" "$(measure $lw $c)" "$(oiio $lw $c)"
done
# The same region, 1024,512-1536,1024 of level 0: context level 4, corner
# (64, 32), 4 levels up, 32x32 at level 4 -> 512x512.
roi="roi $work/m.lws --context-level 4 --at 64,32 --size 32 --levels 4"
for ext in exr tif png; do
  printf "%-58s %s   %s\n" "lenswave $roi -o w.$ext" "$(measure $lw $roi -o "$work/w.$ext")" "$(oiio $lw $roi -o "$work/w.$ext")"
done
printf "%-58s %s\n" "opj_decompress -d 1024,512,1536,1024 -o region.ppm" \
  "$(measure opj_decompress -i "$work/m_tiled.j2k" -o "$work/region.ppm" -d 1024,512,1536,1024)"
printf "%-58s %s\n" "opj_decompress ... -threads 2" \
  "$(measure opj_decompress -i "$work/m_tiled.j2k" -o "$work/region.ppm" -d 1024,512,1536,1024 -threads 2)"
# The window is the region, pixel for pixel.
oiiotool "$work/w.png" "$work/region.ppm" --diff >/dev/null 2>&1 && echo "window == JPEG 2000 region: yes" ||
  echo "window == JPEG 2000 region: NO"
