#include "store/exr/exr_stream.h"

#include <Iex.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace lw {

namespace {
constexpr size_t kWindow = 64u << 10;
}

ExrInputStream::ExrInputStream(std::shared_ptr<const ByteSource> source)
    : Imf::IStream(source->name().c_str()), source_(std::move(source)) {}

bool ExrInputStream::read(char c[], int n) {
  if (n < 0) throw Iex::InputExc("negative read size");
  const size_t want = static_cast<size_t>(n);
  size_t got = 0;
  if (want >= kWindow) {
    got = source_->read_at(pos_, want, c);  // large reads (tile data) skip the window
  } else {
    if (pos_ < window_at_ || pos_ + want > window_at_ + window_.size()) {
      window_.resize(kWindow);
      window_.resize(source_->read_at(pos_, kWindow, window_.data()));
      window_at_ = pos_;
    }
    got = std::min<uint64_t>(want, window_at_ + window_.size() - pos_);
    std::memcpy(c, window_.data() + (pos_ - window_at_), got);
  }
  if (got != want)
    throw Iex::InputExc("Early end of file: read " + std::to_string(got) + " out of " + std::to_string(want) +
                        " requested bytes.");
  pos_ += want;
  return pos_ < source_->size();
}

SourceStreamBuf::SourceStreamBuf(const ByteSource& source) : source_(source), buffer_(kWindow) {
  setg(buffer_.data(), buffer_.data(), buffer_.data());
}

SourceStreamBuf::int_type SourceStreamBuf::underflow() {
  if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
  base_ += static_cast<uint64_t>(egptr() - eback());
  const size_t n = source_.read_at(base_, buffer_.size(), buffer_.data());
  setg(buffer_.data(), buffer_.data(), buffer_.data() + n);
  return n == 0 ? traits_type::eof() : traits_type::to_int_type(*gptr());
}

SourceStreamBuf::pos_type SourceStreamBuf::seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) {
  const long long here = static_cast<long long>(base_) + (gptr() - eback());
  const long long to = dir == std::ios_base::beg   ? off
                       : dir == std::ios_base::cur ? here + off
                                                   : static_cast<long long>(source_.size()) + off;
  if (to < 0) return pos_type(off_type(-1));
  const long long held = egptr() - eback();
  if (to >= static_cast<long long>(base_) && to <= static_cast<long long>(base_) + held) {
    setg(eback(), eback() + (to - static_cast<long long>(base_)), egptr());
  } else {
    base_ = static_cast<uint64_t>(to);
    setg(buffer_.data(), buffer_.data(), buffer_.data());
  }
  return pos_type(to);
}

SourceStreamBuf::pos_type SourceStreamBuf::seekpos(pos_type pos, std::ios_base::openmode which) {
  return seekoff(off_type(pos), std::ios_base::beg, which);
}

}  // namespace lw
