// The compact store (format 2): the store's parts, tiles and header
// (store/part_header.h, as text attributes: store/lws/lws_header.h) in the
// container of store/lws/container.h, each channel of each tile coded by
// codec/coefficient_codec.h: int32 coefficients of the reversible integer
// transform, or float32 ones of the float transform. Only store/store.cpp
// makes these; everyone else sees StoreReader and StoreWriter.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "store/lws/container.h"
#include "store/store.h"

namespace lw {

// Samples arrive as runs of transform rows in any order, from any thread;
// each finished tile is coded on a pool of worker threads and written at
// once, so memory holds the unfinished tiles and a short queue.
class LwsStoreWriter : public StoreWriter {
 public:
  LwsStoreWriter(const std::string& path, const std::vector<PartHeader>& parts);
  ~LwsStoreWriter() override;  // without commit(): removes the temporary

  void put(int part, int channel, int y, int x, int width, const float* samples) override;
  void put(int part, int channel, int y, int x, int width, const int32_t* samples) override;
  void set_value_range(int part, float lo, float hi) override;
  // The coded tiles of another compact store, copied blob by blob
  // (checksums verified on the way), never decoded.
  void copy_part(int part, const StoreReader& source, int source_part) override;
  void copy_tiles(int part, const TilePartReader& source) override;
  void commit() override;
  size_t pending_tiles() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads need no lock: tiles are decoded in parallel, on all cores when a
// read or prefetch needs many.
class LwsStoreReader : public StoreReader {
 public:
  LwsStoreReader(std::shared_ptr<const ByteSource> source, size_t cache_bytes);
  ~LwsStoreReader() override;

  const ContainerReader& container() const { return *container_; }

 protected:
  long long decode(const std::vector<TileKey>& keys, const TileSink& deliver) const override;
  long long decode_top_rows(const std::vector<TileKey>& keys, const std::vector<int>& rows,
                            const TileSink& deliver) const override;

 private:
  // The stored tiles themselves (for format 4, parts' tiles, not slices').
  long long decode_stored(const std::vector<TileKey>& keys, const std::vector<int>& rows,
                          const TileSink& deliver) const;

  std::unique_ptr<ContainerReader> container_;
};

}  // namespace lw
