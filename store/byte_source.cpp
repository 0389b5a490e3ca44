#include "store/byte_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/io_error.h"
#include "store/remote/http_byte_source.h"
#include "store/remote/url.h"

namespace lw {

void ByteSource::read_ranges(const std::vector<ByteRange>& ranges) const {
  for (const ByteRange& r : ranges)
    if (read_at(r.offset, r.size, r.dst) != r.size)
      throw IoError(name(), "truncated (" + std::to_string(r.size) + " bytes at " + std::to_string(r.offset) +
                                " run past the end of " + std::to_string(size()) + ")");
}

std::vector<uint8_t> ByteSource::read_bytes(uint64_t offset, size_t n) const {
  std::vector<uint8_t> out(n);
  out.resize(read_at(offset, n, out.data()));
  return out;
}

FileByteSource::FileByteSource(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    ::close(fd_);
    throw IoError(path, std::string("cannot open: ") + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd_);
    throw IoError(path, "not a regular file");
  }
  size_ = static_cast<uint64_t>(st.st_size);
}

FileByteSource::~FileByteSource() {
  if (fd_ >= 0) ::close(fd_);
}

size_t FileByteSource::read_at(uint64_t offset, size_t n, void* dst) const {
  size_t done = 0;
  while (done < n) {
    const ssize_t got = ::pread(fd_, static_cast<uint8_t*>(dst) + done, n - done, static_cast<off_t>(offset + done));
    if (got < 0) {
      if (errno == EINTR) continue;
      throw IoError(path_, std::string("cannot read: ") + std::strerror(errno));
    }
    if (got == 0) break;  // the end of the file
    done += static_cast<size_t>(got);
  }
  return done;
}

MemoryByteSource::MemoryByteSource(std::vector<uint8_t> bytes, std::string name)
    : bytes_(std::move(bytes)), name_(std::move(name)) {}

MemoryByteSource::MemoryByteSource(const uint8_t* data, size_t size, std::string name)
    : bytes_(data, data + size), name_(std::move(name)) {}

size_t MemoryByteSource::read_at(uint64_t offset, size_t n, void* dst) const {
  if (offset >= bytes_.size()) return 0;
  const size_t got = static_cast<size_t>(std::min<uint64_t>(n, bytes_.size() - offset));
  if (got > 0) std::memcpy(dst, bytes_.data() + offset, got);  // dst may be null for 0 bytes (an empty index)
  return got;
}

std::shared_ptr<const ByteSource> open_byte_source(const std::string& location) {
  if (is_remote_location(location)) return std::make_shared<HttpByteSource>(location);
  return std::make_shared<FileByteSource>(location);
}

}  // namespace lw
