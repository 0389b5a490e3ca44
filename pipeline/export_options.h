// Options shared by the exports of a store to formats other tools read
// (`lenswave export`): the Cloud Optimized GeoTIFF writer (pipeline/export_cog.h)
// and the OME-Zarr writer (pipeline/export_zarr.h).
#pragma once
#include <functional>
#include <string>

namespace lw {

struct ExportOptions {
  int slice = -1;  // the dataset slice to export; -1: all of them
  // Called now and then with the fraction of the work done, 0..1.
  std::function<void(double)> progress;
  int threads = 0;  // 0: all cores
  // COG: the compression of the tiles ("DEFLATE", "LZW", "ZSTD", "NONE"),
  // and their size in pixels.
  std::string compression = "DEFLATE";
  int tile_size = 256;
};

}  // namespace lw
