// Some of the tiles of one part, coded as the compact store codes them: the
// part file of one band task of a distributed build (pipeline/build_task.h).
// The tiles a task owns are whole (every sample of them is in the task's
// rows and columns), so merging part files is copying their coded tiles into the final
// store (StoreWriter::copy_tiles), never decoding. A tile part is a
// compact-store container (store/lws/container.h) with one part: its tiles
// side by side (tiles_x = how many, tiles_y = 1), the part header of the
// whole store as attributes, plus "lenswave.partTiles": the tiles' (tx, ty)
// in the whole grid, "tx,ty tx,ty ...". For an OpenEXR store (header codec
// kExr) it is instead a tiled OpenEXR file of the whole part holding only
// these tiles, coded by OpenEXR's writer (store/exr/exr_tile_part.h), the
// same attribute naming them; a merge copies their packed bytes
// (StoreWriter::copy_tile_parts).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "store/part_header.h"

namespace lw {

class ContainerReader;

// A tile by its column and row in the whole part's grid.
using TileIndex = std::pair<int, int>;

// Written to a temporary, renamed by commit() (after an fsync).
class TilePartWriter {
 public:
  // `header`: the whole part's (compact codec); `tiles`: the tiles this file
  // holds, distinct, in any order (the file keeps them in the whole
  // store's order, so a merge copies runs of them). Throws IoError.
  TilePartWriter(const std::string& path, const PartHeader& header, std::vector<TileIndex> tiles);
  ~TilePartWriter();  // without commit(): removes the temporary

  // As StoreWriter::put; samples outside the held tiles are dropped. An
  // OpenEXR tile part writes its header first: set_value_range comes
  // before the first put there.
  void put(int channel, int y, int x, int width, const int32_t* samples);
  void put(int channel, int y, int x, int width, const float* samples);
  void set_value_range(float lo, float hi);
  // Checks that every held tile is complete, writes, fsyncs, renames.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class TilePartReader {
 public:
  // Throws IoError: not a tile part, damaged.
  explicit TilePartReader(const std::string& path);
  ~TilePartReader();

  const std::string& path() const;
  const PartHeader& header() const;
  const std::vector<TileIndex>& tiles() const;
  // Tile i of tiles() is container tile (i, 0) of part 0. Compact tile
  // parts only (an OpenEXR one throws IoError).
  const ContainerReader& container() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lw
