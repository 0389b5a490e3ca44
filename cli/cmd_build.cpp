#include <cstdio>

#include "cli/commands.h"
#include "io/image_io.h"
#include "io/transform_jobs.h"

namespace lw::cli {

void add_build(CLI::App& app) {
  auto* cmd = app.add_subcommand("build", "Build the balanced wavelet transform of an image into an OpenEXR file");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto opt = std::make_shared<BuildOptions>();
  cmd->add_option("IN", *in, "Input image (any format OpenImageIO reads; 8/16-bit or float; gray, RGB or RGBA)")
      ->required();
  cmd->add_option("-o,--output", *out, "Output transform (.exr)")->required();
  cmd->add_option("--filter", opt->filter, "Filter set (see 'lenswave filters'); default short-quadratic");
  cmd->add_option("--levels", opt->levels,
                  "Decomposition levels; default: deepest that keeps the coarse image >= 16 px and integer data exact");
  cmd->add_option("--fit", opt->fit, "pad: pad losslessly to m*2^L and crop back (default); resample: resize to m*2^L as the seed does")
      ->check(CLI::IsMember({"pad", "resample"}));
  cmd->add_option("--layout", opt->layout, "balanced (the seed's Figure 1, default), standard or nonstandard (the primer's)")
      ->check(CLI::IsMember({"balanced", "standard", "nonstandard"}));
  cmd->add_option("--tile-size", opt->tile_size, "OpenEXR tile size (default 64)")->check(CLI::Range(8, 4096));
  cmd->add_option("--threads", opt->threads, "Threads (default: all cores)");
  cmd->callback([=] {
    const Image img = read_image(*in);
    const TransformData t = build_transform(img, *opt, *in);
    write_transform(*out, t);
    std::fprintf(stderr, "%s: %dx%d %s, %d channel(s), filter %s, %d levels -> %s (%dx%d)\n", in->c_str(), img.width,
                 img.height, pixel_type_name(img.pixel_type), img.channels(), t.header.filter.c_str(), t.header.levels,
                 out->c_str(), t.header.padded_width, t.header.padded_height);
  });
}

}  // namespace lw::cli
