// File-level jobs on whole images: an Image to its stored transform and back.
// Glue between io/ (files) and wavelet/ (arrays); the CLI and viewer call it.
#pragma once
#include <string>

#include "io/image.h"
#include "io/store_reader.h"
#include "io/transform_file.h"
#include "wavelet/filter_set.h"
#include "wavelet/roi.h"

namespace lw {

struct BuildOptions {
  std::string filter;          // empty: the default (short-quadratic)
  int levels = -1;             // -1: default_levels()
  std::string fit = "pad";     // "pad" (lossless) or "resample" (to m * 2^L, as the seed)
  std::string layout = "balanced";
  int threads = 0;             // 0: all cores
  int tile_size = 64;
  bool allow_nonfinite = false;  // keep NaN/Inf pixels instead of refusing them
};

// The default depth: as deep as the size and (for integer data in the float
// transform) float32 exactness allow, keeping the coarse image's short side
// >= 16 samples. The integer transform is exact at any depth.
int default_levels(int width, int height, const std::string& filter, PixelType type, bool integer_transform = false);

// The transform's (padded) size for an image of width x height: lossless
// padding to multiples of 2^levels (fit "pad") or the nearest m * 2^levels
// (fit "resample", m at least the scheme's minimum coarse length).
void transform_size(int width, int height, int levels, const std::string& fit, const FilterSet& filters,
                    int* padded_width, int* padded_height);

// The depth a build uses: `requested` (or the default when < 0), checked
// against the size and float32 exactness. Throws WaveletError saying why not.
int resolve_levels(int width, int height, const FilterSet& filters, PixelType type, int requested,
                   bool integer_transform = false);

// Pads (or resamples), checks and transforms every channel. `source` names
// the input in error messages. Throws IoError.
TransformData build_transform(const Image& img, const BuildOptions& options, const std::string& source);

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
