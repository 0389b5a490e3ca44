// The store interface: every Lenswave store, whatever its format, read and
// written through these two classes. Callers open a store from a byte source
// (or a path) and never ask which format they got; the formats live in
// store/lws/ (format 2, the compact container) and store/exr/ (format 1,
// float32 OpenEXR), and only store/*.cpp includes them.
//
// A store holds parts, one per dataset slice (PartHeader::slice says which);
// each part is its slice's transform in the Figure-1 layout, tiled
// tile_size x tile_size. Reads take any rectangle of any channel of any
// part; decoded tiles live in one cache per reader (store/tile_cache.h),
// whatever the format, so each tile is decoded once however many
// rectangles and threads touch it.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "store/byte_source.h"
#include "store/part_header.h"
#include "store/tile_cache.h"
#include "wavelet/roi.h"
#include "wavelet/scratch.h"

namespace lw {

class TilePartReader;

constexpr size_t kDefaultTileCacheBytes = 256u << 20;

// One decoded channel of one tile, row-major, as wide as the tile (edge
// tiles are smaller): int32 for integer-transform parts, float otherwise;
// the other vector is empty. It holds the tile's first `rows` rows: all of
// them, but where a one-off window needed only the top of the tile (see
// StoreReader::prefetch), and the codec can stop early (integer tiles).
struct TileSamples {
  static constexpr int kAllRows = 1 << 30;
  std::vector<int32_t, UninitializedAllocator<int32_t>> ints;
  std::vector<float, UninitializedAllocator<float>> floats;
  int rows = kAllRows;
  bool holds(int rows_needed) const { return rows >= rows_needed; }
};

class StoreReader {
 public:
  virtual ~StoreReader();
  StoreReader(const StoreReader&) = delete;
  StoreReader& operator=(const StoreReader&) = delete;

  // The source's name (a path or URL), for messages.
  const std::string& name() const { return source_->name(); }
  const ByteSource& source() const { return *source_; }
  int parts() const { return static_cast<int>(headers_.size()); }
  // Throws IoError for a part outside 0..parts()-1.
  const PartHeader& header(int part) const;

  // Rectangle r of channel c of a part's transform into dst (row stride
  // dst_stride). Thread-safe. Throws IoError on damaged tiles.
  void read(int part, int channel, const Rect& r, float* dst, std::ptrdiff_t dst_stride) const;
  // The same for a part of the integer transform, exact.
  void read(int part, int channel, const Rect& r, int32_t* dst, std::ptrdiff_t dst_stride) const;
  // Decodes every tile these rectangles of these channels overlap, on all
  // cores, into the cache: a window's whole footprint at once keeps every
  // core busy where rectangle-by-rectangle reads would not. top_rows_only:
  // a tile the rectangles cover only the top of is decoded down to their
  // last row, where the format can stop early (a compact store's integer
  // tiles), and cached so; a later read that needs more rows decodes it
  // again, whole. For one-off windows; streams of bands, whose next band
  // needs the rest of those tiles, leave it false.
  void prefetch(int part, const std::vector<int>& channels, const std::vector<Rect>& rects,
                bool top_rows_only = false) const;

  // Tiles decoded since the last reset (a measure of random access).
  long long tiles_read() const { return tiles_read_.load(); }
  void reset_tiles_read() { tiles_read_ = 0; }
  void clear_cache() const { cache_.clear(); }
  TileCache& cache() const { return cache_; }

 protected:
  StoreReader(std::shared_ptr<const ByteSource> source, size_t cache_bytes);
  const std::shared_ptr<const ByteSource>& shared_source() const { return source_; }
  // The formats' constructors call this once with every part's header;
  // it checks that the parts make one dataset. Throws IoError.
  void set_headers(std::vector<PartHeader> headers);

  // Delivers one decoded tile; safe to call from several threads at once.
  using TileSink = std::function<void(const TileKey&, std::shared_ptr<const TileSamples>)>;
  // Decodes the tiles `keys` (distinct, sorted by part, row, column and
  // channel) and hands each to `deliver`; a format that decodes every
  // channel of a tile at once may deliver the other channels too. Returns
  // the tiles it decoded, as tiles_read() counts them. Throws IoError.
  virtual long long decode(const std::vector<TileKey>& keys, const TileSink& deliver) const = 0;
  // The same where only the first rows[i] rows (1..the tile's height) of
  // tile keys[i] are needed: a format that can stop early delivers tiles
  // of that many rows (TileSamples::rows); by default, whole tiles.
  virtual long long decode_top_rows(const std::vector<TileKey>& keys, const std::vector<int>& rows,
                                    const TileSink& deliver) const {
    (void)rows;
    return decode(keys, deliver);
  }

 private:
  // The tiles `keys`, from the cache or decoded now, in the same order,
  // each holding at least its first rows[i] rows. Missing ones are decoded
  // whole, or (top_rows_only) down to rows[i] where the format can.
  std::vector<std::shared_ptr<const TileSamples>> tiles(const std::vector<TileKey>& keys, const std::vector<int>& rows,
                                                        bool top_rows_only) const;
  template <class T>
  void read_rect(int part, int channel, const Rect& r, T* dst, std::ptrdiff_t stride) const;

  std::shared_ptr<const ByteSource> source_;
  std::vector<PartHeader> headers_;
  mutable TileCache cache_;
  mutable std::atomic<long long> tiles_read_{0};
};

// Writes a store: parts are declared up front, then samples arrive as runs
// of transform rows in any order, from any thread; each tile is coded and
// written as soon as all its samples are in, so memory holds only unfinished
// tiles. The file is a temporary until commit() renames it into place;
// destroying the writer without commit() removes it.
class StoreWriter {
 public:
  virtual ~StoreWriter() = default;
  StoreWriter() = default;
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  // `width` samples of channel `channel`, transform row y from column x, of
  // part `part`: float for float-transform parts, int32 for integer ones.
  virtual void put(int part, int channel, int y, int x, int width, const float* samples) = 0;
  virtual void put(int part, int channel, int y, int x, int width, const int32_t* samples) = 0;
  // A part's value range found while streaming, before commit(). Throws
  // IoError where the format writes its headers first (OpenEXR).
  virtual void set_value_range(int part, float lo, float hi) = 0;
  // Copies part `source_part` of `source` into part `part`, coded tiles as
  // they are (merge): `source` must be a store of this writer's format with
  // the same grid, channels and compression. Throws IoError.
  virtual void copy_part(int part, const StoreReader& source, int source_part) = 0;
  // Copies the coded tiles of a task's part file (store/tile_part.h) into
  // part `part`, as they are (merge of a distributed build). Compact stores
  // only (the default throws IoError); the grids must match.
  virtual void copy_tiles(int part, const TilePartReader& source);
  // Part `part` from the task parts that together hold all its tiles, coded
  // tiles as they are. A format whose file keeps tiles in the order they
  // were written (OpenEXR) writes them in `order` (every tile of the part
  // once: the order the one-machine build writes them); the others copy
  // each source with copy_tiles and ignore it. Throws IoError.
  virtual void copy_tile_parts(int part, const std::vector<const TilePartReader*>& sources,
                               const std::vector<std::pair<int, int>>& order);
  // Checks that every tile of every part was written, closes, renames.
  virtual void commit() = 0;
  // Unfinished tiles held now (for the bounded-memory tests).
  virtual size_t pending_tiles() const = 0;
};

// Opens the store in `source`, its format decided by its first bytes.
// Throws IoError: not a store (NotAStoreError for a plain OpenEXR image),
// damaged, truncated, newer format, impossible sizes.
std::unique_ptr<StoreReader> open_store(std::shared_ptr<const ByteSource> source,
                                        size_t cache_bytes = kDefaultTileCacheBytes);
std::unique_ptr<StoreReader> open_store(const std::string& location, size_t cache_bytes = kDefaultTileCacheBytes);

// For commands that take a store or an image: the store at `location`, or
// nullptr when it is not one (no store's magic number, or an OpenEXR image
// without the store's header). A file named .lws, or one with a store's
// magic number, is a store: damage there throws IoError saying why; so is
// anything at a URL (http, https, s3).
std::unique_ptr<StoreReader> open_store_if_store(const std::string& location,
                                                 size_t cache_bytes = kDefaultTileCacheBytes);

// A writer for `parts` at `path`, of the format their header's codec names
// (all parts alike). Throws IoError.
std::unique_ptr<StoreWriter> create_store(const std::string& path, const std::vector<PartHeader>& parts);

// The file extension of a store of this codec ("lws", "exr").
const char* store_extension(StoreCodec codec);

// One channel of one part as a CoefficientSource for RoiReconstructor.
class StoreSource : public CoefficientSource<float> {
 public:
  StoreSource(const StoreReader& store, int part, int channel) : store_(store), part_(part), channel_(channel) {}
  void read(const Rect& r, float* dst, std::ptrdiff_t stride) const override {
    store_.read(part_, channel_, r, dst, stride);
  }

 private:
  const StoreReader& store_;
  int part_, channel_;
};

// The same for a part of the integer transform.
class IntegerStoreSource : public CoefficientSource<int32_t> {
 public:
  IntegerStoreSource(const StoreReader& store, int part, int channel) : store_(store), part_(part), channel_(channel) {}
  void read(const Rect& r, int32_t* dst, std::ptrdiff_t stride) const override {
    store_.read(part_, channel_, r, dst, stride);
  }

 private:
  const StoreReader& store_;
  int part_, channel_;
};

}  // namespace lw
