// Writes a store: parts are declared up front (OpenEXR needs every header
// before the first tile), then samples arrive as runs of transform rows in
// any order, from any thread; each tile is compressed and written as soon as
// all its samples are in, so memory holds only unfinished tiles. The file is
// a temporary until commit() renames it into place. Parts whose header says
// StoreCodec::kCompact make a compact store (compact_store.h), whose
// integer-transform parts take int32 samples; the others an OpenEXR store.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "io/compact_store.h"
#include "io/store_format.h"

namespace lw {

class StoreWriter {
 public:
  StoreWriter(const std::string& path, const std::vector<PartHeader>& parts);
  ~StoreWriter();  // without commit(): removes the temporary
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  // `width` samples of channel `channel`, transform row y from column x, of part `part`.
  void put(int part, int channel, int y, int x, int width, const float* samples);
  void put(int part, int channel, int y, int x, int width, const int32_t* samples);
  // Compact stores only: a part's value range found while streaming.
  void set_value_range(int part, float lo, float hi);
  // Checks that every tile of every part was written, closes, renames.
  void commit();

  // Unfinished tiles held now (for the bounded-memory tests).
  size_t pending_tiles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<CompactStoreWriter> compact_;
};

}  // namespace lw
