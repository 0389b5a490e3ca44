// Images back from a transform: a level's approximation or a query window,
// from a transform held in memory or from a store's part, reading only the
// tiles the result needs.
#pragma once
#include <string>

#include "common/image.h"
#include "pipeline/transform_file.h"
#include "store/store.h"
#include "wavelet/roi.h"

namespace lw {

// The approximation at `level` (0: the image at its original size), cropped
// to the part covering the original image. Values in the input's units.
Image reconstruct_level(const TransformData& t, int level, int threads, const std::string& source);

// A query window: see RoiRequest. Float values in the input's units.
Image reconstruct_roi(const TransformData& t, const RoiRequest& req, const std::string& source);

// The same from a store's part, reading only the tiles the result needs:
// for a level-K image, the top-left (W >> K) x (H >> K) of the transform.
// crop = false keeps the whole padded level ((W >> K) x (H >> K)).
Image reconstruct_level(const StoreReader& store, int part, int level, bool crop = true);
// keep < 1: only that fraction of the coefficients the window reads, the
// largest by band-weighted magnitude (wavelet/compression.h), the rest zero.
Image reconstruct_roi(const StoreReader& store, int part, const RoiRequest& req, double keep = 1);
// Same, starting from `context`, the part's whole padded level-d image
// (reconstruct_level with crop = false): fewer levels and tiles to read,
// and the same samples.
Image reconstruct_roi(const StoreReader& store, int part, const RoiRequest& req, const Image& context,
                      double keep = 1);

// The part holding dataset slice `slice`. Throws IoError.
int part_of_slice(const StoreReader& store, int slice);

}  // namespace lw
