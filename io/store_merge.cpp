// Joins range stores by copying their compressed tiles (OpenEXR copyPixels).
#include "io/store_merge.h"

#include <ImfHeader.h>
#include <ImfMultiPartInputFile.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfTiledInputPart.h>
#include <ImfTiledOutputPart.h>

#include <algorithm>
#include <csignal>
#include <memory>

#include "io/atomic_file.h"
#include "io/container.h"
#include "io/io_error.h"
#include "io/store_reader.h"

namespace lw {

MergeResult merge_stores(const std::vector<std::string>& inputs, const std::string& out) {
  struct Part {
    size_t file;
    int part;
    PartHeader header;
  };
  std::vector<Part> parts;
  for (size_t f = 0; f < inputs.size(); ++f) {
    const StoreReader r(inputs[f]);
    for (int p = 0; p < r.slices(); ++p) parts.push_back({f, p, r.header(p)});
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
  MergeResult result{static_cast<int>(parts.size()), a.slice_count};
  for (const Part& p : parts)
    if (p.header.codec != a.codec || p.header.transform != a.transform || p.header.color != a.color)
      throw IoError(inputs[p.file], "is a " + std::string(store_codec_name(p.header.codec)) + " store with the " +
                                        transform_kind_name(p.header.transform) + " transform, unlike " + inputs[0]);
  if (a.codec == StoreCodec::kCompact) {
    // Compact stores: the coded tiles are copied blob by blob (checksums
    // verified on the way), never decoded.
    if (lower_extension(out) != "lws") throw IoError(out, "a merged compact store is named .lws");
    std::vector<std::unique_ptr<ContainerReader>> files;
    for (const std::string& path : inputs) files.push_back(std::make_unique<ContainerReader>(path));
    std::vector<ContainerPartLayout> layouts;
    for (const Part& p : parts) {
      const ContainerReader& f = *files[p.file];
      layouts.push_back({f.attributes(p.part), f.tiles_x(p.part), f.tiles_y(p.part), f.channels(p.part)});
    }
    ContainerWriter w(out, layouts);
    for (size_t i = 0; i < parts.size(); ++i) w.put_part_copy(static_cast<int>(i), *files[parts[i].file], parts[i].part);
    w.commit();
    return result;
  }
  if (lower_extension(out) != "exr") throw IoError(out, "a merged OpenEXR store is named .exr");
  std::signal(SIGXFSZ, SIG_IGN);
  AtomicFile file(out);
  try {
    std::vector<std::unique_ptr<Imf::MultiPartInputFile>> files;
    for (const std::string& path : inputs) files.push_back(std::make_unique<Imf::MultiPartInputFile>(path.c_str()));
    std::vector<Imf::Header> headers;
    for (const Part& p : parts) headers.push_back(files[p.file]->header(p.part));
    {
      Imf::MultiPartOutputFile exr(file.temp_path().c_str(), headers.data(), static_cast<int>(headers.size()));
      for (size_t i = 0; i < parts.size(); ++i) {
        Imf::TiledInputPart src(*files[parts[i].file], parts[i].part);
        Imf::TiledOutputPart dst(exr, static_cast<int>(i));
        dst.copyPixels(src);
      }
    }
    const StoreReader check(file.temp_path());  // reads back: a full disk shows here
    if (check.slices() != static_cast<int>(parts.size())) throw IoError(out, "parts missing after writing");
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(out, std::string("cannot write the merged store: ") + e.what());
  }
  file.commit();
  return result;
}

}  // namespace lw
