// OpenEXR and std::istream reading from a ByteSource instead of a file: a
// store in memory or behind a URL reads like a local one.
#pragma once
#include <ImfIO.h>

#include <cstdint>
#include <memory>
#include <streambuf>
#include <vector>

#include "store/byte_source.h"

namespace lw {

// Imf::IStream over a source. OpenEXR reads headers and offset tables a few
// bytes at a time, so reads go through a small window of the source (one
// read_at per 64 KiB, not one per field). One stream per thread: it has a
// position, the source does not.
class ExrInputStream : public Imf::IStream {
 public:
  explicit ExrInputStream(std::shared_ptr<const ByteSource> source);
  bool read(char c[], int n) override;  // throws Iex::InputExc at the end of the source
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = pos; }

 private:
  std::shared_ptr<const ByteSource> source_;
  uint64_t pos_ = 0;
  uint64_t window_at_ = 0;  // source offset of window_[0]
  std::vector<char> window_;
};

// A std::streambuf over a source (read-only, seekable), for code that walks
// bytes with std::istream.
class SourceStreamBuf : public std::streambuf {
 public:
  explicit SourceStreamBuf(const ByteSource& source);

 protected:
  int_type underflow() override;
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override;
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override;

 private:
  const ByteSource& source_;
  uint64_t base_ = 0;  // source offset of eback()
  std::vector<char> buffer_;
};

}  // namespace lw
