// The float32 OpenEXR store (format 1): one tiled part per slice, the
// header's fields as OpenEXR attributes (store/exr/exr_header.h). Only
// store/store.cpp makes these; everyone else sees StoreReader and StoreWriter.
#pragma once
#include <ImfMultiPartInputFile.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "store/store.h"

namespace lw {

class ExrStoreReader : public StoreReader {
 public:
  // Throws IoError (NotAStoreError for a plain OpenEXR image).
  ExrStoreReader(std::shared_ptr<const ByteSource> source, size_t cache_bytes);
  ~ExrStoreReader() override;

  // OpenEXR's reader of the file, for one caller at a time: OpenEXR files
  // have a read position, so each concurrent decode takes its own.
  struct Handle;
  class Lease {
   public:
    Lease(const ExrStoreReader& owner, std::unique_ptr<Handle> h);
    ~Lease();
    Lease(Lease&&) = default;
    Imf::MultiPartInputFile& file();
    Handle& handle() { return *h_; }

   private:
    const ExrStoreReader* owner_;
    std::unique_ptr<Handle> h_;
  };
  Lease lease() const;

 protected:
  // Runs of tiles in a row decode in one readTiles call, every channel at
  // once (OpenEXR spreads the decompression over its thread pool); all the
  // channels are delivered.
  long long decode(const std::vector<TileKey>& keys, const TileSink& deliver) const override;

 private:
  std::unique_ptr<Handle> open_handle() const;
  mutable std::mutex mu_;
  mutable std::vector<std::unique_ptr<Handle>> idle_;  // handles no caller holds
};

// Tiles are gathered until all their samples are in, then written in runs
// (OpenEXR compresses a run on its thread pool). Headers go first: a value
// range found while streaming cannot be set. A store of several parts
// writes each part into an unlinked file of its own and copies them in
// order at commit, so that parts built side by side give the same bytes
// as parts built one after another.
class ExrStoreWriter : public StoreWriter {
 public:
  ExrStoreWriter(const std::string& path, const std::vector<PartHeader>& parts);
  ~ExrStoreWriter() override;

  void put(int part, int channel, int y, int x, int width, const float* samples) override;
  void put(int part, int channel, int y, int x, int width, const int32_t* samples) override;
  void set_value_range(int part, float lo, float hi) override;
  // OpenEXR's copyPixels: compressed tiles copied as they are.
  void copy_part(int part, const StoreReader& source, int source_part) override;
  // The tiles' packed bytes, in `order`, into a temporary single-part file
  // (OpenEXRCore), then copyPixels as copy_part: the store's own writer
  // writes the file, as it does in a one-machine build.
  void copy_tile_parts(int part, const std::vector<const TilePartReader*>& sources,
                       const std::vector<std::pair<int, int>>& order) override;
  void commit() override;
  size_t pending_tiles() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lw
