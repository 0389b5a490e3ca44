// `lenswave build --depthwise L`: a compact store of a stack whose slices'
// 2D integer coefficients are also transformed along z, reversibly, over
// groups of 2^L slices (wavelet/depthwise_lifting.h), into a format-4 store
// (store/part_header.h). Slices stay readable one by one: a slice's tile
// decodes the same tile of the parts in its z-cone (L + 1 with haar).
// Memory holds one group's coefficients (2^L slices of int32).
#pragma once
#include <string>

#include "io/slice_source.h"
#include "pipeline/store_build.h"

namespace lw {

// The filter set along z unless --depthwise-filter says.
inline const char* default_depthwise_filter_name() { return "haar"; }

// build_store's path where options.depthwise_levels > 0. Throws IoError:
// not the integer transform, a slice range, levels or a filter that do not
// fit; the output then does not exist.
StoreBuildStats build_depthwise_store(const SliceSource& source, const std::string& out,
                                      const StoreBuildOptions& options);

}  // namespace lw
