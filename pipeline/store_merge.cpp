// Joins range stores by copying their coded tiles through the store
// interface: each format copies its own (blobs, or OpenEXR's copyPixels).
#include "pipeline/store_merge.h"

#include <algorithm>
#include <memory>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "store/store.h"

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

}  // namespace lw
