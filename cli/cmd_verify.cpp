// `lenswave verify`: reconstructs every slice of a store and compares it
// with the input it was built from.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli/commands.h"
#include "common/io_error.h"
#include "io/gdal_slice_source.h"
#include "io/slice_source.h"
#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"

namespace lw::cli {

void add_verify(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "verify", "Reconstruct every slice of STORE and compare it with INPUT; non-zero exit on any mismatch");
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
    const SliceInfo& info = source->info();
    const PixelType type = info.pixel_type;
    bool mismatch = false;
    for (int p = 0; p < store->parts(); ++p) {
      const PartHeader& h = store->header(p);
      if (h.slice >= source->count())
        throw IoError(store_path, "slice " + std::to_string(h.slice) + " is beyond the input's " +
                                      std::to_string(source->count()) + " slices");
      if (h.original_width != info.width || h.original_height != info.height)
        throw IoError(store_path, "was built from images of another size than " + source->name(h.slice));
      const Image back = reconstruct_level(*store, p, 0);
      auto rows = source->open(h.slice);
      const int W = info.width, C = static_cast<int>(info.channels.size());
      std::vector<float> row(static_cast<size_t>(W) * C);
      double worst = 0, scale = 0, diff2 = 0, want2 = 0;
      for (int y = 0; y < info.height; ++y) {
        rows->next(row.data());
        for (int c = 0; c < C; ++c)
          for (int x = 0; x < W; ++x) {
            const double want = row[static_cast<size_t>(c) * W + x];
            double got = back.plane(c)[static_cast<size_t>(y) * W + x];
            if (is_integer(type)) got = std::clamp(std::nearbyint(got), pixel_type_min(type), pixel_type_max(type));
            if (std::isfinite(want)) {
              worst = std::max(worst, std::fabs(got - want));
              scale = std::max(scale, std::fabs(want));
              diff2 += (got - want) * (got - want);
              want2 += want * want;
            }
          }
      }
      const double rel_l2 = want2 > 0 ? std::sqrt(diff2 / want2) : 0;
      if (!h.lossy.empty()) {  // made by 'compress': report, the loss was asked for
        std::printf("slice %d: relative L2 error %.3f%%, max abs error %g  (lossy store: %s; %s)\n", h.slice,
                    100 * rel_l2, worst, h.lossy.c_str(), source->name(h.slice).c_str());
        continue;
      }
      // Integer data must come back exactly; float data to float32 rounding.
      const bool ok = is_integer(type) ? worst == 0 : worst <= 1e-5 * std::max(1.0, scale);
      mismatch = mismatch || !ok;
      std::printf("slice %d: max abs error %g%s  (%s)\n", h.slice, worst, ok ? "" : "  MISMATCH",
                  source->name(h.slice).c_str());
    }
    if (mismatch) throw IoError(store_path, "does not reproduce its input (see the slices marked MISMATCH)");
  });
}

}  // namespace lw::cli
