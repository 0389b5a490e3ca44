// Which format a store is: decided here, from its last or first bytes (to read) or
// its header's codec (to write). The only file that includes the formats.
#include "store/store.h"

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "store/exr/exr_header_check.h"
#include "store/exr/exr_store.h"
#include "store/lws/container.h"
#include "store/lws/lws_store.h"
#include "store/remote/url.h"
#include "store/tile_part.h"

namespace lw {

void StoreWriter::copy_tiles(int, const TilePartReader& source) {
  throw IoError(source.path(), "tiles of a task's part file go into a compact store only");
}

void StoreWriter::copy_tile_parts(int part, const std::vector<const TilePartReader*>& sources,
                                  const std::vector<std::pair<int, int>>&) {
  for (const TilePartReader* s : sources) copy_tiles(part, *s);
}

namespace {

enum class Magic { kNone, kLws, kExr };

// The tail first: a compact store of format 3 opens from its end alone (a
// remote source reads it with one suffix request), so its end marker is
// what names it; then the head (OpenEXR's magic, or an unfinished or
// format-2 compact store). Both reads are cheap for a local file.
Magic magic_of(const ByteSource& source) {
  const uint64_t size = source.size();
  uint8_t tail[8];
  if (size >= sizeof tail && source.read_at(size - sizeof tail, sizeof tail, tail) == sizeof tail &&
      has_container_end_marker(tail, sizeof tail))
    return Magic::kLws;
  uint8_t head[8];
  const size_t n = source.read_at(0, sizeof head, head);
  if (has_container_magic(head, n)) return Magic::kLws;
  if (has_openexr_magic(head, n)) return Magic::kExr;
  return Magic::kNone;
}

}  // namespace

std::unique_ptr<StoreReader> open_store(std::shared_ptr<const ByteSource> source, size_t cache_bytes) {
  switch (magic_of(*source)) {
    case Magic::kLws: return std::make_unique<LwsStoreReader>(std::move(source), cache_bytes);
    case Magic::kExr: return std::make_unique<ExrStoreReader>(std::move(source), cache_bytes);
    case Magic::kNone: break;
  }
  throw IoError(source->name(), "not an OpenEXR file or a Lenswave store");
}

std::unique_ptr<StoreReader> open_store(const std::string& location, size_t cache_bytes) {
  return open_store(open_byte_source(location), cache_bytes);
}

std::unique_ptr<StoreReader> open_store_if_store(const std::string& location, size_t cache_bytes) {
  // Only stores are read from URLs: any failure there is the store's to explain.
  if (is_remote_location(location)) return open_store(location, cache_bytes);
  std::shared_ptr<const ByteSource> source;
  try {
    source = open_byte_source(location);
  } catch (const IoError&) {
    if (lower_extension(location) == "lws") throw;
    return nullptr;  // a folder of slices, a glob, a missing image: not ours to explain
  }
  const Magic m = magic_of(*source);
  if (m == Magic::kNone && lower_extension(location) != "lws") return nullptr;
  try {
    return open_store(std::move(source), cache_bytes);
  } catch (const NotAStoreError&) {
    return nullptr;  // a plain OpenEXR image (a damaged store says why)
  }
}

std::unique_ptr<StoreWriter> create_store(const std::string& path, const std::vector<PartHeader>& parts) {
  if (parts.empty()) throw IoError(path, "internal: a store needs at least one part");
  if (parts[0].codec == StoreCodec::kCompact) return std::make_unique<LwsStoreWriter>(path, parts);
  return std::make_unique<ExrStoreWriter>(path, parts);
}

const char* store_extension(StoreCodec codec) { return codec == StoreCodec::kCompact ? "lws" : "exr"; }

}  // namespace lw
