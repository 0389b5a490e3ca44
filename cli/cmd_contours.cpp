// `lenswave contours`: iso-contours of a segmented volume's slices, one per
// slice, for `lenswave tile --stack` (Meyers' input, from data).
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "cli/commands.h"
#include "common/atomic_file.h"
#include "tiling/contour_io.h"
#include "common/io_error.h"
#include "io/slice_source.h"
#include "pipeline/store_build.h"
#include "store/store.h"
#include "pipeline/reconstruct.h"
#include "pipeline/reconstruct_bands.h"
#include "pipeline/transform_build.h"
#include "tiling/iso_contour.h"

namespace lw::cli {
namespace {

// One channel of one slice: its contours, with its pixel size and height.
struct SliceContours {
  std::vector<tiling::Contour> all;
  double scale_x = 1, scale_y = 1, z = 0;
};

}  // namespace

void add_contours(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "contours",
      "Extract one iso-contour per slice (marching squares, the largest component) from images, a slice stack or a\n"
      "Lenswave store, and write them as a stack for 'lenswave tile --stack'. Coordinates are pixels times the\n"
      "input's spacing (x = column, y = row); z is the slice index times the z spacing. Slices the level does not\n"
      "cross are reported and skipped.");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto iso = std::make_shared<double>(0.5);
  auto slices = std::make_shared<std::string>();
  auto channel = std::make_shared<int>(0);
  auto level = std::make_shared<int>(0);
  cmd->add_option("INPUT", *inputs, "Image(s), folder, glob, multi-page TIFF, NIfTI, or a store (.lws or .exr)")->required();
  cmd->add_option("-o,--output", *out, "Contour stack: text (.txt) or JSON (.json)")->required();
  cmd->add_option("--iso", *iso, "Iso level: the region is value >= LEVEL (default 0.5, for 0/1 masks)")
      ->check(finite_range(-3e38, 3e38));
  cmd->add_option("--slices", *slices, "Only slices A-B (0-based, inclusive)");
  cmd->add_option("--channel", *channel, "Channel to contour (default 0)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--level", *level, "Stores: contour the reconstruction at level K (coarser, faster; default 0)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([=] {
    const std::string ext = lower_extension(*out);
    if (ext != "txt" && ext != "json")
      throw IoError(*out, "a contour stack is written as text (.txt) or JSON (.json), not '." + ext + "'");
    refuse_output_over_input(*out, *inputs);
    const std::unique_ptr<StoreReader> store = inputs->size() == 1 ? open_store_if_store((*inputs)[0]) : nullptr;
    std::unique_ptr<SliceSource> source;
    int count = 0;
    if (store) {
      count = store->header(0).slice_count;
    } else {
      source = open_slices(*inputs);
      count = source->count();
      if (*level != 0) throw IoError((*inputs)[0], "--level applies to stores only");
    }
    int first = 0, last = count - 1;
    if (!slices->empty()) parse_slice_range(*slices, &first, &last);
    if (first < 0 || last >= count || first > last)
      throw IoError((*inputs)[0], "--slices " + *slices + " is outside 0-" + std::to_string(count - 1));
    std::vector<tiling::Contour> contours;
    std::vector<int> skipped;
    for (int s = first; s <= last; ++s) {
      SliceContours f;
      if (store) {
        int part = -1;
        for (int i = 0; i < store->parts(); ++i)
          if (store->header(i).slice == s) part = i;
        if (part < 0) continue;  // a partial store (built with --slices) lacks this slice
        const PartHeader& h = store->header(part);
        if (*channel >= static_cast<int>(h.channels.size()))
          throw IoError(store->name(), "no channel " + std::to_string(*channel));
        if (*level < 0 || *level > h.levels)
          throw IoError(store->name(), "level " + std::to_string(*level) + " is outside 0.." + std::to_string(h.levels));
        // Band by band into the tracer, which keeps only the largest loop:
        // neither the level nor all its crossings are ever whole in memory.
        const LevelExtent size = reconstructed_extent(h, *level);
        const int rows = default_band_rows(h, *level);
        store->cache().set_byte_budget(band_cache_bytes(h, *level, rows));
        tiling::IsoContourTracer tracer(size.width, size.height, *iso, tiling::IsoContourTracer::Keep::kLargest);
        try {
          reconstruct_level_bands(*store, part, *level, rows, [&](int, const Image& band) {
            for (int y = 0; y < band.height; ++y) tracer.add_row(band.plane(*channel) + static_cast<size_t>(y) * band.width);
          });
        } catch (const std::bad_alloc&) {
          throw IoError(store->name(), out_of_memory_reason(h, *level, rows));
        }
        f.all = tracer.finish();
        f.scale_x = h.spacing[0] * static_cast<double>(h.original_width) / size.width;
        f.scale_y = h.spacing[1] * static_cast<double>(h.original_height) / size.height;
        f.z = h.slice * static_cast<double>(h.spacing[2]);
      } else {
        const int w = source->info().width, ht = source->info().height;
        const std::vector<float> values = read_slice_channel(*source, s, *channel);
        tiling::IsoContourTracer tracer(w, ht, *iso, tiling::IsoContourTracer::Keep::kLargest);
        for (int y = 0; y < ht; ++y) tracer.add_row(values.data() + static_cast<size_t>(y) * w);
        f.all = tracer.finish();
        f.scale_x = source->spacing[0];
        f.scale_y = source->spacing[1];
        f.z = s * static_cast<double>(source->spacing[2]);
      }
      try {
        tiling::Contour c = tiling::largest_contour(std::move(f.all), f.z);
        for (tiling::Point2& p : c.points) {
          p.x *= f.scale_x;
          p.y *= f.scale_y;
        }
        contours.push_back(std::move(c));
      } catch (const std::invalid_argument&) {
        skipped.push_back(s);
      }
    }
    if (contours.empty()) throw IoError((*inputs)[0], "the iso level crosses no slice; try another --iso");
    if (!skipped.empty()) {
      std::string list;
      for (size_t i = 0; i < skipped.size() && i < 12; ++i) list += (i ? ", " : "") + std::to_string(skipped[i]);
      if (skipped.size() > 12) list += ", ...";
      std::fprintf(stderr, "lenswave contours: %zu slices not crossed by --iso %g, skipped: %s\n", skipped.size(), *iso,
                   list.c_str());
    }
    write_contours(*out, contours);
    std::fprintf(stderr, "lenswave contours: %zu contours written to %s\n", contours.size(), out->c_str());
  });
}

}  // namespace lw::cli
