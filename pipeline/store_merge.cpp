// Joins range stores by copying their coded tiles through the store
// interface: each format copies its own (blobs, or OpenEXR's copyPixels).
#include "pipeline/store_merge.h"

#include <algorithm>
#include <memory>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/build_plan.h"
#include "pipeline/build_task.h"
#include "pipeline/streaming_tile_order.h"
#include "store/store.h"
#include "store/tile_part.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/filter_set.h"

namespace lw {

MergeResult merge_stores(const std::vector<std::string>& inputs, const std::string& out) {
  struct Part {
    size_t file;
    int part;
    PartHeader header;
  };
  std::vector<std::unique_ptr<StoreReader>> stores;
  std::vector<Part> parts;
  for (size_t f = 0; f < inputs.size(); ++f) {
    stores.push_back(open_store(inputs[f]));
    for (int p = 0; p < stores[f]->parts(); ++p) parts.push_back({f, p, stores[f]->header(p)});
  }
  const PartHeader& a = parts[0].header;
  for (const Part& p : parts) {
    const PartHeader& b = p.header;
    if (b.filter != a.filter || b.levels != a.levels || b.padded_width != a.padded_width ||
        b.padded_height != a.padded_height || b.channels != a.channels || b.tile_size != a.tile_size ||
        b.compression != a.compression || b.pixel_type != a.pixel_type)
      throw IoError(inputs[p.file], "was built with other settings than " + inputs[0] +
                                        " (filter, levels, size, channels, tiles or compression differ)");
  }
  std::sort(parts.begin(), parts.end(), [](const Part& x, const Part& y) { return x.header.slice < y.header.slice; });
  for (size_t i = 1; i < parts.size(); ++i)
    if (parts[i].header.slice == parts[i - 1].header.slice)
      throw IoError(inputs[parts[i].file], "slice " + std::to_string(parts[i].header.slice) + " is also in " +
                                               inputs[parts[i - 1].file]);
  for (const Part& p : parts)
    if (p.header.codec != a.codec || p.header.transform != a.transform || p.header.color != a.color)
      throw IoError(inputs[p.file], "is a " + std::string(store_codec_name(p.header.codec)) + " store with the " +
                                        transform_kind_name(p.header.transform) + " transform, unlike " + inputs[0]);
  const std::string ext = store_extension(a.codec);
  if (lower_extension(out) != ext)
    throw IoError(out, std::string("a merged ") + store_format_name(a.codec) + " store is named ." + ext);
  std::vector<PartHeader> headers;
  for (const Part& p : parts) headers.push_back(p.header);
  const std::unique_ptr<StoreWriter> writer = create_store(out, headers);
  for (size_t i = 0; i < parts.size(); ++i)
    writer->copy_part(static_cast<int>(i), *stores[parts[i].file], parts[i].part);
  writer->commit();
  return {static_cast<int>(parts.size()), a.slice_count};
}

MergeResult merge_plan(const BuildPlan& plan) {
  for (const PlanTask& t : plan.tasks) {
    const std::string m = missing_task_file(t);
    if (!m.empty()) throw IoError(plan.output, "cannot merge: " + m);
  }
  // Per slice: the store part holding it, or the band parts of its stages.
  struct Slice {
    int store = -1, part = -1;
    std::vector<int> bands;  // indices into `tiles`
    PartHeader header;
    bool have = false;
  };
  std::vector<Slice> slices(plan.slices);
  std::vector<std::unique_ptr<StoreReader>> stores;
  std::vector<std::unique_ptr<TilePartReader>> tiles;
  std::vector<int> tile_stage;
  for (const PlanTask& t : plan.tasks) {
    if (t.kind == "slices") {
      stores.push_back(open_store(t.part_file));
      const StoreReader& r = *stores.back();
      for (int p = 0; p < r.parts(); ++p) {
        const int z = r.header(p).slice;
        if (z < 0 || z >= plan.slices || slices[z].have) throw IoError(t.part_file, "a slice the plan does not give this task");
        slices[z] = {static_cast<int>(stores.size()) - 1, p, {}, r.header(p), true};
      }
      continue;
    }
    tiles.push_back(std::make_unique<TilePartReader>(t.part_file));
    tile_stage.push_back(t.stage);
    Slice& s = slices.at(t.first_slice);
    const PartHeader& h = tiles.back()->header();
    if (h.slice != t.first_slice) throw IoError(t.part_file, "holds slice " + std::to_string(h.slice) + ", not the plan's");
    // The header is the whole slice's; stage 0 bands each found the value
    // range of their rows.
    if (!s.have) {
      s.header = h;
      s.have = true;
    } else if (t.stage == 0) {
      s.header.value_min = std::min(s.header.value_min, h.value_min);
      s.header.value_max = std::max(s.header.value_max, h.value_max);
    }
    s.bands.push_back(static_cast<int>(tiles.size()) - 1);
  }
  std::vector<PartHeader> headers;
  for (int z = 0; z < plan.slices; ++z) {
    if (!slices[z].have) throw IoError(plan.output, "no task of the plan builds slice " + std::to_string(z));
    headers.push_back(slices[z].header);
  }
  const std::unique_ptr<StoreWriter> writer = create_store(plan.output, headers);
  for (int z = 0; z < plan.slices; ++z) {
    const Slice& s = slices[z];
    if (s.store >= 0) writer->copy_part(z, *stores[s.store], s.part);
    if (s.bands.empty()) continue;
    std::vector<const TilePartReader*> sources;
    for (int b : s.bands) sources.push_back(tiles[b].get());
    // An OpenEXR file keeps its tiles in the order written: the one-machine build's.
    std::vector<TileIndex> order;
    const PartHeader& h = s.header;
    if (h.codec == StoreCodec::kExr)
      order = streaming_tile_order(BalancedScheme::of(find_filter_set(h.filter)), h.padded_width, h.padded_height,
                                   h.tile_size, h.levels);
    writer->copy_tile_parts(z, sources, order);
  }
  writer->commit();
  return {plan.slices, plan.slices};
}

}  // namespace lw
