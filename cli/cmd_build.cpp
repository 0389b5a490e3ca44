#include <cmath>
#include <cstdio>

#include "cli/commands.h"
#include "cli/progress.h"
#include "common/atomic_file.h"
#include "common/io_error.h"
#include "io/gdal_slice_source.h"
#include "pipeline/store_build.h"

namespace lw::cli {

void add_build(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "build",
      "Build the balanced wavelet transform store of an image, a slice stack or a time-lapse.\n"
      "INPUT: an image (any format OpenImageIO reads), a folder of slices, a glob ('s*.png', quoted), a list of\n"
      "files (natural order: slice2 before slice10), a multi-page TIFF, a NIfTI .nii/.nii.gz, a raw file with --raw, or\n"
      "a GDAL dataset, read by windows: a VRT mosaic (gdalbuildvrt) of any number of tiles, a COG, JPEG 2000 (.jp2),\n"
      "NetCDF/HDF (NETCDF:\"f.nc\":var, HDF5:\"f.h5\"://path), GTIFF_DIR:N:f.tif; its georeferencing and CRS are kept.");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto raw = std::make_shared<std::string>();
  auto band = std::make_shared<std::string>();
  auto slices = std::make_shared<std::string>();
  auto o = std::make_shared<StoreBuildOptions>();
  // The words for what is written, parsed in the callback (CLI11 has checked them).
  auto codec = std::make_shared<std::string>(), transform = std::make_shared<std::string>(),
       color = std::make_shared<std::string>();
  auto fit = std::make_shared<std::string>("pad"), layout = std::make_shared<std::string>("balanced"),
       compression = std::make_shared<std::string>("zip");
  auto stats = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  auto spacing = std::make_shared<std::string>();
  cmd->add_option("INPUT", *inputs, "Image(s), folder, glob, multi-page TIFF, NIfTI or raw file")->required();
  cmd->add_option("-o,--output", *out,
                  "Output store: .lws (compact: reversible integer transform for 8/16-bit input, coded tiles) or .exr "
                  "(float32 OpenEXR, readable by exrinfo/oiiotool); one tiled part per slice")
      ->required();
  cmd->add_option("--codec", *codec, "lw (the compact store) or exr (float32 OpenEXR); default: from the extension")
      ->check(CLI::IsMember({"lw", "exr"}));
  cmd->add_option("--transform", *transform,
                  "integer (reversible lifting, exact at any depth; default for 8/16-bit input in a .lws store) or "
                  "float (the filter bank in float32)")
      ->check(CLI::IsMember({"integer", "float"}));
  cmd->add_option("--color", *color,
                  "Reversible colour transform of RGB(A) before the integer transform: rct (JPEG 2000's, default), "
                  "ycocg-r, or none")
      ->check(CLI::IsMember({"rct", "ycocg-r", "none"}));
  cmd->add_option("--filter", o->build.filter,
                  "Filter set (see 'lenswave filters'); default bior2.2 (JPEG 2000's 5/3) for the integer transform, "
                  "short-quadratic (the seed's) for the float one");
  cmd->add_option("--levels", o->build.levels,
                  "Decomposition levels; default: deepest that keeps the coarse image >= 16 px (and, in the float "
                  "transform, integer data exact)")
      ->check(CLI::Range(1, 30));
  cmd->add_option("--fit", *fit,
                  "pad: pad losslessly to m*2^L and crop back (default, streams); resample: resize to m*2^L as the seed")
      ->check(CLI::IsMember({"pad", "resample"}));
  cmd->add_option("--layout", *layout, "balanced (the seed's Figure 1, default), standard or nonstandard")
      ->check(CLI::IsMember({"balanced", "standard", "nonstandard"}));
  cmd->add_option("--tile-size", o->build.tile_size, "Tile size in samples (default 64)")->check(CLI::Range(8, 4096));
  cmd->add_option("--compression", *compression, "OpenEXR stores: zip (default), zips, piz or none")
      ->check(CLI::IsMember({"zip", "zips", "piz", "none"}));
  cmd->add_option("--raw", *raw, "Read INPUT as a raw volume: WxHxD:uint8|uint16|float32[:le|be]");
  cmd->add_option("--band", *band,
                  "Bands to keep, 1-based, in this order (--band 3,2,1: a many-band scene's true colour); read with GDAL");
  cmd->add_option("--slices", *slices, "Build only slices A-B (0-based, inclusive) into their own file; join with 'merge'");
  cmd->add_option("--threads", o->build.threads, "Slices built at once (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--spacing", *spacing, "Voxel size X,Y,Z to record (default: from NIfTI, else 1,1,1)");
  cmd->add_option("--depthwise", o->depthwise_levels,
                  "Also transform along z, reversibly, over groups of 2^L slices (a stack into a .lws store, format 4: "
                  "smaller for correlated slices; a slice read decodes its group's tiles it needs)")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--depthwise-context", o->depthwise_context,
                  "With --depthwise: transform along z only the level-D context (the coarse image and the details "
                  "coarser than level D), the finer details per slice (default 0: everything)")
      ->check(CLI::Range(0, 30));
  cmd->add_option("--depthwise-filter", o->depthwise_filter,
                  "Filter set along z for --depthwise (default haar: a slice read decodes L + 1 parts)");
  cmd->add_flag("--allow-nonfinite", o->allow_nonfinite, "Store NaN/Inf pixels instead of refusing the input");
  cmd->add_flag("--stats", *stats, "Print time and throughput when done");
  cmd->add_flag("-q,--quiet", *quiet, "No progress bar");
  cmd->callback([=] {
    RawSpec spec;
    if (!raw->empty()) {
      try {
        spec = parse_raw_spec(*raw);
      } catch (const std::invalid_argument& e) {
        throw IoError((*inputs)[0], e.what());
      }
    }
    if (!slices->empty()) {
      try {
        parse_slice_range(*slices, &o->first_slice, &o->last_slice);
      } catch (const std::invalid_argument& e) {
        throw IoError(*out, e.what());
      }
    }
    std::vector<int> bands;
    if (!band->empty()) {
      try {
        bands = parse_band_list(*band);
      } catch (const std::invalid_argument& e) {
        throw IoError((*inputs)[0], e.what());
      }
    }
    const auto source = open_slices(*inputs, raw->empty() ? nullptr : &spec, bands);
    std::vector<std::string> files = *inputs;
    for (int i = 0; i < source->count(); ++i) files.push_back(source->name(i));
    refuse_output_over_input(*out, files);
    ProgressBar check("check", *quiet), build("build", *quiet);
    StoreBuildOptions opts = *o;
    opts.build.fit = parse_fit(*fit);
    opts.build.layout = parse_layout(*layout);
    parse_store_choices(*compression, *codec, *transform, *color, *out, &opts);
    if (!spacing->empty()) {
      char tail = 0;
      if (std::sscanf(spacing->c_str(), "%f,%f,%f%c", &opts.spacing[0], &opts.spacing[1], &opts.spacing[2], &tail) != 3 ||
          !(opts.spacing[0] > 0 && opts.spacing[1] > 0 && opts.spacing[2] > 0) || !std::isfinite(opts.spacing[0]) ||
          !std::isfinite(opts.spacing[1]) || !std::isfinite(opts.spacing[2]))
        throw IoError(*out, "--spacing wants X,Y,Z (three positive numbers), got '" + *spacing + "'");
    }
    opts.progress = [&](int phase, long long done, long long total) {
      if (phase == 1) check.finish();
      (phase == 0 ? check : build).update(done, total);
    };
    const StoreBuildStats st = build_store(*source, *out, opts);
    check.finish();
    build.finish();
    if (*stats)
      std::fprintf(stderr, "%s: %d slice(s) of %dx%d, %d levels, %.1f MPix in %.2f s: %.1f MPix/s\n", out->c_str(),
                   st.slices, source->info().width, source->info().height, st.levels, st.megapixels, st.seconds,
                   st.megapixels / st.seconds);
  });
}

}  // namespace lw::cli
