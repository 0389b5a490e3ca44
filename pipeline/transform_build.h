// An Image to its transform held in memory: the depth and size a build
// uses, and the checks that the input can be transformed.
#pragma once
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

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

// The checks that samples can go through the float transform, over a run
// of n of them: the first NaN or infinite one, the first finite one whose
// magnitude exceeds `largest` (largest_float_input), and the range of the
// finite ones. The callers word the refusal (build_transform, build_store).
struct SampleCheck {
  static constexpr size_t kNone = std::numeric_limits<size_t>::max();
  size_t nonfinite = kNone, too_large = kNone;  // index of the first such sample
  float lo = std::numeric_limits<float>::infinity(), hi = -std::numeric_limits<float>::infinity();
};
SampleCheck check_finite_and_range(const float* v, size_t n, double largest);

// The header of a transform of `width` x `height` samples of `channels`
// (type `type`) through `filters` at `levels` levels, as `o` asks: the
// filter, depth, layout, fit, both sizes, the pixel type, the channels and
// the tile size. The value range and a store's own fields are the caller's.
TransformHeader transform_header(int width, int height, const std::vector<std::string>& channels, PixelType type,
                                 const FilterSet& filters, int levels, const BuildOptions& o);

// Pads (or resamples), checks and transforms every channel. `source` names
// the input in error messages. Throws IoError.
TransformData build_transform(const Image& img, const BuildOptions& options, const std::string& source);

}  // namespace lw
