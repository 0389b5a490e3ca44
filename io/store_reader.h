// Reads a store of either format: validates every part's header, then reads
// any rectangle of any part's transform through the tiles it overlaps.
// Decoded tiles are cached, so each tile is decoded once however many
// rectangles touch it; tiles_read() counts the decodes. OpenEXR stores
// (format 1) keep a small LRU behind one lock; compact stores (format 2,
// compact_store.h) one sharded cache that every thread shares, no lock.
#pragma once
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "io/compact_store.h"
#include "io/store_format.h"
#include "wavelet/plane.h"
#include "wavelet/roi.h"

namespace lw {

class StoreReader {
 public:
  // Throws IoError: unreadable or truncated file, not a Lenswave store,
  // newer format version, impossible sizes.
  explicit StoreReader(const std::string& path, size_t cache_bytes = 256u << 20);
  ~StoreReader();

  const std::string& path() const { return path_; }
  int slices() const { return static_cast<int>(headers_.size()); }
  const PartHeader& header(int slice) const;

  // Rectangle r of channel c of slice s's transform into dst (row stride
  // dst_stride). Thread-safe. Throws IoError on damaged tiles.
  void read(int slice, int channel, const Rect& r, float* dst, std::ptrdiff_t dst_stride) const;
  // The same for a slice of the integer transform, exact.
  void read(int slice, int channel, const Rect& r, int32_t* dst, std::ptrdiff_t dst_stride) const;

  // Compact stores: reads need no lock, so every thread can share one reader.
  bool compact() const { return compact_ != nullptr; }
  const CompactStoreReader* compact_reader() const { return compact_.get(); }

  long long tiles_read() const;
  void reset_tiles_read();
  void clear_cache() const;

 private:
  struct Impl;
  void check_parts_agree() const;
  std::string path_;
  std::vector<PartHeader> headers_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<CompactStoreReader> compact_;
  mutable long long tiles_read_ = 0;
  mutable std::mutex mu_;
};

// One channel of one slice as a CoefficientSource for RoiReconstructor.
class StoreSource : public CoefficientSource<float> {
 public:
  StoreSource(const StoreReader& store, int slice, int channel) : store_(store), slice_(slice), channel_(channel) {}
  void read(const Rect& r, float* dst, std::ptrdiff_t stride) const override {
    store_.read(slice_, channel_, r, dst, stride);
  }

 private:
  const StoreReader& store_;
  int slice_, channel_;
};

// The same for a slice of the integer transform.
class IntegerStoreSource : public CoefficientSource<int32_t> {
 public:
  IntegerStoreSource(const StoreReader& store, int slice, int channel) : store_(store), slice_(slice), channel_(channel) {}
  void read(const Rect& r, int32_t* dst, std::ptrdiff_t stride) const override {
    store_.read(slice_, channel_, r, dst, stride);
  }

 private:
  const StoreReader& store_;
  int slice_, channel_;
};

}  // namespace lw
