// The threshold of `compress --l2-error`, from a stream of weighted
// magnitudes (floats, >= 0 or +inf) in memory that does not grow with the
// stream: the smallest magnitude tau such that discarding every magnitude
// below tau leaves their sum of squares at least eps^2 once tau's own run is
// discarded too, i.e. the largest set {m < tau} whose energy stays under eps^2
// (strictly). Infinite magnitudes (the coarse image) are never discarded.
//
// A radix histogram over the floats' bit patterns (for non-negative IEEE
// floats the order of the patterns is the order of the values): one pass
// counts the top 16 bits, with each bucket's sum of squares held exactly
// (a bucket's values share one exponent, so their squares are integers
// times one power of two: a 128-bit integer sum); a second pass, for each
// eps whose threshold falls in a bucket not yet resolved, does the low 16
// bits of that bucket. Energies below a bucket are summed from the smallest
// bucket up, in doubles: the same value whatever the order of the stream,
// so a whole-slice and a streamed pass give the same threshold.
//
//   DroppedEnergyThreshold sel;
//   sel.begin_pass(); for (float m : stream) sel.add(m); sel.end_pass();   // once
//   while (!sel.resolved(eps)) { sel.begin_pass(); for (float m : stream) sel.add(m); sel.end_pass(); }
//   float tau = sel.threshold(eps);
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <vector>

namespace lw {

class DroppedEnergyThreshold {
 public:
  DroppedEnergyThreshold();

  void begin_pass();
  void add(float magnitude) {
    uint32_t key;
    static_assert(sizeof key == sizeof magnitude);
    __builtin_memcpy(&key, &magnitude, sizeof key);
    if (pass_bucket_ < 0) {
      top_[key >> 16].add(key);
    } else if (static_cast<int>(key >> 16) == pass_bucket_) {
      low_[key & 0xFFFF].add(key);
    }
  }
  // Throws std::logic_error when a pass saw other values than the first.
  void end_pass();

  // Whether threshold(eps) is known without another pass (after the first).
  bool resolved(double eps);
  // tau: magnitudes < tau go (+inf: every finite one goes; 0: none).
  float threshold(double eps);
  // How many magnitudes are >= threshold(eps) (kept).
  long long kept(double eps);
  int passes() const { return passes_; }

 private:
  struct Bucket {
    long long count = 0;
    unsigned __int128 squares = 0;  // sum of mantissa^2; times 2^(2 (exponent - 150))
    void add(uint32_t key) {
      const uint64_t m = mantissa(key);
      ++count;
      squares += static_cast<unsigned __int128>(m * m);
    }
  };
  static uint64_t mantissa(uint32_t key) {
    const uint32_t e = (key >> 23) & 0xFF, f = key & 0x7FFFFF;
    return e == 0 ? f : (f | 0x800000u);
  }
  static double energy(const Bucket& b, uint32_t any_key);  // the exact sum, rounded once

  struct Choice {
    int bucket = -1;          // the bucket tau falls in; -1: every finite value goes
    double below = 0;         // energy of the buckets under it
  };
  Choice choose(double eps2) const;
  // tau and kept for eps2 once its bucket's low digits are known.
  void finish(double eps2, const Choice& c, float* tau, long long* kept) const;

  std::vector<Bucket> top_, low_;
  std::map<int, std::vector<Bucket>> resolved_;  // low digits of the buckets passes did
  int pass_bucket_ = -1, wanted_bucket_ = -1;
  long long first_count_ = -1;
  int passes_ = 0;
};

}  // namespace lw
