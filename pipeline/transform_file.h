// One slice's transform held whole in memory, and its single-part store
// file: the in-memory form of the store (store/part_header.h) used by the 2D
// commands and tests.
#pragma once
#include <string>
#include <vector>

#include "store/part_header.h"

namespace lw {

using TransformHeader = PartHeader;

struct TransformData {
  TransformHeader header;
  std::vector<float> planes;  // channel after channel, padded_width x padded_height each

  float* plane(int c) { return planes.data() + static_cast<size_t>(c) * header.padded_width * header.padded_height; }
  const float* plane(int c) const {
    return planes.data() + static_cast<size_t>(c) * header.padded_width * header.padded_height;
  }
};

// Atomic (temporary file renamed at the end). Throws IoError.
void write_transform(const std::string& path, const TransformData& t);
class StoreReader;

// Part `part` of a store, whole. Throws IoError (see open_store).
TransformData read_transform(const StoreReader& store, int part = 0);
TransformData read_transform(const std::string& path, int part = 0);

}  // namespace lw
