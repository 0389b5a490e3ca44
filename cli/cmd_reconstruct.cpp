#include "cli/commands.h"
#include "cli/request_flags.h"
#include "common/atomic_file.h"
#include "common/georef.h"
#include "io/image_io.h"
#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"

namespace lw::cli {

void add_reconstruct(CLI::App& app) {
  auto* cmd = app.add_subcommand("reconstruct", "Write the approximation of one slice of a store at one level");
  add_request_flags(cmd);
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto level = std::make_shared<int>(0);
  auto slice = std::make_shared<int>(0);
  cmd->add_option("STORE", *in, "Store (.exr) made by 'lenswave build'")->required();
  cmd->add_option("-o,--output", *out,
                  "Output image: level 0 in the original pixel type (any format), other levels as float32 (.exr or .tif)")
      ->required();
  cmd->add_option("--level", *level, "Level K: 0 = original size (default), L = the coarse image");
  cmd->add_option("--slice", *slice, "Slice (or time step) index, 0-based (default 0)");
  cmd->callback([=] {
    refuse_output_over_input(*out, {*in});
    const auto store = open_store(*in);
    const int part = part_of_slice(*store, *slice);
    const Image img = reconstruct_level(*store, part, *level);
    const PartHeader& h = store->header(part);
    const GeoReference geo = level_window_georef(h.geo, level_sampling(h, *level));
    write_image(*out, img, *level == 0 ? img.pixel_type : PixelType::kFloat, h.geo.valid ? &geo : nullptr);
  });
}

}  // namespace lw::cli
