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
