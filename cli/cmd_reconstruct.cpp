// `lenswave reconstruct`: one level of one slice of a store to an image
// file, band of rows by band of rows (pipeline/reconstruct_bands.h into
// io/image_band_writer.h), so that memory stays bounded whatever the size.
#include <new>

#include "cli/commands.h"
#include "cli/progress.h"
#include "cli/request_flags.h"
#include "common/atomic_file.h"
#include "common/georef.h"
#include "common/io_error.h"
#include "io/image_band_writer.h"
#include "pipeline/reconstruct.h"
#include "pipeline/reconstruct_bands.h"
#include "pipeline/transform_build.h"
#include "store/store.h"

namespace lw::cli {

void add_reconstruct(CLI::App& app) {
  auto* cmd = app.add_subcommand("reconstruct", "Write the approximation of one slice of a store at one level");
  add_request_flags(cmd);
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto level = std::make_shared<int>(0);
  auto slice = std::make_shared<int>(0);
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("STORE", *in, "Store (.lws or .exr) made by 'lenswave build'")->required();
  cmd->add_option("-o,--output", *out,
                  "Output image: level 0 in the original pixel type (any format), other levels as float32 (.exr or "
                  ".tif). Written by bands of rows: memory does not grow with the image")
      ->required();
  cmd->add_option("--level", *level, "Level K: 0 = original size (default), L = the coarse image");
  cmd->add_option("--slice", *slice, "Slice (or time step) index, 0-based (default 0)");
  cmd->add_flag("-q,--quiet", *quiet, "No progress bar (shown for images over 64 Mpx)");
  cmd->callback([=] {
    refuse_output_over_input(*out, {*in});
    const auto store = open_store(*in);
    const int part = part_of_slice(*store, *slice);
    const PartHeader& h = store->header(part);
    if (*level < 0 || *level > h.levels)
      throw IoError(*in, "level " + std::to_string(*level) + " is outside 0.." + std::to_string(h.levels));
    const int rows = default_band_rows(h, *level);
    try {
      store->cache().set_byte_budget(band_cache_bytes(h, *level, rows));  // a tile cache sized for bands
      const LevelExtent size = reconstructed_extent(h, *level);
      const GeoReference geo = level_window_georef(h.geo, level_sampling(h, *level));
      ImageBandWriter writer(*out, size.width, size.height, h.channels, *level == 0 ? h.pixel_type : PixelType::kFloat,
                             h.geo.valid ? &geo : nullptr);
      const long long total = static_cast<long long>(size.width) * size.height;
      ProgressBar bar("reconstruct", *quiet || total < (64ll << 20));
      reconstruct_level_bands(*store, part, *level, rows, [&](int y0, const Image& band) {
        writer.write(band);
        bar.update(static_cast<long long>(y0 + band.height) * size.width, total);
      });
      writer.commit();
      bar.finish();
    } catch (const std::bad_alloc&) {
      throw IoError(*in, out_of_memory_reason(h, *level, rows));
    }
  });
}

}  // namespace lw::cli
