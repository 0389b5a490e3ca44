// Internal to store/: the OpenEXR form of a task's tile part
// (store/tile_part.h) and the assembly of a whole part from such files.
//
// A tile part of an OpenEXR store is a single-part tiled OpenEXR file of the
// whole part's size and header that holds only the task's tiles (OpenEXR
// reads such files; the missing tiles are simply absent). Its tiles are
// coded by OpenEXR's own writer, so their packed bytes are those the
// one-machine build writes; a merge copies them with OpenEXRCore
// (exr_read_chunk, exr_write_tile_chunk) without decoding.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "store/part_header.h"
#include "store/tile_part.h"

namespace lw {

class ExrTilePartWriter {
 public:
  // Writes to `temp` (the caller renames it). Throws IoError naming `path`.
  ExrTilePartWriter(const std::string& path, const std::string& temp, const PartHeader& header,
                    const std::vector<TileIndex>& tiles);
  ~ExrTilePartWriter();
  // OpenEXR writes its header first: the range is set before the first put.
  void set_value_range(float lo, float hi);
  void put(int channel, int y, int x, int width, const float* samples);
  // Every held tile complete, the file closed and checked.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// True for a file that starts with OpenEXR's magic number.
bool is_exr_file(const std::string& path);

// The part header and held tiles of an OpenEXR tile part. Throws IoError.
PartHeader read_exr_tile_part(const std::string& path, std::vector<TileIndex>* tiles);

// A single-part OpenEXR file at `path` (the grid, channels and compression
// of `header`, no Lenswave attributes: the source of a copyPixels), with the
// coded tiles of `sources` written in `order`, which names every tile of the
// part once. Throws IoError.
void write_exr_part_from_tiles(const std::string& path, const PartHeader& header,
                               const std::vector<const TilePartReader*>& sources, const std::vector<TileIndex>& order);

}  // namespace lw
