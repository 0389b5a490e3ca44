// Rows in, rows out, for the reversible integer transform: the same
// contract as StreamingDecomposer (streaming_decompose.h), computed with
// the lifting steps of lifting_kernels.h. Heightwise, each lifting step's
// output is a stream of rows kept in a small ring; a row of a step is
// computed as soon as the rows it reads exist, so memory is a few rows per
// step and level. Bit-identical to BalancedTransform2D<int32_t>.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "wavelet/lifting_kernels.h"

namespace lw {

class IntegerStreamingDecomposer {
 public:
  using Sink = std::function<void(int y, int x, int width, const int32_t* samples)>;

  // first_level, first_row: a band of a distributed build, as in
  // StreamingDecomposer (streaming_decompose.h); every emitted sample is the
  // whole-image value.
  IntegerStreamingDecomposer(const BalancedScheme& scheme, int width, int height, int levels, Sink sink,
                             int first_level = 1, int first_row = 0);
  ~IntegerStreamingDecomposer();

  void push_row(const int32_t* row);
  bool done() const;

 private:
  struct Stage;
  void push(size_t level, const int32_t* row);
  std::vector<std::unique_ptr<Stage>> stages_;
  Sink sink_;
};

}  // namespace lw
