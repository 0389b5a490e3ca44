// Bytes by offset from anywhere a store can live: a local file (pread), a
// buffer in memory, a URL (store/remote/). Sources hold no seek position, so one
// source serves every thread at once; formats (store/lws, store/exr) read
// through them and never open files themselves.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/io_error.h"

namespace lw {

// The bytes behind a source are no longer the ones it opened (a URL
// replaced on its server: If-Match failed). Nothing of the new file was
// mixed in; long-lived readers (the viewer) open the store again.
class SourceChangedError : public IoError {
 public:
  using IoError::IoError;
};

// One piece of a vectored read: `size` bytes from `offset` into `dst`.
struct ByteRange {
  uint64_t offset = 0;
  size_t size = 0;
  void* dst = nullptr;
};

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // What messages call the source: a path, or a URL.
  virtual const std::string& name() const = 0;
  // Bytes in the source, as it was when opened.
  virtual uint64_t size() const = 0;
  // Up to `n` bytes from `offset` into `dst`; fewer only where the source
  // ends (0 at or past its end). Thread-safe. Throws IoError naming the
  // source on a read error.
  virtual size_t read_at(uint64_t offset, size_t n, void* dst) const = 0;
  // Every range in full, in any order: a remote source fetches them
  // together, a local one reads them one by one. Throws IoError when one
  // cannot be read or runs past the end ("truncated").
  virtual void read_ranges(const std::vector<ByteRange>& ranges) const;

  // Convenience: `n` bytes from `offset`, fewer at the end.
  std::vector<uint8_t> read_bytes(uint64_t offset, size_t n) const;
};

// A local file, read with pread. Throws IoError: no such file, no
// permission, a folder or other non-regular file.
class FileByteSource : public ByteSource {
 public:
  explicit FileByteSource(const std::string& path);
  ~FileByteSource() override;
  FileByteSource(const FileByteSource&) = delete;
  FileByteSource& operator=(const FileByteSource&) = delete;

  const std::string& name() const override { return path_; }
  uint64_t size() const override { return size_; }
  size_t read_at(uint64_t offset, size_t n, void* dst) const override;
  // The open file (a merge copies from it with copy_file_range); owned here.
  int fd() const { return fd_; }

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

// Bytes held in memory (tests, fuzzers, a store fetched whole).
class MemoryByteSource : public ByteSource {
 public:
  MemoryByteSource(std::vector<uint8_t> bytes, std::string name);
  MemoryByteSource(const uint8_t* data, size_t size, std::string name);

  const std::string& name() const override { return name_; }
  uint64_t size() const override { return bytes_.size(); }
  size_t read_at(uint64_t offset, size_t n, void* dst) const override;

 private:
  std::vector<uint8_t> bytes_;
  std::string name_;
};

// The source for a store's location: http://, https:// and s3:// URLs
// (store/remote/http_byte_source.h, with the process's request_options()),
// else a local path.
std::shared_ptr<const ByteSource> open_byte_source(const std::string& location);

}  // namespace lw
