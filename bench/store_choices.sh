#!/usr/bin/env bash
# Which filter set and colour transform make the smallest compact store:
# bytes of every (filter, colour transform) pair on the photographs of
# bench/store_vs_jpeg2000.sh (run that first), one run.
#   usage: bench/store_choices.sh [WORK folder]     (default bench/out/store)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-bench/out/store}
lw=${LW:-build/cli/lenswave}
imgs=(samples/astronaut.png "$work"/BytheWater.png "$work"/ColdRipple.png "$work"/ColorfulCups.png "$work"/DarkestHour.png)
printf "%-22s %-8s" filter color
for img in "${imgs[@]}"; do printf " %12s" "$(basename "$img" .png | cut -c1-12)"; done
printf " %12s\n" total
for f in short-quadratic bior2.2 linear haar cubic-inverse-powers bior3.3 d4; do
  for c in rct ycocg-r none; do
    printf "%-22s %-8s" "$f" "$c"
    total=0
    for img in "${imgs[@]}"; do
      $lw build "$img" -o "$work/choice.lws" --filter "$f" --color "$c" --quiet
      n=$(stat -c %s "$work/choice.lws")
      total=$((total + n))
      printf " %12d" "$n"
    done
    printf " %12d\n" "$total"
  done
done
