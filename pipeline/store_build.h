// Builds a store from a slice source: the preprocessor behind `lenswave
// build`. Every layout and fit streams (rows in from the reader, tiles out
// to the writer), so memory stays a few rows per level plus the unfinished
// tiles, whatever the image size; slices are built in parallel. An OpenEXR
// store keeps its tiles in the order they were written: a standard,
// nonstandard or resampled slice finishes them in another order than the
// whole-slice build wrote them, so its tiles go to a tile part next to the
// output first and are copied, coded, in that order.
#pragma once
#include <array>
#include <functional>
#include <optional>
#include <string>

#include "io/slice_source.h"
#include "pipeline/reconstruct.h"
#include "pipeline/transform_build.h"

namespace lw {

struct StoreBuildOptions {
  BuildOptions build;                // filter, levels, fit, layout, threads, tile size
  ExrCompression compression = ExrCompression::kZip;  // OpenEXR stores
  // Unset: chosen (see resolve_store_kind). codec: kCompact (.lws) | kExr
  // (float32 OpenEXR, .exr); color: kNone is asked for, not chosen.
  std::optional<StoreCodec> codec;
  std::optional<TransformKind> transform;
  std::optional<ColorTransform> color;
  bool allow_nonfinite = false;      // store NaN/Inf instead of refusing them
  int first_slice = 0, last_slice = -1;  // inclusive range of slices to build (-1: the last)
  // Called now and then with the phase (0: checking the input, 1: building),
  // the samples done in that phase and its total.
  std::function<void(int phase, long long done, long long total)> progress;
  std::array<float, 3> spacing = {0, 0, 0};  // voxel size override (0: the input's)
  // > 0: also transformed along z over groups of 2^levels slices
  // (pipeline/depthwise_build.h); the filter empty: haar.
  int depthwise_levels = 0;
  std::string depthwise_filter;
  int depthwise_context = 0;  // the z transform covers the level-D context only (0: everything)
  // Standard and nonstandard layouts and --fit resample stream by default
  // (memory: a few rows per level); true builds each slice whole in memory
  // instead, the reference the streamed build equals byte for byte (tests,
  // benchmarks).
  bool whole_slices = false;
};

struct StoreBuildStats {
  int slices = 0;
  int levels = 0;
  double seconds = 0;
  double megapixels = 0;  // input samples per channel, all slices
};

// What a build writes: the codec from the option or the output's extension
// (.exr: OpenEXR, .lws: compact), the integer transform by default for
// 8/16-bit input in a compact store with the lossless balanced layout, the
// colour transform by default for its RGB(A). Throws IoError for
// combinations that cannot be (an integer transform in an OpenEXR store,
// float input, a colour transform of gray).
struct StoreKind {
  StoreCodec codec = StoreCodec::kCompact;
  TransformKind transform = TransformKind::kInteger;
  ColorTransform color = ColorTransform::kNone;
};
StoreKind resolve_store_kind(const StoreBuildOptions& o, const SliceInfo& info, const std::string& out);

// The colour transform a compact integer RGB build uses unless told.
constexpr ColorTransform kDefaultColor = ColorTransform::kRct;

// The command line's and Python's words for what a build writes, into `o`:
// compression "zip" | "zips" | "piz" | "none"; codec "lw" | "exr", transform
// "integer" | "float", color "rct" | "ycocg-r" | "none", each empty for
// "choose". A word that is none of these throws IoError naming the output
// (the message build_store gave when these were strings).
void parse_store_choices(const std::string& compression, const std::string& codec, const std::string& transform,
                         const std::string& color, const std::string& out, StoreBuildOptions* o);

// What a build settles before it reads a pixel: what it writes, the filter
// set, the depth, each part's header. build_store and the distributed
// build (pipeline/build_plan.h, build_task.h) share it, so a task's tiles
// and headers are the one-machine build's. Throws IoError.
struct ResolvedBuild {
  StoreKind kind;
  const FilterSet* filters = nullptr;
  int levels = 0;
  std::array<double, 2> gains = {1, 1};  // the integer transform's detail gains (header)
  bool streaming = false;                // balanced layout, padded fit: the streaming builders
  // Slice z's header, its value range 0..0 (known once its pixels are read).
  PartHeader header(const SliceSource& src, int z, const StoreBuildOptions& o) const;
};
ResolvedBuild resolve_build(const SliceSource& src, const std::string& out, const StoreBuildOptions& o);

// Throws IoError naming the offending file; the output then does not exist.
StoreBuildStats build_store(const SliceSource& source, const std::string& out, const StoreBuildOptions& options);

// "A-B" or "A" (inclusive, 0-based). Throws std::invalid_argument.
void parse_slice_range(const std::string& s, int* first, int* last);

}  // namespace lw
