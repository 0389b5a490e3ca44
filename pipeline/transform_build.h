// An Image to its transform held in memory: the depth and size a build
// uses, and the checks that the input can be transformed.
#pragma once
#include <string>

#include "common/image.h"
#include "pipeline/transform_file.h"
#include "wavelet/filter_set.h"

namespace lw {

struct BuildOptions {
  std::string filter;          // empty: the default (short-quadratic)
  int levels = -1;             // -1: default_levels()
  Fit fit = Fit::kPad;         // kPad (lossless) or kResample (to m * 2^L, as the seed)
  Layout layout = Layout::kBalanced;
  int threads = 0;             // 0: all cores
  int tile_size = 64;
  bool allow_nonfinite = false;  // keep NaN/Inf pixels instead of refusing them
};

// The default depth: as deep as the size and (for integer data in the float
// transform) float32 exactness allow, keeping the coarse image's short side
// >= 16 samples. The integer transform is exact at any depth.
int default_levels(int width, int height, const std::string& filter, PixelType type, bool integer_transform = false);

// The transform's (padded) size for an image of width x height: lossless
// padding to multiples of 2^levels (Fit::kPad) or the nearest m * 2^levels
// (Fit::kResample, m at least the scheme's minimum coarse length).
void transform_size(int width, int height, int levels, Fit fit, const FilterSet& filters,
                    int* padded_width, int* padded_height);

// The depth a build uses: `requested` (or the default when < 0), checked
// against the size and float32 exactness. Throws WaveletError saying why not.
int resolve_levels(int width, int height, const FilterSet& filters, PixelType type, int requested,
                   bool integer_transform = false);

// Pads (or resamples), checks and transforms every channel. `source` names
// the input in error messages. Throws IoError.
TransformData build_transform(const Image& img, const BuildOptions& options, const std::string& source);

}  // namespace lw
