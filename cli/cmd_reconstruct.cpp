#include "cli/commands.h"
#include "io/image_io.h"
#include "io/io_error.h"
#include "io/transform_jobs.h"

namespace lw::cli {

void add_reconstruct(CLI::App& app) {
  auto* cmd = app.add_subcommand("reconstruct", "Write the approximation of a transform at one level");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto level = std::make_shared<int>(0);
  auto threads = std::make_shared<int>(0);
  cmd->add_option("IN", *in, "Transform (.exr) made by 'lenswave build'")->required();
  cmd->add_option("-o,--output", *out,
                  "Output image: level 0 in the original pixel type (any format), other levels as float32 (.exr or .tif)")
      ->required();
  cmd->add_option("--level", *level, "Level K: 0 = original size (default), L = the coarse image");
  cmd->add_option("--threads", *threads, "Threads (default: all cores)");
  cmd->callback([=] {
    const TransformData t = read_transform(*in);
    const Image img = reconstruct_level(t, *level, *threads, *in);
    const PixelType type = *level == 0 ? img.pixel_type : PixelType::kFloat;
    write_image(*out, img, type);
  });
}

}  // namespace lw::cli
