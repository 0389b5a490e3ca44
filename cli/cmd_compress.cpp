// `lenswave compress`: a lossy store with small coefficients zeroed.
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "cli/commands.h"
#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/store_compress.h"
#include "store/part_header.h"

namespace lw::cli {

void add_compress(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "compress",
      "Write a lossy copy of STORE with its smallest wavelet coefficients zeroed (the primer's L2 compression).\n"
      "Magnitudes are weighed by the L2 norm of each band's synthesis function so they compare across levels;\n"
      "the coarse image is always kept. --l2-error searches, per slice, for the threshold that meets the relative\n"
      "L2 error measured on the reconstruction. 'lenswave verify INPUT OUT' reports the error against the input.");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto pct = std::make_shared<double>(-1);
  auto keep = std::make_shared<double>(-1);
  auto compression = std::make_shared<std::string>();
  cmd->add_option("STORE", *in, "Store (.lws or .exr) made by 'lenswave build'")->required();
  cmd->add_option("-o,--output", *out, "The lossy store")->required();
  auto* e = cmd->add_option("--l2-error", *pct, "Relative L2 error to meet, in percent (e.g. 5)")
                ->check(finite_range(0.0, 100.0));
  auto* k = cmd->add_option("--keep", *keep, "Fraction of coefficients to keep (e.g. 0.1)")->check(finite_range(0.0, 1.0));
  e->excludes(k);
  cmd->add_option("--compression", *compression, "EXR compression of the output (default: as the input)")
      ->check(CLI::IsMember({"zip", "zips", "piz", "none"}));
  cmd->callback([=] {
    if (*pct < 0 && *keep < 0) throw IoError(*in, "give --l2-error PCT or --keep FRACTION");
    refuse_output_over_input(*out, {*in});
    CompressOptions o;
    o.l2_error = *pct >= 0 ? *pct / 100 : -1;
    o.keep = *keep;
    o.compression = *compression;
    std::vector<CompressedSlice> stats;
    try {
      stats = compress_store(*in, *out, o);
    } catch (const std::invalid_argument& err) {
      throw IoError(*in, err.what());
    }
    long long kept = 0, total = 0;
    double worst = 0;
    for (const CompressedSlice& s : stats) {
      std::printf("slice %d: kept %lld of %lld coefficients (%.2f%%), relative L2 error %.3f%%\n", s.slice, s.kept,
                  s.total, 100.0 * s.kept / s.total, 100 * s.relative_l2_error);
      kept += s.kept;
      total += s.total;
      worst = std::max(worst, s.relative_l2_error);
    }
    const auto a = std::filesystem::file_size(*in), b = std::filesystem::file_size(*out);
    std::printf("{\"kept_fraction\": %.6f, \"max_relative_l2_error\": %.6f, \"input_bytes\": %llu, \"output_bytes\": %llu}\n",
                static_cast<double>(kept) / total, worst, static_cast<unsigned long long>(a),
                static_cast<unsigned long long>(b));
  });
}

}  // namespace lw::cli
