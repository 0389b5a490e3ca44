// Raw (uncoded) bits: LSB-first into bytes, through a 64-bit buffer. The
// coefficient coder puts what no model can predict here (signs, the low bits
// of large magnitudes), beside its rANS stream.
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__BMI2__)
#include <immintrin.h>
#endif

namespace lw::codec {

// Loads 8 bytes as a little-endian word, whatever the host.
inline uint64_t load_le64(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  v = __builtin_bswap64(v);
#endif
  return v;
}

class BitWriter {
 public:
  // Appends to *out (which it resizes as it goes; flush() trims it).
  explicit BitWriter(std::vector<uint8_t>* out) : out_(out), pos_(out->size()) { out_->resize(pos_ + kSlack); }

  // Makes room for `bits` more bits, so that that many put() no longer grow
  // the buffer (an optimisation only: put() grows it when needed).
  void reserve(size_t bits) {
    if (out_->size() < pos_ + bits / 8 + kSlack) out_->resize(pos_ + bits / 8 + kSlack);
  }

  // n <= 32; the bits of `value` above n must be zero. Branch-free but for
  // the (predictable) room test: fewer than 8 bits are held between calls,
  // the whole bytes go out with one 8-byte store.
  void put(uint32_t value, int n) {
    if (__builtin_expect(pos_ + 8 > out_->size(), 0)) out_->resize(2 * out_->size() + kSlack);
    buf_ |= static_cast<uint64_t>(value) << count_;
    count_ += n;
    store_le64(out_->data() + pos_, buf_);
    const int bytes = count_ >> 3;
    pos_ += static_cast<size_t>(bytes);
    buf_ >>= 8 * bytes;
    count_ &= 7;
  }

  // Writes the last partial byte, zero-padded, and trims the vector to what
  // was written.
  void flush() {
    if (pos_ + 8 > out_->size()) out_->resize(pos_ + kSlack);
    if (count_ > 0) out_->data()[pos_++] = static_cast<uint8_t>(buf_);
    out_->resize(pos_);
    buf_ = 0;
    count_ = 0;
  }

 private:
  static constexpr size_t kSlack = 64;
  static void store_le64(uint8_t* p, uint64_t v) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    v = __builtin_bswap64(v);
#endif
    std::memcpy(p, &v, 8);
  }
  std::vector<uint8_t>* out_;
  size_t pos_;
  uint64_t buf_ = 0;
  int count_ = 0;
};

// Reads what BitWriter wrote from [begin, end), which must be followed by at
// least kBitReadAhead(bits) readable bytes (zeros, say): get() does not test
// for the end, so that the decoder's loop stays short. The caller tests
// overrun() at least every `bits` bits read, and finished() at the end.
constexpr size_t kBitReadAhead(size_t bits) { return bits / 8 + 24; }

class BitReader {
 public:
  BitReader() = default;
  BitReader(const uint8_t* begin, const uint8_t* end) : begin_(begin), pos_(begin), end_(end) {}

  // n <= 32.
  uint32_t get(int n) {
    if (count_ < n) hold();
    return get_held(n);
  }

  // Tops the buffer up to at least 56 bits, without a branch: loads the
  // whole bytes that fit beside the bits held. The bits above count_ are the
  // next bytes' bits, which the next load ORs in again at the same places,
  // so no mask is needed.
  void hold() {
    buf_ |= load_le64(pos_) << count_;
    const int bytes = (63 - count_) >> 3;
    pos_ += bytes;
    count_ += 8 * bytes;
  }

  // n bits (<= 32) of those hold() made sure of.
  uint32_t get_held(int n) {
#if defined(__BMI2__)
    const uint32_t v = static_cast<uint32_t>(_bzhi_u64(buf_, static_cast<unsigned>(n)));
#else
    const uint32_t v = static_cast<uint32_t>(buf_ & ((uint64_t{1} << n) - 1));
#endif
    buf_ >>= n;
    count_ -= n;
    return v;
  }

  // Bits read so far.
  size_t consumed() const { return 8 * static_cast<size_t>(pos_ - begin_) - count_; }
  bool overrun() const { return consumed() > 8 * static_cast<size_t>(end_ - begin_); }

  // True when the reads used exactly the bytes there are, and the padding bits
  // of the last byte are zero: what a BitWriter would have left.
  bool finished() const {
    const size_t bits = consumed(), size = static_cast<size_t>(end_ - begin_);
    if ((bits + 7) / 8 != size) return false;
    return bits % 8 == 0 || (end_[-1] >> (bits % 8)) == 0;
  }

 private:
  const uint8_t* begin_ = nullptr;
  const uint8_t* pos_ = nullptr;
  const uint8_t* end_ = nullptr;
  uint64_t buf_ = 0;
  int count_ = 0;
};

}  // namespace lw::codec
