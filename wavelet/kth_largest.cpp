#include "wavelet/kth_largest.h"

#include <algorithm>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>

namespace lw {

KthLargest::KthLargest(long long count, long long k, size_t collect_limit)
    : k_(k), candidates_(count), collect_limit_(std::max<size_t>(1, collect_limit)) {
  if (!(k >= 1 && k <= count)) throw std::invalid_argument("KthLargest: rank " + std::to_string(k) + " outside 1.." + std::to_string(count));
}

void KthLargest::begin_pass() {
  seen_ = 0;
  collecting_ = static_cast<unsigned long long>(candidates_) <= collect_limit_;
  if (collecting_) {
    collected_.clear();
    collected_.reserve(static_cast<size_t>(candidates_));
  } else {
    histogram_.assign(1 << 16, 0);
  }
}

void KthLargest::end_pass() {
  ++passes_;
  if (seen_ != candidates_)
    throw std::logic_error("KthLargest: a pass saw " + std::to_string(seen_) + " candidates, not " +
                           std::to_string(candidates_));
  if (collecting_) {
    std::nth_element(collected_.begin(), collected_.begin() + (k_ - 1), collected_.end(), std::greater<double>());
    value_ = collected_[static_cast<size_t>(k_ - 1)];
    std::vector<double>().swap(collected_);
    done_ = true;
    return;
  }
  // The digit of the k-th largest: walk the buckets from the top.
  int digit = 0xFFFF;
  for (; digit > 0 && histogram_[digit] < k_; --digit) k_ -= histogram_[digit];
  candidates_ = histogram_[digit];
  prefix_ = ((prefix_shift_ < 64 ? prefix_ << 16 : 0)) | static_cast<uint64_t>(digit);
  prefix_shift_ = shift_;
  std::vector<long long>().swap(histogram_);
  if (shift_ == 0) {  // every bit known: all candidates are this one value
    std::memcpy(&value_, &prefix_, sizeof value_);
    done_ = true;
    return;
  }
  shift_ -= 16;
}

}  // namespace lw
