// lenswave export STORE -o out.tif|out.zarr: a store as files other tools
// read, chosen by the output's extension.
#include <cmath>

#include "cli/commands.h"
#include "cli/progress.h"
#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/export_cog.h"
#include "pipeline/export_options.h"
#include "pipeline/reconstruct.h"
#include "pipeline/reconstruct_bands.h"
#include "pipeline/export_zarr.h"
#include "store/store.h"

namespace lw::cli {

void add_export(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "export",
      "Write a store as files other tools read, streaming:\n"
      "  out.tif   a Cloud Optimized GeoTIFF (QGIS, GDAL, rasterio): the full image in the input's sample type, the\n"
      "            store's levels 1..L (its own approximations, not resampled) as the overviews, georeferenced as the\n"
      "            store is. Overview k's sample i stands for base pixels [i*2^k, (i+1)*2^k); the filter's sample\n"
      "            phase (bior2.2: +0.5, -0.5, +1.5 base pixels at levels 1-3) is not carried: GeoTIFF overviews\n"
      "            have no transform of their own. Integer stores round and clamp the overviews to their type.\n"
      "  out.zarr  OME-Zarr (napari, QuPath, Neuroglancer): the levels as its multiscales.");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto o = std::make_shared<ExportOptions>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("STORE", *in, "Store (.lws or .exr) made by 'lenswave build'")->required();
  cmd->add_option("-o,--output", *out, "Output: .tif (Cloud Optimized GeoTIFF) or .zarr (OME-Zarr)")->required();
  cmd->add_option("--slice", o->slice,
                  "Slice (or time step) to export, 0-based; default: all (a GeoTIFF holds one, so a one-slice store)")
      ->check(CLI::Range(0, 1 << 30));
  cmd->add_option("--compression", o->compression, "COG tile compression: DEFLATE (default), LZW, ZSTD or NONE")
      ->check(CLI::IsMember({"DEFLATE", "LZW", "ZSTD", "NONE"}, CLI::ignore_case))
      ->transform([](std::string s) {
        for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        return s;
      });
  cmd->add_option("--tile-size", o->tile_size, "COG tile size in pixels, a multiple of 16 (default 256)")
      ->check(CLI::Range(16, 4096));
  cmd->add_flag("-q,--quiet", *quiet, "No progress bar");
  cmd->callback([=] {
    refuse_output_over_input(*out, {*in});
    std::string target = *out;
    while (target.size() > 1 && target.back() == '/') target.pop_back();
    const std::string ext = lower_extension(target);
    if (ext != "tif" && ext != "tiff" && ext != "zarr")
      throw IoError(*out, "the output's extension says what is written: .tif (Cloud Optimized GeoTIFF) or .zarr (OME-Zarr)");
    if (o->tile_size % 16 != 0) throw IoError(*out, "--tile-size must be a multiple of 16, got " + std::to_string(o->tile_size));
    const auto store = open_store(*in);
    // A tile cache sized for the bands the export reconstructs (bounded memory).
    if (store->parts() > 0 && ext != "zarr")
      store->cache().set_byte_budget(band_cache_bytes(store->header(0), 0, cog_band_rows(store->header(0), *o)));
    if (o->slice >= 0) part_of_slice(*store, o->slice);  // a slice the store lacks fails before any work
    ProgressBar bar("export", *quiet);
    const PartHeader& h = store->header(0);
    // The bar counts pixels of every level (about 4/3 of the full image's).
    const long long total = std::llround(h.original_width * static_cast<double>(h.original_height) * 4 / 3);
    ExportOptions opts = *o;
    opts.progress = [&](double f) { bar.update(std::llround(f * total), total); };
    if (ext == "zarr") {
      export_ome_zarr(*store, target, opts);
    } else {
      export_cog(*store, *out, opts);
    }
    bar.finish();
  });
}

}  // namespace lw::cli
