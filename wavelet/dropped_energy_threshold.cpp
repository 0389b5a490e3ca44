#include "wavelet/dropped_energy_threshold.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace lw {
namespace {

constexpr int kInfBucket = 0x7F80;  // +inf's top 16 bits: finite values lie below

float value_of(uint32_t key) {
  float v;
  std::memcpy(&v, &key, sizeof v);
  return v;
}

}  // namespace

DroppedEnergyThreshold::DroppedEnergyThreshold() : top_(1 << 16) {}

double DroppedEnergyThreshold::energy(const Bucket& b, uint32_t any_key) {
  const int e = std::max<int>(1, static_cast<int>((any_key >> 23) & 0xFF));  // subnormals scale as exponent 1
  return std::ldexp(static_cast<double>(b.squares), 2 * (e - 150));
}

void DroppedEnergyThreshold::begin_pass() {
  pass_bucket_ = first_count_ < 0 ? -1 : wanted_bucket_;
  if (first_count_ >= 0 && pass_bucket_ < 0) throw std::logic_error("DroppedEnergyThreshold: no pass is needed");
  if (pass_bucket_ >= 0) low_.assign(1 << 16, Bucket());
}

void DroppedEnergyThreshold::end_pass() {
  ++passes_;
  if (pass_bucket_ < 0) {
    first_count_ = 0;
    for (const Bucket& b : top_) first_count_ += b.count;
    return;
  }
  long long seen = 0;
  for (const Bucket& b : low_) seen += b.count;
  if (seen != top_[pass_bucket_].count)
    throw std::logic_error("DroppedEnergyThreshold: a pass saw " + std::to_string(seen) + " values of a bucket, not " +
                           std::to_string(top_[pass_bucket_].count));
  resolved_[pass_bucket_] = std::move(low_);
  low_.clear();
  pass_bucket_ = wanted_bucket_ = -1;
}

DroppedEnergyThreshold::Choice DroppedEnergyThreshold::choose(double eps2) const {
  if (first_count_ < 0) throw std::logic_error("DroppedEnergyThreshold: the first pass is not done");
  Choice c;
  for (int k = 0; k < kInfBucket; ++k) {
    if (top_[k].count == 0) continue;
    const double e = energy(top_[k], static_cast<uint32_t>(k) << 16);
    if (c.below + e >= eps2) {
      c.bucket = k;
      return c;
    }
    c.below += e;
  }
  return c;  // every finite magnitude can go
}

bool DroppedEnergyThreshold::resolved(double eps) {
  const Choice c = choose(eps * eps);
  if (c.bucket < 0 || resolved_.count(c.bucket)) return true;
  wanted_bucket_ = c.bucket;
  return false;
}

void DroppedEnergyThreshold::finish(double eps2, const Choice& c, float* tau, long long* kept) const {
  long long above = 0;  // values in the buckets over the chosen one (or +inf)
  for (int k = c.bucket < 0 ? kInfBucket : c.bucket + 1; k < (1 << 16); ++k) above += top_[k].count;
  if (c.bucket < 0) {
    *tau = INFINITY;
    *kept = above;
    return;
  }
  const auto it = resolved_.find(c.bucket);
  if (it == resolved_.end()) throw std::logic_error("DroppedEnergyThreshold: the threshold's bucket needs a pass");
  const std::vector<Bucket>& low = it->second;
  Bucket partial;  // the bucket's values up to and including digit d
  for (int d = 0; d < (1 << 16); ++d) {
    if (low[d].count == 0) continue;
    partial.count += low[d].count;
    partial.squares += low[d].squares;
    const uint32_t key = static_cast<uint32_t>(c.bucket) << 16 | static_cast<uint32_t>(d);
    if (c.below + energy(partial, key) >= eps2) {  // digit d's run would reach eps^2: it stays
      *tau = value_of(key);
      *kept = above + top_[c.bucket].count - (partial.count - low[d].count);
      return;
    }
  }
  throw std::logic_error("DroppedEnergyThreshold: the bucket's digits do not sum to the bucket");
}

float DroppedEnergyThreshold::threshold(double eps) {
  float tau;
  long long k;
  finish(eps * eps, choose(eps * eps), &tau, &k);
  return tau;
}

long long DroppedEnergyThreshold::kept(double eps) {
  float tau;
  long long k;
  finish(eps * eps, choose(eps * eps), &tau, &k);
  return k;
}

}  // namespace lw
