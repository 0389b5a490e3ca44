// Reads a store: validates every part's header, then reads any rectangle of
// any part's transform through the tiles it overlaps. Decoded tiles are kept
// in a small LRU cache (all channels of a tile decode at once), so each tile
// is decompressed once however many rectangles touch it; tiles_read()
// counts the decodes.
#pragma once
#include <memory>
#include <mutex>
#include <string>
#include <vector>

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

  long long tiles_read() const { return tiles_read_; }
  void reset_tiles_read() { tiles_read_ = 0; }
  void clear_cache() const;

 private:
  struct Impl;
  std::string path_;
  std::vector<PartHeader> headers_;
  std::unique_ptr<Impl> impl_;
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

}  // namespace lw
