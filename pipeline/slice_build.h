// One slice of a store build, made one of four ways: through the reversible
// integer transform, streamed; through the float transform, streamed
// (balanced layout, padded fit); through the float transform of any layout
// and fit, streamed (standard, nonstandard, --fit resample); or whole in
// memory (the reference the streamed ones equal, byte for byte). build_store
// picks one for the whole build and runs it on every slice; the
// coefficients go to `put`, rows of a channel as they are done.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "io/slice_source.h"
#include "pipeline/transform_build.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/color_transform.h"
#include "wavelet/layouts.h"

namespace lw {

// A slice's sizes: width x height samples in, padded_width x padded_height
// coefficients out, per channel.
struct SliceShape {
  int width = 0, height = 0, padded_width = 0, padded_height = 0, channels = 0, levels = 0;
};

// Coefficients w samples long of channel c, row y, from column x.
template <class T>
using CoefficientSink = std::function<void(int c, int y, int x, int w, const T* v)>;
// Input samples done since the last call, now and then.
using ProgressSink = std::function<void(long long samples)>;

// One input row (C planes of W samples) as the streaming builds push it,
// into C planes of PW: rounded to int32 (exact for 8/16-bit input) and
// colour-transformed, *lo and *hi widened by its samples; or float as it is.
// Padded by repeating the last column. Shared by the bands of a
// distributed build (build_task.h), so theirs are the same rows.
void pad_integer_row(const float* row, int W, int PW, int C, ColorTransform color, int32_t* padded, int32_t* lo,
                     int32_t* hi);
void pad_float_row(const float* row, int W, int PW, int C, float* padded);

// Rows rounded to int32 (exact for 8/16-bit input), colour-transformed,
// padded by repeating the last column and row, and pushed through one
// streaming lifting decomposer per channel. *lo, *hi: the input's range.
void build_integer_slice(RowReader& rows, const BalancedScheme& scheme, const SliceShape& s, ColorTransform color,
                         const CoefficientSink<int32_t>& put, const ProgressSink& progress, float* lo, float* hi);

// Rows padded by repeating the last column and row (Fit::kPad) or resized
// band by band to the padded size (Fit::kResample, as build_transform's
// whole resize, bit for bit), pushed through one streaming float
// decomposer per channel of `layout`. Memory: a few rows per level, plus
// (resample) a band of input rows.
void build_float_layout_slice(RowReader& rows, const BalancedScheme& scheme, Layout layout, Fit fit,
                              const SliceShape& s, const CoefficientSink<float>& put, const ProgressSink& progress);

// The slice read whole and transformed by build_transform with `o` (its
// levels resolved), every padded row then handed on. `source` names the
// slice in build_transform's refusals.
void build_whole_slice(RowReader& rows, const SliceInfo& info, const BuildOptions& o, const std::string& source,
                       const SliceShape& s, const CoefficientSink<float>& put, const ProgressSink& progress);

}  // namespace lw
