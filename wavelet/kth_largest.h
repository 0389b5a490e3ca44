// The k-th largest of a stream of non-negative magnitudes, exactly, in
// memory that does not grow with the stream: a radix selection over the
// values' bit patterns (for non-negative IEEE doubles, +inf included, the
// order of the patterns is the order of the values), 16 bits a pass from the
// top. When the bucket holding the k-th value has few enough members, the
// next pass collects them and picks it with nth_element. The stream is fed
// again for every pass, in any order, but the same multiset each time: the
// result is keep_fraction_threshold's (wavelet/compression.h) on the whole
// set, ties and all, for a fraction of coefficients that never fits in
// memory at once (`lenswave compress`, `roi --keep`).
//
//   KthLargest sel(count, k);
//   while (!sel.done()) { sel.begin_pass(); for (double m : stream) sel.add(m); sel.end_pass(); }
//   double tau = sel.value();
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lw {

class KthLargest {
 public:
  // k-th largest (1-based) of `count` values; 1 <= k <= count. A pass
  // collects at most `collect_limit` values (8 bytes each).
  KthLargest(long long count, long long k, size_t collect_limit = size_t{1} << 22);

  bool done() const { return done_; }
  void begin_pass();
  // One value of the stream: >= 0 or +inf (NaN is an error the caller
  // avoids: it has no place in the order).
  void add(double magnitude) {
    uint64_t key;
    static_assert(sizeof key == sizeof magnitude);
    __builtin_memcpy(&key, &magnitude, sizeof key);
    if (prefix_shift_ < 64 && (key >> prefix_shift_) != prefix_) return;
    if (collecting_) collected_.push_back(magnitude);
    else ++histogram_[(key >> shift_) & 0xFFFF];
    ++seen_;
  }
  // Throws std::logic_error when the pass did not see the values the
  // previous ones did (a stream that changed between passes).
  void end_pass();
  double value() const { return value_; }
  int passes() const { return passes_; }

 private:
  long long k_;               // rank still wanted among the values matching prefix_
  long long candidates_;      // values matching prefix_ (from the previous pass)
  size_t collect_limit_;
  uint64_t prefix_ = 0;       // the bits above prefix_shift_ the k-th value has
  int prefix_shift_ = 64;     // 64: no prefix yet
  int shift_ = 48;            // the digit counted this pass
  bool collecting_ = false, done_ = false;
  long long seen_ = 0;
  int passes_ = 0;
  double value_ = 0;
  std::vector<long long> histogram_;
  std::vector<double> collected_;
};

}  // namespace lw
