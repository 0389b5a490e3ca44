#include "codec/rans.h"

namespace lw::codec {
namespace {

// One backward coding step: state <- C(state, symbol), renormalising first
// (so that the coded state stays below 2^32) into *words, branch-free.
inline void code_step(uint32_t* state_io, uint32_t symbol, uint16_t** words) {
  const uint32_t start = symbol >> 16;
  const uint32_t freq = symbol & 0xffff;
  const uint32_t limit = ((kRansLow >> kProbBits) << 16) * freq;
  uint32_t state = *state_io;
  const bool renormalise = state >= limit;
  **words = static_cast<uint16_t>(state);
  *words += renormalise ? 1 : 0;
  state = renormalise ? state >> 16 : state;
  *state_io = ((state / freq) << kProbBits) + (state % freq) + start;
}

// The final state, then the words in the order the decoder reads them.
void emit(uint32_t state, const uint16_t* words, const uint16_t* words_end, std::vector<uint8_t>* out) {
  const size_t n = static_cast<size_t>(words_end - words);
  const size_t at = out->size();
  out->resize(at + 4 + 2 * n);
  uint8_t* p = out->data() + at;
  for (int b = 0; b < 4; ++b) *p++ = static_cast<uint8_t>(state >> (8 * b));
  for (size_t i = n; i-- > 0;) {
    *p++ = static_cast<uint8_t>(words[i]);
    *p++ = static_cast<uint8_t>(words[i] >> 8);
  }
}

}  // namespace

void RansEncoder::finish(std::vector<uint8_t>* out) {
  words_.resize(symbols_.size() + 1);  // at most one word a symbol
  uint16_t* w = words_.data();
  uint32_t state = kRansLow;
  for (size_t i = symbols_.size(); i-- > 0;) code_step(&state, symbols_[i], &w);
  emit(state, words_.data(), w, out);
}

void RansEncoder::finish_pair(RansEncoder* a, std::vector<uint8_t>* out_a, RansEncoder* b,
                              std::vector<uint8_t>* out_b) {
  a->words_.resize(a->symbols_.size() + 1);
  b->words_.resize(b->symbols_.size() + 1);
  uint16_t* wa = a->words_.data();
  uint16_t* wb = b->words_.data();
  uint32_t sa = kRansLow, sb = kRansLow;
  size_t ia = a->symbols_.size(), ib = b->symbols_.size();
  const uint32_t* const pa = a->symbols_.data();
  const uint32_t* const pb = b->symbols_.data();
  while (ia > 0 && ib > 0) {
    code_step(&sa, pa[--ia], &wa);
    code_step(&sb, pb[--ib], &wb);
  }
  while (ia > 0) code_step(&sa, pa[--ia], &wa);
  while (ib > 0) code_step(&sb, pb[--ib], &wb);
  emit(sa, a->words_.data(), wa, out_a);
  emit(sb, b->words_.data(), wb, out_b);
}

}  // namespace lw::codec
