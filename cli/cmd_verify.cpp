// `lenswave verify`: reconstructs every slice of a store and compares it
// with the input it was built from, band of rows by band of rows
// (pipeline/store_verify.h), stopping at the first slice that differs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "common/io_error.h"
#include "io/gdal_slice_source.h"
#include "io/slice_source.h"
#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/reconstruct_bands.h"
#include "pipeline/store_verify.h"
#include "pipeline/transform_build.h"

namespace lw::cli {

void add_verify(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "verify", "Reconstruct every slice of STORE and compare it with INPUT; non-zero exit on any mismatch");
  add_request_flags(cmd);
  auto args = std::make_shared<std::vector<std::string>>();
  auto raw = std::make_shared<std::string>();
  cmd->add_option("INPUT... STORE", *args, "The input(s) as given to 'build', then the store")->required()->expected(2, -1);
  cmd->add_option("--raw", *raw, "The input is a raw volume: WxHxD:uint8|uint16|float32[:le|be]");
  auto band = std::make_shared<std::string>();
  cmd->add_option("--band", *band, "The bands given to 'build --band' (1-based: 3,2,1)");
  cmd->callback([=] {
    const std::string store_path = args->back();
    const std::vector<std::string> inputs(args->begin(), args->end() - 1);
    RawSpec spec;
    if (!raw->empty()) {
      try {
        spec = parse_raw_spec(*raw);
      } catch (const std::invalid_argument& e) {
        throw IoError(inputs[0], e.what());
      }
    }
    std::vector<int> bands;
    if (!band->empty()) {
      try {
        bands = parse_band_list(*band);
      } catch (const std::invalid_argument& e) {
        throw IoError(inputs[0], e.what());
      }
    }
    const auto source = open_slices(inputs, raw->empty() ? nullptr : &spec, bands);
    const auto store = open_store(store_path);
    // A tile cache sized for bands (the parts of a store share their geometry).
    if (store->parts() > 0)
      store->cache().set_byte_budget(band_cache_bytes(store->header(0), 0, default_band_rows(store->header(0), 0)));
    const SliceInfo& info = source->info();
    const PixelType type = info.pixel_type;
    for (int p = 0; p < store->parts(); ++p) {
      const PartHeader& h = store->header(p);
      if (h.slice >= source->count())
        throw IoError(store_path, "slice " + std::to_string(h.slice) + " is beyond the input's " +
                                      std::to_string(source->count()) + " slices");
      if (h.original_width != info.width || h.original_height != info.height)
        throw IoError(store_path, "was built from images of another size than " + source->name(h.slice));
      auto rows = source->open(h.slice);
      // Stores made by 'compress', and resampled builds (--fit resample
      // resizes, and resizes back): the loss was asked for, so report it.
      const std::string loss = !h.lossy.empty() ? h.lossy
                               : h.fit == Fit::kResample
                                   ? "resampled to " + std::to_string(h.padded_width) + "x" +
                                         std::to_string(h.padded_height) + " by --fit resample"
                                   : "";
      const bool lossy = !loss.empty();
      SliceCheck k;
      try {
        k = check_slice(*store, p, *rows, type, !lossy);
      } catch (const std::bad_alloc&) {
        throw IoError(store_path, out_of_memory_reason(h, 0, 0));
      }
      const double worst = k.worst, scale = k.scale;
      const double rel_l2 = k.rel_l2;
      if (lossy) {
        std::printf("slice %d: relative L2 error %.3f%%, max abs error %g  (lossy store: %s; %s)\n", h.slice,
                    100 * rel_l2, worst, loss.c_str(), source->name(h.slice).c_str());
        continue;
      }
      // Integer data must come back exactly; float data to float32 rounding.
      const bool ok = is_integer(type) ? worst == 0 : worst <= 1e-5 * std::max(1.0, scale);
      if (ok) {
        std::printf("slice %d: max abs error %g  (%s)\n", h.slice, worst, source->name(h.slice).c_str());
        continue;
      }
      // The pixel: integer data's first difference (the check stopped
      // there), float data's largest.
      char where[200];
      std::snprintf(where, sizeof where, "pixel (%d, %d) channel %s: %g in the store, %g in the input", k.x, k.y,
                    h.channels[k.channel].c_str(), k.got, k.want);
      std::printf("slice %d: %s at %s  MISMATCH  (%s)\n", h.slice, k.stopped ? "first difference" : "max abs error",
                  where, source->name(h.slice).c_str());
      std::fflush(stdout);
      throw IoError(store_path, "does not reproduce its input: slice " + std::to_string(h.slice) + " differs at " +
                                    where + " (" + source->name(h.slice) + ")");
    }
  });
}

}  // namespace lw::cli
