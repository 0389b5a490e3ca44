#!/usr/bin/env bash
# CPU time beside wall time for issue 21's whole-process commands, this
# build against another (BASE_BUILD, say main's), interleaved round by
# round: on a shared, overloaded machine wall time mostly measures the
# other users, while user + system time measures the work the command
# did. Medians of ROUNDS rounds, and this build's ratio to the base's.
#   usage: bench/cpu_vs_base.sh WORK BASE_BUILD
# WORK holds mosaic.ppm and photo_4096x2048.png (bench/store_vs_jpeg2000.sh
# makes them). The stores of both builds must be byte-identical (checked).
set -euo pipefail
cd "$(dirname "$0")/.."
work=$1
base=$2
rounds=${ROUNDS:-5}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$base/cli/lenswave" build "$work/mosaic.ppm" -o "$out/m.lws" --quiet
# "wall cpu peak_KiB" of one whole process.
timed() { /usr/bin/time -f "%e %U %S %M" "$@" 2>&1 >/dev/null | tail -n 1 | awk '{print $1, $2 + $3, $4}'; }
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
declare -A wall cpu peak
cases=("build ppm" "build png" "reconstruct exr" "reconstruct tif")
for ((r = 0; r < rounds; r++)); do
  for b in "$base" build; do
    lw=$b/cli/lenswave
    tag=this
    [ "$b" = "$base" ] && tag=base
    for c in "${cases[@]}"; do
      case $c in
        "build ppm") cmd=("$lw" build "$work/mosaic.ppm" -o "$out/b_$r.lws" --quiet) ;;
        "build png") cmd=("$lw" build "$work/photo_4096x2048.png" -o "$out/p_$tag.lws" --quiet) ;;
        "reconstruct exr") cmd=("$lw" reconstruct "$out/m.lws" -o "$out/x_$tag.exr") ;;
        "reconstruct tif") cmd=("$lw" reconstruct "$out/m.lws" -o "$out/x_$tag.tif") ;;
      esac
      read -r w u k < <(timed "${cmd[@]}")
      wall[$tag $c]+="$w"$'\n'; cpu[$tag $c]+="$u"$'\n'; peak[$tag $c]+="$k"$'\n'
    done
  done
done
cmp -s "$out/p_base.lws" "$out/p_this.lws" || { echo "the PNG stores differ" >&2; exit 1; }
for e in exr tif; do cmp -s "$out/x_base.$e" "$out/x_this.$e" || { echo "the .$e outputs differ" >&2; exit 1; }; done
echo "== median of $rounds interleaved rounds, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg); stores and outputs identical"
printf '%-18s %22s %22s %16s\n' "" "wall s (base -> this)" "CPU s (base -> this)" "peak MiB"
for c in "${cases[@]}"; do
  bw=$(printf '%s' "${wall[base $c]}" | median); nw=$(printf '%s' "${wall[this $c]}" | median)
  bc=$(printf '%s' "${cpu[base $c]}" | median); nc=$(printf '%s' "${cpu[this $c]}" | median)
  bk=$(printf '%s' "${peak[base $c]}" | median); nk=$(printf '%s' "${peak[this $c]}" | median)
  printf '%-18s %6s -> %5s (%4.2fx) %6.2f -> %5.2f (%4.2fx) %5.0f -> %4.0f\n' "$c" "$bw" "$nw" "$(awk -v a="$nw" -v b="$bw" 'BEGIN {print a / b}')" \
    "$bc" "$nc" "$(awk -v a="$nc" -v b="$bc" 'BEGIN {print a / b}')" "$(awk -v k="$bk" 'BEGIN {print k / 1024}')" "$(awk -v k="$nk" 'BEGIN {print k / 1024}')"
done
