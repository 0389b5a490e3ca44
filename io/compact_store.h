// The compact store (format 2): the store's parts, tiles and header
// (store_format.h) in the container of io/container.h, each channel of each
// tile coded by codec/coefficient_codec.h: int32 coefficients of the
// reversible integer transform, or float32 ones of the float transform.
// StoreWriter and StoreReader use these when a store is compact; nothing
// else needs to.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/container.h"
#include "io/store_format.h"
#include "io/tile_cache.h"
#include "wavelet/plane.h"

namespace lw {

// Samples arrive as runs of transform rows in any order, from any thread;
// each finished tile is coded on a pool of worker threads and written at
// once, so memory holds the unfinished tiles and a short queue.
class CompactStoreWriter {
 public:
  CompactStoreWriter(const std::string& path, const std::vector<PartHeader>& parts);
  ~CompactStoreWriter();  // without commit(): removes the temporary

  void put(int part, int channel, int y, int x, int width, const float* samples);
  void put(int part, int channel, int y, int x, int width, const int32_t* samples);
  // Writes the blob of a tile copied from another compact store (merge).
  void put_copy(int part, const ContainerReader& source, int source_part);
  // The value range of a part, when it is found while streaming (before commit).
  void set_value_range(int part, float lo, float hi);
  void commit();
  size_t pending_tiles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads rectangles of any part through the tiles they overlap; decoded
// tiles live in one sharded cache shared by every thread reading the store.
class CompactStoreReader {
 public:
  CompactStoreReader(const std::string& path, size_t cache_bytes);
  ~CompactStoreReader();

  int parts() const { return static_cast<int>(headers_.size()); }
  const PartHeader& header(int part) const { return headers_[part]; }
  const ContainerReader& container() const { return *container_; }

  // Thread-safe. Integer parts read as int32 (exact) or as float.
  void read(int part, int channel, const Rect& r, int32_t* dst, std::ptrdiff_t stride) const;
  void read(int part, int channel, const Rect& r, float* dst, std::ptrdiff_t stride) const;

  // Decodes every tile the rectangles of these channels overlap, in
  // parallel, into the cache: a window's whole footprint at once keeps
  // all cores busy where rectangle-by-rectangle reads would not.
  void prefetch(int part, const std::vector<int>& channels, const std::vector<Rect>& rects) const;

  long long tiles_read() const { return tiles_read_; }
  void reset_tiles_read() { tiles_read_ = 0; }
  void clear_cache() const { cache_.clear(); }
  TileCache& cache() const { return cache_; }

 private:
  template <class T>
  std::shared_ptr<const std::vector<T>> tile(int part, int tx, int ty, int channel) const;
  template <class T, class Out>
  void read_rect(int part, int channel, const Rect& r, Out* dst, std::ptrdiff_t stride) const;

  std::string path_;
  std::unique_ptr<ContainerReader> container_;
  std::vector<PartHeader> headers_;
  mutable TileCache cache_;
  mutable std::atomic<long long> tiles_read_{0};
};

}  // namespace lw
