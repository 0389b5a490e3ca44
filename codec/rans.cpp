#include "codec/rans.h"

namespace lw::codec {

void RansEncoder::finish(std::vector<uint8_t>* out) {
  words_.clear();
  uint32_t state = kRansLow;
  for (size_t i = symbols_.size(); i-- > 0;) {
    const uint32_t start = symbols_[i] >> 16;
    const uint32_t freq = symbols_[i] & 0xffff;
    // Renormalise so that the coded state stays below 2^32.
    const uint32_t limit = ((kRansLow >> kProbBits) << 16) * freq;
    if (state >= limit) {
      words_.push_back(static_cast<uint16_t>(state));
      state >>= 16;
    }
    state = ((state / freq) << kProbBits) + (state % freq) + start;
  }
  for (int b = 0; b < 4; ++b) out->push_back(static_cast<uint8_t>(state >> (8 * b)));
  for (size_t i = words_.size(); i-- > 0;) {
    out->push_back(static_cast<uint8_t>(words_[i]));
    out->push_back(static_cast<uint8_t>(words_[i] >> 8));
  }
}

}  // namespace lw::codec
