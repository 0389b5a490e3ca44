// A store's slice as a Cloud Optimized GeoTIFF (`lenswave export STORE -o
// out.tif`): the full image in the input's sample type, and the store's
// levels 1..L (its own approximations, not GDAL's resampling) as the
// overviews, georeferenced as the store is.
//
// Overview k of a W x H image is ceil(W / 2^k) x ceil(H / 2^k), as GDAL and
// the store's original_extent (store/part_header.h) both say, and GDAL gives
// it the full image's extent: its sample i stands for base pixels
// [i*2^k, (i+1)*2^k) (the last row and column cover what is left). The
// filter's sample phase (level_sampling: 0 for the even-length sets, e.g.
// +0.5, -0.5, +1.5 base pixels at levels 1, 2, 3 for bior2.2) is not
// written, since GeoTIFF overviews carry no transform of their own: a level's
// sample is placed at most that far from where `reconstruct --level K` puts it.
// Integer stores round and clamp their overviews to the sample type.
#pragma once
#include <string>

#include "pipeline/export_options.h"
#include "store/store.h"

namespace lw {

// Writes `out` (a temporary beside it, renamed when complete). o.slice: the
// slice to write; -1 (all) is accepted for a one-slice store. Throws IoError.
void export_cog(const StoreReader& store, const std::string& out, const ExportOptions& o);

}  // namespace lw
