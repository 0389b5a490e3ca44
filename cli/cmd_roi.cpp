#include <algorithm>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "common/atomic_file.h"
#include "common/georef.h"
#include "io/image_band_writer.h"
#include "io/image_io.h"
#include "common/io_error.h"
#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/reconstruct_bands.h"
#include "pipeline/roi_keep_bands.h"
#include "pipeline/transform_build.h"

namespace lw::cli {

void add_roi(CLI::App& app) {
  auto* cmd = app.add_subcommand("roi", "Reconstruct one query window of the context image, R levels up");
  add_request_flags(cmd);
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto at = std::make_shared<std::string>();
  auto req = std::make_shared<RoiRequest>();
  auto slice = std::make_shared<int>(0);
  auto keep = std::make_shared<double>(1.0);
  cmd->add_option("STORE", *in, "Store (.lws or .exr) made by 'lenswave build'")->required();
  cmd->add_option("--slice", *slice, "Slice (or time step) index, 0-based (default 0)");
  cmd->add_option("--context-level", req->level, "Level D of the context image the window sits on")->required();
  cmd->add_option("--at", *at, "X,Y: the window's top-left corner in level-D samples")->required();
  cmd->add_option("--size", req->width, "Window side in level-D samples (default 32)")->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--levels", req->levels_up, "R: levels to reconstruct (0..D); the result is (size*2^R)^2 at level D-R")
      ->required();
  cmd->add_option("-o,--output", *out, "Output image: float32 .exr or .tif, or any format in the original pixel type")
      ->required();
  cmd->add_option("--keep", *keep,
                  "Use only this fraction of the coefficients the window reads, the largest (band-weighted); default 1")
      ->check(finite_range(0.0, 1.0));
  cmd->callback([=] {
    refuse_output_over_input(*out, {*in});
    RoiRequest r = *req;
    r.height = r.width;
    if (!parse_pair(*at, &r.x, &r.y)) throw IoError(*in, "--at wants X,Y (two integers), got '" + *at + "'");
    const auto store = open_store(*in);
    const int part = part_of_slice(*store, *slice);
    const PartHeader& h = store->header(part);
    // The window's top-left sample of level D - R is (x, y) * 2^R.
    const GeoReference geo = level_window_georef(h.geo, level_sampling(h, r.level - r.levels_up),
                                                 static_cast<long long>(r.x) << r.levels_up,
                                                 static_cast<long long>(r.y) << r.levels_up);
    const PixelType type = format_holds_float(*out) ? PixelType::kFloat : h.pixel_type;
    // A tile cache for bands of about 2 MiB of the result (as the bands
    // are cut), not the default 256 MiB.
    const long long out_width = static_cast<long long>(r.width) << r.levels_up;
    const int out_rows =
        static_cast<int>(std::max<long long>(1, (2ll << 20) / (out_width * static_cast<long long>(h.channels.size()) * 4)));
    if (r.level - r.levels_up >= 0 && r.level <= h.levels)
      store->cache().set_byte_budget(band_cache_bytes(h, r.level - r.levels_up, out_rows));
    // Band by band, so that a large window stays in bounded memory (with
    // --keep, the whole window's threshold is found first, in passes).
    std::unique_ptr<ImageBandWriter> writer;
    reconstruct_roi_keep_bands(*store, part, r, *keep, 0, [&](int, const Image& band) {
      if (!writer)
        writer = std::make_unique<ImageBandWriter>(*out, band.width, r.height << r.levels_up, band.channel_names, type,
                                                   h.geo.valid ? &geo : nullptr);
      writer->write(band);
    });
    writer->commit();
  });
}

}  // namespace lw::cli
