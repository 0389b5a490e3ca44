// A 32-bit rANS entropy coder: 16-bit renormalisation, 15-bit probabilities.
//
// rANS decodes in the order opposite to encoding, but the models adapt in
// decoding order. So the encoder first walks the symbols forward, asking the
// same models the decoder will, and records (start, frequency) pairs; finish()
// then codes them backwards. The decoder is a plain forward loop.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace lw::codec {

constexpr int kProbBits = 15;
constexpr uint32_t kProbScale = uint32_t{1} << kProbBits;
constexpr uint32_t kRansLow = uint32_t{1} << 16;  // state lives in [kRansLow, 2^32)

class RansEncoder {
 public:
  void clear() { symbols_.clear(); }
  void reserve(size_t n) { symbols_.reserve(n); }

  // One symbol occupying [start, start + freq) of kProbScale; freq >= 1.
  void put(uint32_t start, uint32_t freq) { symbols_.push_back(start << 16 | freq); }

  // For a hot loop: room for up to n more symbols, written through the
  // pointer returned as put() would (start << 16 | freq); then close() with
  // the pointer past the last one written.
  uint32_t* open(size_t n) {
    const size_t at = symbols_.size();
    symbols_.resize(at + n);
    return symbols_.data() + at;
  }
  void close(const uint32_t* end) { symbols_.resize(static_cast<size_t>(end - symbols_.data())); }

  // Appends the coded stream: the final state (4 bytes, little-endian) and
  // then 16-bit little-endian words, in the order the decoder reads them.
  void finish(std::vector<uint8_t>* out);
  // The same for two encoders at once (the same bytes as a->finish(out_a),
  // b->finish(out_b)), interleaved so that the CPU overlaps their chains.
  static void finish_pair(RansEncoder* a, std::vector<uint8_t>* out_a, RansEncoder* b, std::vector<uint8_t>* out_b);

 private:
  std::vector<uint32_t> symbols_;  // start << 16 | freq (freq <= 2^15 fits)
  std::vector<uint16_t> words_;
};

// Decodes from [begin, end), which must be followed by at least
// kRansReadAhead(values) readable bytes (zeros, say): advance() does not test
// for the end, so that the decoder's loop stays short. The caller tests
// overrun() at least every `values` values (each reads at most 2 bytes per
// symbol, 2 symbols) and finished() at the end, which also checks that the
// state came back to where the encoder started: that catches most corruption.
constexpr size_t kRansReadAhead(size_t values) { return 4 * values + 8; }

class RansDecoder {
 public:
  RansDecoder() = default;
  RansDecoder(const uint8_t* begin, const uint8_t* end) : pos_(begin), end_(end) {
    if (end_ - pos_ < 4) {
      pos_ = end_ + 1;  // overrun
      return;
    }
    state_ = uint32_t{pos_[0]} | uint32_t{pos_[1]} << 8 | uint32_t{pos_[2]} << 16 | uint32_t{pos_[3]} << 24;
    pos_ += 4;
    if (state_ < kRansLow) {  // no encoder leaves this; keep the arithmetic in range
      state_ = kRansLow;
      pos_ = end_ + 1;
    }
  }

  uint32_t slot() const { return state_ & (kProbScale - 1); }

  // Consumes the symbol [start, start + freq) that contains slot().
  void advance(uint32_t start, uint32_t freq) {
    const uint32_t x = freq * (state_ >> kProbBits) + slot() - start;
    // Renormalise without a branch: it is needed every few symbols, at
    // random, so a jump would be mispredicted often. GCC makes one of the
    // plain ?: form whatever it is told, hence the conditional moves by hand.
    uint16_t word;  // the next 16-bit little-endian word, in one load
    std::memcpy(&word, pos_, 2);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    word = static_cast<uint16_t>(word >> 8 | word << 8);
#endif
    const uint32_t shifted = x << 16 | word;
#if defined(__x86_64__) && defined(__GNUC__)
    const uint8_t* const next = pos_ + 2;
    state_ = x;
    asm("cmpl %[low], %[x]\n\t"
        "cmovbl %[shifted], %[state]\n\t"
        "cmovbq %[next], %[pos]"
        : [state] "+r"(state_), [pos] "+r"(pos_)
        : [x] "r"(x), [shifted] "r"(shifted), [next] "r"(next), [low] "i"(kRansLow)
        : "cc");
#else
    const bool renormalise = x < kRansLow;
    state_ = renormalise ? shifted : x;
    pos_ += renormalise ? 2 : 0;
#endif
  }

  bool overrun() const { return pos_ > end_; }
  bool finished() const { return pos_ == end_ && state_ == kRansLow; }

 private:
  const uint8_t* pos_ = nullptr;
  const uint8_t* end_ = nullptr;
  uint32_t state_ = kRansLow;
};

}  // namespace lw::codec
