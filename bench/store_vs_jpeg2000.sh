#!/usr/bin/env bash
# The compact store (.lws) against JPEG 2000 lossless (OpenJPEG, 6
# resolutions), HTJ2K (OpenJPH, reversible, 5 decompositions, its default)
# and JPEG XL lossless (cjxl -d 0 -e 7, Debian libjxl 0.7) on real
# photographs, the monthly globe map and a 16-bit volume, side by side in
# one run: size (and the exact round trip of each), encode and decode time
# of each as a whole process, build time, a 512x512 window read from disk
# with an empty tile cache, the level-4 context.
#   usage: [lw=LENSWAVE] bench/store_vs_jpeg2000.sh [WORK folder]     (default bench/out/store)
# Photographs: Debian's plasma-workspace-wallpapers (downloaded with
# apt-get download and unpacked here, not installed): four 2560x1600 photos,
# and a 4096x2048 mosaic of 2048x1024 crops of them (real content at the
# size the issue measured); plus the bundled samples/astronaut.png.
# opj_compress misreads some 8-bit PNGs (astronaut.png decodes back to other
# pixels), so it is given a PPM made by oiiotool, and every .j2k is decoded
# and compared with its input ("j2k ok").
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-bench/out/store}
mkdir -p "$work"
lw=${lw:-build/cli/lenswave}  # lw=PATH: another binary (e.g. main's, for before/after)
command -v opj_compress >/dev/null || apt-get install -y -qq --no-install-recommends libopenjp2-tools >/dev/null
command -v ojph_compress >/dev/null || apt-get install -y -qq --no-install-recommends openjph-tools >/dev/null
command -v cjxl >/dev/null || apt-get install -y -qq --no-install-recommends libjxl-tools >/dev/null
if [ ! -d "$work/wallpapers" ]; then
  (cd "$work" && apt-get download plasma-workspace-wallpapers >/dev/null && dpkg -x plasma-workspace-wallpapers_*.deb wallpapers)
fi
wp=$work/wallpapers/usr/share/wallpapers
photos=(BytheWater ColdRipple ColorfulCups DarkestHour)
imgs=(samples/astronaut.png)
for p in "${photos[@]}"; do
  [ -f "$work/$p.png" ] || oiiotool "$wp/$p/contents/images/2560x1600.jpg" -o "$work/$p.png"
  imgs+=("$work/$p.png")
done
mosaic=$work/photo_4096x2048.png
if [ ! -f "$mosaic" ]; then
  args=()
  for p in "${photos[@]}"; do args+=("$work/$p.png" --cut 2048x1024+256+288); done
  oiiotool "${args[@]}" --mosaic 2x2 -o "$mosaic"
fi
imgs+=("$mosaic")
# A map: the monthly globe's April frame (512x256 RGB, synthetic; the only
# map in samples/, and 8-bit: no 16-bit map is bundled).
imgs+=(samples/monthly_globe/month_04.png)

secs() { /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -n 1; }
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.3f", a / b}'; }

# Whole-process seconds of one run, and the same for a command whose output is discarded.
t1() { /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -n 1; }
same() { oiiotool "$1" "$2" --diff >/dev/null 2>&1 && echo y || echo n; }

echo "== size: bytes (ratio to JPEG 2000 lossless), exact round trip of each (lws, j2k, ojph, jxl)"
printf "%-22s %10s %10s %10s %10s %10s %10s %7s %7s %7s %s\n" image raw png j2k ojph jxl lws ojph/j2k jxl/j2k lws/j2k exact
times=()
for img in "${imgs[@]}"; do
  name=$(basename "$img" .png)
  read -r w h c < <(oiiotool --info "$img" | tr -d ',' | awk '{for (i = 1; i <= NF; ++i) if ($i == "x") print $(i-1), $(i+1), $(i+2)}')
  oiiotool "$img" -o "$work/$name.ppm"
  te_j=$(t1 opj_compress -i "$work/$name.ppm" -o "$work/$name.j2k" -n 6)
  td_j=$(t1 opj_decompress -i "$work/$name.j2k" -o "$work/$name.back.ppm")
  te_h=$(t1 ojph_compress -i "$work/$name.ppm" -o "$work/$name.j2c" -reversible true)
  td_h=$(t1 ojph_expand -i "$work/$name.j2c" -o "$work/$name.ojph.ppm")
  te_x=$(t1 cjxl "$img" "$work/$name.jxl" -d 0 -e 7)
  td_x=$(t1 djxl "$work/$name.jxl" "$work/$name.jxl.ppm")
  te_l=$(t1 $lw build "$img" -o "$work/$name.lws" --quiet)
  td_l=$(t1 $lw reconstruct "$work/$name.lws" -o "$work/$name.lws.ppm" --quiet)
  exact=no; $lw verify "$img" "$work/$name.lws" >/dev/null && exact=yes
  ok="$exact,$(same "$work/$name.ppm" "$work/$name.back.ppm"),$(same "$work/$name.ppm" "$work/$name.ojph.ppm"),$(same "$work/$name.ppm" "$work/$name.jxl.ppm")"
  j2k=$(stat -c %s "$work/$name.j2k"); lws=$(stat -c %s "$work/$name.lws")
  ojph=$(stat -c %s "$work/$name.j2c"); jxl=$(stat -c %s "$work/$name.jxl")
  printf "%-22s %10d %10d %10d %10d %10d %10d %7s %7s %7s %s\n" "$name" $((w * h * c)) "$(stat -c %s "$img")" "$j2k" "$ojph" "$jxl" \
    "$lws" "$(ratio "$ojph" "$j2k")" "$(ratio "$jxl" "$j2k")" "$(ratio "$lws" "$j2k")" "$ok"
  times+=("$(printf "%-22s %6.1f | %6s %6s %6s %6s | %6s %6s %6s %6s" "$name" "$(awk -v p=$((w * h)) 'BEGIN {print p / 1e6}')" \
    "$te_j" "$te_h" "$te_x" "$te_l" "$td_j" "$td_h" "$td_x" "$td_l")")
done
echo "== times: whole process, one run, s (opj_compress/decompress 1 thread, ojph 1 thread, cjxl/djxl and lenswave all cores)"
printf "%-22s %6s | %6s %6s %6s %6s | %6s %6s %6s %6s\n" image MPix "j2k" ojph jxl lws "j2k" ojph jxl lws
printf "%-22s %6s | %27s | %27s\n" "" "" "encode (lws: build)" "decode (to PPM)"
printf "%s\n" "${times[@]}"

echo "== 16-bit volume: samples/head_phantom (32 slices of 256x256, synthetic), others = sum over slices"
echo "   (16-bit gray PNG is read right by opj_compress, and a 16-bit TIFF by ojph_compress; oiiotool's 16-bit PGM is neither)"
j2k=0; ojph=0; jxl=0
jok=y; hok=y; xok=y
for s in samples/head_phantom/*.png; do
  opj_compress -i "$s" -o "$work/slice.j2k" -n 6 >/dev/null 2>&1
  opj_decompress -i "$work/slice.j2k" -o "$work/slice.back.png" >/dev/null 2>&1
  [ "$(same "$s" "$work/slice.back.png")" = y ] || jok=n
  oiiotool "$s" -d uint16 -o "$work/slice16.tif"
  ojph_compress -i "$work/slice16.tif" -o "$work/slice.j2c" -reversible true >/dev/null 2>&1
  ojph_expand -i "$work/slice.j2c" -o "$work/slice.ojph.tif" >/dev/null 2>&1
  [ "$(same "$s" "$work/slice.ojph.tif")" = y ] || hok=n
  cjxl "$s" "$work/slice.jxl" -d 0 -e 7 >/dev/null 2>&1
  djxl "$work/slice.jxl" "$work/slice.jxl.png" >/dev/null 2>&1
  [ "$(same "$s" "$work/slice.jxl.png")" = y ] || xok=n
  j2k=$((j2k + $(stat -c %s "$work/slice.j2k"))); ojph=$((ojph + $(stat -c %s "$work/slice.j2c"))); jxl=$((jxl + $(stat -c %s "$work/slice.jxl")))
done
$lw build samples/head_phantom -o "$work/head.lws" --quiet
exact=no; $lw verify samples/head_phantom "$work/head.lws" >/dev/null && exact=yes
lws=$(stat -c %s "$work/head.lws")
printf "%-22s %10d %10s %10d %10d %10d %10d %7s %7s %7s %s\n" head_phantom $((32 * 256 * 256 * 2)) - "$j2k" "$ojph" "$jxl" "$lws" \
  "$(ratio "$ojph" "$j2k")" "$(ratio "$jxl" "$j2k")" "$(ratio "$lws" "$j2k")" "$exact,$jok,$hok,$xok"

echo "== build of $(basename "$mosaic") (whole process, median of 3 s)"
oiiotool "$mosaic" -o "$work/mosaic.ppm"
opj=$(for i in 1 2 3; do secs opj_compress -i "$work/mosaic.ppm" -o "$work/m.j2k" -n 6 -threads 2; done | median)
ojph=$(for i in 1 2 3; do secs ojph_compress -i "$work/mosaic.ppm" -o "$work/m.j2c" -reversible true; done | median)
ours=$(for i in 1 2 3; do secs $lw build "$mosaic" -o "$work/m.lws" --quiet; done | median)
echo "opj_compress -threads 2: $opj s   ojph_compress: $ojph s   lenswave build: $ours s   speed-up $(ratio "$opj" "$ours")x over opj, $(ratio "$ojph" "$ours")x over ojph"

echo "== a 512x512 window from disk (region 1024,512-1536,1024 of the 4096x2048 photograph)"
opj_compress -i "$work/mosaic.ppm" -o "$work/m_tiled.j2k" -n 6 -t 512,512 >/dev/null 2>&1
# To PPM (writing a PNG would add its own compression), one thread and two.
opj=$(for i in 1 2 3 4 5; do secs opj_decompress -i "$work/m_tiled.j2k" -o "$work/region.ppm" -d 1024,512,1536,1024; done | median)
opj2=$(for i in 1 2 3 4 5; do secs opj_decompress -i "$work/m_tiled.j2k" -o "$work/region.ppm" -d 1024,512,1536,1024 -threads 2; done | median)
json=$($lw bench store "$work/m.lws" --context-level 4 --levels 4 --size 32 --windows 50)
echo "$json"
roi=$(echo "$json" | sed 's/.*"roi_ms": \([0-9.]*\).*/\1/')
ctx=$(echo "$json" | sed 's/.*"context_ms": \([0-9.]*\).*/\1/')
echo "lenswave window (in process, empty tile cache): $roi ms"
echo "opj_decompress -d to PPM (whole process): $(ratio "$opj" 0.001) ms (speed-up $(awk -v o="$opj" -v r="$roi" 'BEGIN {printf "%.1f", o * 1000 / r}')x), with -threads 2: $(ratio "$opj2" 0.001) ms (speed-up $(awk -v o="$opj2" -v r="$roi" 'BEGIN {printf "%.1f", o * 1000 / r}')x)"
echo "level-4 context of the 4096x2048 store: $ctx ms (target <= 5 ms)"
cli=$(for i in 1 2 3 4 5; do secs $lw roi "$work/m.lws" --context-level 4 --at 32,16 --levels 4 -o "$work/window.tif"; done | median)
echo "lenswave roi as a whole process: $(ratio "$cli" 0.001) ms"
