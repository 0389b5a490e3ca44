#!/usr/bin/env bash
# The compact store (.lws) against JPEG 2000 lossless (OpenJPEG, 6
# resolutions), HTJ2K (OpenJPH, reversible, 5 decompositions, its default)
# and JPEG XL lossless (cjxl -d 0 -e 7, Debian libjxl 0.7) on real
# photographs, the monthly globe map, a 16-bit map and 16-bit volumes, side
# by side in one run: size (and the exact round trip of each), encode and
# decode time of each as a whole process, build time, a 512x512 window read
# from disk with an empty tile cache, the level-4 context; for volumes also
# the depthwise store (build --depthwise) and what it costs a slice read.
#   usage: [lw=LENSWAVE] bench/store_vs_jpeg2000.sh [WORK folder]     (default bench/out/store)
# Photographs: Debian's plasma-workspace-wallpapers (downloaded with
# apt-get download and unpacked here, not installed): four 2560x1600 photos,
# and a 4096x2048 mosaic of 2048x1024 crops of them (real content at the
# size the issue measured); plus the bundled samples/astronaut.png.
# opj_compress misreads some 8-bit PNGs (astronaut.png decodes back to other
# pixels), so it is given a PPM made by oiiotool, and every .j2k is decoded
# and compared with its input ("j2k ok"). 16-bit input reaches every tool
# as a binary PGM written by numpy (bench/make_16bit_inputs.py) or netpbm's
# pngtopnm, never by oiiotool (OpenImageIO 2.4 writes 16-bit PNM wrongly);
# round trips of 16-bit are compared with cmp on those PGMs (each decoder
# writes PGM).
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-bench/out/store}
mkdir -p "$work"
lw=${lw:-build/cli/lenswave}  # lw=PATH: another binary (e.g. main's, for before/after)
command -v opj_compress >/dev/null || apt-get install -y -qq --no-install-recommends libopenjp2-tools >/dev/null
command -v ojph_compress >/dev/null || apt-get install -y -qq --no-install-recommends openjph-tools >/dev/null
command -v cjxl >/dev/null || apt-get install -y -qq --no-install-recommends libjxl-tools >/dev/null
command -v pngtopnm >/dev/null || apt-get install -y -qq --no-install-recommends netpbm >/dev/null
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

# --- 16-bit: a map and volumes, every tool given the same PGM files ---
# A 16-bit map: none is bundled and none can be fetched here, so a synthetic
# fractal terrain (2048x1024, 0..9000); volumes: the bundled head phantom
# (32x256x256, 0..4095) and the viewer bench's MRI-sized volume, 64 slices
# of 300x370 (both synthetic).
map16=$work/map16/terrain_2048x1024.pgm
[ -f "$map16" ] || { mkdir -p "$work/map16"; /usr/bin/python3 bench/make_16bit_inputs.py map "$map16"; }
head=$work/head_pgm
if [ ! -f "$head/slice_031.pgm" ]; then
  mkdir -p "$head"
  for s in samples/head_phantom/*.png; do pngtopnm "$s" > "$head/$(basename "$s" .png).pgm"; done
fi
mri=$work/mri_300x370x64
[ -f "$mri/slice_063.pgm" ] || /usr/bin/python3 bench/make_16bit_inputs.py volume "$mri" 300 370 64
sum() { awk '{s += $1} END {printf "%.2f", s}'; }

# The reference codecs on every slice of a set (one PGM per slice): total
# bytes and whole-process seconds of each, and whether every slice came back
# exactly (in $ref and $ref_times).
# Decoders write their own PGM headers: the pixels are the last W*H*2 bytes.
same_pgm() { cmp -s <(tail -c "$3" "$1") <(tail -c "$3" "$2"); }
ref_codecs() {  # PIXEL_BYTES PGM...
  local px=$1; shift
  local j2k=0 ojph=0 jxl=0 ok_j=y ok_h=y ok_x=y
  local tj=() th=() tx=() dj=() dh=() dx=()
  for f in "$@"; do
    tj+=("$(t1 opj_compress -i "$f" -o "$work/s.j2k" -n 6)"); dj+=("$(t1 opj_decompress -i "$work/s.j2k" -o "$work/s.j2k.pgm")")
    th+=("$(t1 ojph_compress -i "$f" -o "$work/s.j2c" -reversible true)"); dh+=("$(t1 ojph_expand -i "$work/s.j2c" -o "$work/s.j2c.pgm")")
    tx+=("$(t1 cjxl "$f" "$work/s.jxl" -d 0 -e 7)"); dx+=("$(t1 djxl "$work/s.jxl" "$work/s.jxl.pgm")")
    same_pgm "$f" "$work/s.j2k.pgm" "$px" || ok_j=n; same_pgm "$f" "$work/s.j2c.pgm" "$px" || ok_h=n
    same_pgm "$f" "$work/s.jxl.pgm" "$px" || ok_x=n
    j2k=$((j2k + $(stat -c %s "$work/s.j2k"))); ojph=$((ojph + $(stat -c %s "$work/s.j2c"))); jxl=$((jxl + $(stat -c %s "$work/s.jxl")))
  done
  ref="$j2k $ojph $jxl $ok_j,$ok_h,$ok_x"
  ref_times="$(printf "%s\n" "${tj[@]}" | sum) $(printf "%s\n" "${th[@]}" | sum) $(printf "%s\n" "${tx[@]}" | sum) $(printf "%s\n" "${dj[@]}" | sum) $(printf "%s\n" "${dh[@]}" | sum) $(printf "%s\n" "${dx[@]}" | sum)"
}

echo "== 16-bit: bytes (ratio to JPEG 2000 lossless, per slice for volumes), exact round trip of each (lws, j2k, ojph, jxl)"
printf "%-22s %10s %10s %10s %10s %10s %7s %7s %7s %s\n" input raw j2k ojph jxl lws ojph/j2k jxl/j2k lws/j2k exact
ref_codecs $((2048 * 1024 * 2)) "$map16"
read -r j2k ojph jxl ok <<<"$ref"; read -r te_j te_h te_x td_j td_h td_x <<<"$ref_times"
te_l=$(t1 $lw build "$map16" -o "$work/map16.lws" --quiet)
td_l=$(t1 $lw reconstruct "$work/map16.lws" -o "$work/map16.lws.tif" --quiet)
exact=no; $lw verify "$map16" "$work/map16.lws" >/dev/null && exact=yes
lws=$(stat -c %s "$work/map16.lws")
printf "%-22s %10d %10d %10d %10d %10d %7s %7s %7s %s\n" terrain_2048x1024 $((2048 * 1024 * 2)) "$j2k" "$ojph" "$jxl" "$lws" \
  "$(ratio "$ojph" "$j2k")" "$(ratio "$jxl" "$j2k")" "$(ratio "$lws" "$j2k")" "$exact,$ok"
times16=("$(printf "%-22s | %6s %6s %6s %6s | %6s %6s %6s %6s" terrain_2048x1024 "$te_j" "$te_h" "$te_x" "$te_l" "$td_j" "$td_h" "$td_x" "$td_l")")
vols=("head_phantom:$head:32:256:256" "mri_300x370x64:$mri:64:300:370")
depth_rows=()
for v in "${vols[@]}"; do
  IFS=: read -r name dir n w h <<<"$v"
  ref_codecs $((w * h * 2)) "$dir"/slice_*.pgm
  read -r j2k ojph jxl ok <<<"$ref"; read -r te_j te_h te_x td_j td_h td_x <<<"$ref_times"
  te_l=$(t1 $lw build "$dir" -o "$work/$name.lws" --quiet)
  exact=no; $lw verify "$dir" "$work/$name.lws" >/dev/null && exact=yes
  lws=$(stat -c %s "$work/$name.lws")
  printf "%-22s %10d %10d %10d %10d %10d %7s %7s %7s %s\n" "$name" $((n * w * h * 2)) "$j2k" "$ojph" "$jxl" "$lws" \
    "$(ratio "$ojph" "$j2k")" "$(ratio "$jxl" "$j2k")" "$(ratio "$lws" "$j2k")" "$exact,$ok"
  times16+=("$(printf "%-22s | %6s %6s %6s %6s | %6s %6s %6s %6s" "$name" "$te_j" "$te_h" "$te_x" "$te_l" "$td_j" "$td_h" "$td_x" \
    "$(for ((z = 0; z < n; z++)); do t1 $lw reconstruct "$work/$name.lws" --slice $z -o "$work/slice.tif" --quiet; done | sum)")")
  for dz in haar:1 haar:2 haar:3 bior2.2:2; do
    f=${dz%%:*}; L=${dz##*:}
    out=$work/$name.z$L.$f.lws
    tb=$(t1 $lw build "$dir" -o "$out" --depthwise "$L" --depthwise-filter "$f" --quiet)
    exact=no; $lw verify "$dir" "$out" >/dev/null && exact=yes
    zb=$(stat -c %s "$out")
    depth_rows+=("$(printf "%-22s %-10s %10d %7s %7s %6s %6s %s" "$name" "$f,L=$L" "$zb" "$(ratio "$zb" "$j2k")" "$(ratio "$zb" "$lws")" "$tb" "$te_l" "$exact")")
  done
done
echo "== 16-bit times: whole process, one run, s (volumes: the sum over slices; lws decode: reconstruct --slice S of each)"
printf "%-22s | %6s %6s %6s %6s | %6s %6s %6s %6s\n" input "j2k" ojph jxl lws "j2k" ojph jxl lws
printf "%-22s | %27s | %27s\n" "" "encode (lws: build)" "decode (to PGM; lws: TIFF)"
printf "%s\n" "${times16[@]}"

echo "== volumes, depthwise (lenswave build --depthwise L --depthwise-filter F): bytes, ratio to JPEG 2000 and to the per-slice store, build s (depthwise, per slice), exact"
printf "%-22s %-10s %10s %7s %7s %6s %6s %s\n" volume along-z bytes /j2k /lws build b.lws exact
printf "%s\n" "${depth_rows[@]}"

echo "== a slice read, per-slice store against depthwise (haar, L=2), interleaved, median of 5 rounds"
echo "   in process (lenswave bench store: whole slice from cold = context at level 0; a 256x256 window 3 levels up from cold)"
echo "   and as whole processes (10 x lenswave reconstruct --slice S to TIFF); slice S = the middle one"
field() { sed "s/.*\"$1\": \([0-9.]*\).*/\1/"; }
for v in "${vols[@]}"; do
  IFS=: read -r name dir n w h <<<"$v"
  S=$((n / 2 + 1))
  a=$work/$name.lws; b=$work/$name.z2.haar.lws
  sa=(); sb=(); wa=(); wb=(); pa=(); pb=()
  for i in 1 2 3 4 5; do
    for which in a b; do
      st=${!which}
      j0=$($lw bench store "$st" --context-level 0 --levels 0 --size 32 --slice $S --windows 5)
      j3=$($lw bench store "$st" --context-level 3 --levels 3 --size 32 --slice $S --windows 20)
      p=$(t1 bash -c "for i in 1 2 3 4 5 6 7 8 9 10; do $lw reconstruct $st --slice $S -o $work/slice.tif --quiet || exit 1; done")
      if [ $which = a ]; then sa+=("$(echo "$j0" | field context_ms)"); wa+=("$(echo "$j3" | field roi_ms)"); pa+=("$p")
      else sb+=("$(echo "$j0" | field context_ms)"); wb+=("$(echo "$j3" | field roi_ms)"); pb+=("$p"); fi
    done
  done
  ma=$(printf "%s\n" "${sa[@]}" | median); mb=$(printf "%s\n" "${sb[@]}" | median)
  na=$(printf "%s\n" "${wa[@]}" | median); nb=$(printf "%s\n" "${wb[@]}" | median)
  qa=$(printf "%s\n" "${pa[@]}" | median); qb=$(printf "%s\n" "${pb[@]}" | median)
  tw=$(echo "$j3" | field tiles_per_window)
  echo "$name slice $S: whole slice $ma ms per-slice, $mb ms depthwise ($(ratio "$mb" "$ma")x); window $na ms, $nb ms ($(ratio "$nb" "$na")x, $tw tiles a window depthwise); 10 reconstruct processes $qa s, $qb s ($(ratio "$qb" "$qa")x)"
done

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
