#!/usr/bin/env bash
# GDAL inputs and the COG export at size: a VRT mosaic of 4x4 GeoTIFF tiles
# (the bundled photograph scaled to N x N, RGB) built into a store, beside
# the same from the mosaicked GeoTIFF, then exported as a COG and validated.
# Prints wall time and peak memory (GNU time) of each step.
# Usage: bench/gdal_vrt_cog.sh [N=8192] [build dir=build]
set -euo pipefail
n=${1:-8192}
bin=$(cd "$(dirname "$0")/.." && pwd)/${2:-build}/cli/lenswave
src=$(cd "$(dirname "$0")/.." && pwd)/samples/astronaut.png
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
gdal_translate -q -outsize "$n" "$n" -r bilinear -a_srs EPSG:32633 -a_ullr 500000 4650000 $((500000 + n)) $((4650000 - n)) \
  -co TILED=YES "$src" mosaic.tif 2>/dev/null
t=$((n / 4))
for i in 0 1 2 3; do
  for j in 0 1 2 3; do
    gdal_translate -q -srcwin $((i * t)) $((j * t)) $t $t -co TILED=YES mosaic.tif "tile_${i}_${j}.tif"
  done
done
gdalbuildvrt -q mosaic.vrt tile_*.tif
measure() {  # label, command...
  local label=$1
  shift
  /usr/bin/time -f "%e %M" -o time.txt "$@" >/dev/null 2>&1
  read -r wall kib <time.txt
  printf '%-28s %7.2f s  %7.1f MiB\n' "$label" "$wall" "$(echo "$kib / 1024" | bc -l)"
}
echo "${n}x${n} RGB uint8, 16 tiles of ${t}x${t}"
measure "build mosaic.tif" "$bin" build mosaic.tif -o tif.lws --quiet
measure "build mosaic.vrt" "$bin" build mosaic.vrt -o vrt.lws --quiet
strip() { "$bin" info --json "$1" | sed -E "s/\"(file|bytes)\": [^,]*, //"; }
cmp <(strip tif.lws) <(strip vrt.lws) && echo "same header (but the file name and size)"
measure "export vrt.lws -o cog.tif" "$bin" export vrt.lws -o cog.tif --quiet
/usr/bin/python3 -m osgeo_utils.samples.validate_cloud_optimized_geotiff cog.tif | head -1
gdalinfo cog.tif | grep -m1 Overviews
ls -l tif.lws cog.tif | awk '{print $5, $9}'
