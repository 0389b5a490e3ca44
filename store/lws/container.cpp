#include "store/lws/container.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <mutex>

#include "common/atomic_file.h"
#include "common/io_error.h"

namespace lw {

namespace {

constexpr uint8_t kMagic[8] = {'L', 'W', 'S', 'T', 'O', 'R', 'E', 0};
constexpr uint8_t kEndMagic[8] = {'L', 'W', 'E', 'N', 'D', 0, 0, 0};
constexpr uint64_t kHeaderSize = 16;
constexpr uint64_t kTrailerSize = 32;
constexpr uint64_t kBlobEntrySize = 20;  // u64 offset, u64 size, u32 crc
// The fewest index bytes a part can take: no attributes, one blob.
constexpr uint64_t kMinPartSize = 4 + 12 + kBlobEntrySize;
constexpr uint64_t kMinAttributeSize = 8;
// Keeps blob indices in int and a layout's index within reason.
constexpr uint64_t kMaxBlobsPerPart = INT_MAX;

// --- Little-endian encoding, byte by byte, so the file does not depend on
// the host's byte order or struct padding.

void append_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

void append_u64(std::vector<uint8_t>& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

void append_bytes(std::vector<uint8_t>& out, const std::string& s) {
  append_u32(out, static_cast<uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}

uint32_t load_u32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}

uint64_t load_u64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

// zlib's crc32 takes a 32-bit length: feed large buffers in pieces.
uint32_t crc_of(const uint8_t* data, size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (size > 0) {
    const size_t n = std::min<size_t>(size, 1u << 30);
    crc = crc32(crc, data, static_cast<uInt>(n));
    data += n;
    size -= n;
  }
  return static_cast<uint32_t>(crc);
}

// 0, or the errno of the failure (a short write with no errno reads as ENOSPC).
int pwrite_all(int fd, const uint8_t* data, size_t size, uint64_t offset) {
  while (size > 0) {
    const ssize_t n = ::pwrite(fd, data, size, static_cast<off_t>(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return ENOSPC;
    data += n;
    size -= static_cast<size_t>(n);
    offset += static_cast<uint64_t>(n);
  }
  return 0;
}

std::string tile_name(int part, int tx, int ty, int channel) {
  return "tile " + std::to_string(tx) + "," + std::to_string(ty) + " channel " + std::to_string(channel) +
         " of part " + std::to_string(part);
}

// Reads the index front to back; every read is checked against what is
// left, so a damaged count or length fails here instead of overrunning.
class IndexCursor {
 public:
  IndexCursor(const std::vector<uint8_t>& bytes, const std::string& path)
      : p_(bytes.data()), left_(bytes.size()), path_(path) {}

  uint64_t left() const { return left_; }
  uint32_t u32(const char* what) { return load_u32(take(4, what)); }
  uint64_t u64(const char* what) { return load_u64(take(8, what)); }
  std::string bytes(const char* what) {
    const uint32_t n = u32(what);
    const uint8_t* p = take(n, what);
    return std::string(reinterpret_cast<const char*>(p), n);
  }
  [[noreturn]] void fail(const std::string& what) const { throw IoError(path_, "damaged index (" + what + ")"); }

 private:
  const uint8_t* take(uint64_t n, const char* what) {
    if (n > left_) fail(std::string(what) + " runs past the end of the index");
    const uint8_t* p = p_;
    p_ += n;
    left_ -= n;
    return p;
  }

  const uint8_t* p_;
  uint64_t left_;
  const std::string& path_;
};

}  // namespace

// ---------------------------------------------------------------- writer

struct ContainerWriter::Impl {
  struct Slot {
    enum State : uint8_t { kEmpty, kWriting, kDone };
    uint64_t offset = 0, size = 0;
    uint32_t crc = 0;
    State state = kEmpty;
  };

  std::string path;
  AtomicFile file;
  int fd = -1;
  std::vector<ContainerPartLayout> parts;
  std::vector<std::vector<Slot>> slots;  // per part, in index order
  // Where the next blob goes: reserved with fetch_add so writes need no lock.
  std::atomic<uint64_t> end{kHeaderSize};
  std::mutex mu;  // guards the slots' states and `committed`
  bool committed = false;
  std::atomic<bool> failed{false};  // a write failed: the file is unusable

  explicit Impl(const std::string& p) : path(p), file(p) {}
  ~Impl() {
    if (fd >= 0) ::close(fd);
  }

  const ContainerPartLayout& layout(int part) const {
    if (part < 0 || part >= static_cast<int>(parts.size()))
      throw IoError(path, "internal: part " + std::to_string(part) + " is outside the container's " +
                              std::to_string(parts.size()) + " parts");
    return parts[part];
  }

  size_t slot_index(int part, int tx, int ty, int channel) const {
    const ContainerPartLayout& l = layout(part);
    if (tx < 0 || tx >= l.tiles_x || ty < 0 || ty >= l.tiles_y || channel < 0 || channel >= l.channels)
      throw IoError(path, "internal: " + tile_name(part, tx, ty, channel) + " is outside its " +
                              std::to_string(l.tiles_x) + "x" + std::to_string(l.tiles_y) + " grid of " +
                              std::to_string(l.channels) + " channels");
    return (static_cast<size_t>(ty) * l.tiles_x + tx) * l.channels + channel;
  }

  void write_or_fail(const uint8_t* data, size_t size, uint64_t offset, const char* what) {
    const int err = pwrite_all(fd, data, size, offset);
    if (err == 0) return;
    failed = true;
    throw IoError(path, std::string("cannot write ") + what + ": " + std::strerror(err));
  }

  std::vector<uint8_t> encode_index() const {
    std::vector<uint8_t> out;
    append_u32(out, static_cast<uint32_t>(parts.size()));
    for (size_t p = 0; p < parts.size(); ++p) {
      append_u32(out, static_cast<uint32_t>(parts[p].attributes.size()));
      for (const auto& [key, value] : parts[p].attributes) {
        append_bytes(out, key);
        append_bytes(out, value);
      }
      append_u32(out, static_cast<uint32_t>(parts[p].tiles_x));
      append_u32(out, static_cast<uint32_t>(parts[p].tiles_y));
      append_u32(out, static_cast<uint32_t>(parts[p].channels));
      for (const Slot& s : slots[p]) {
        append_u64(out, s.offset);
        append_u64(out, s.size);
        append_u32(out, s.crc);
      }
    }
    return out;
  }
};

ContainerWriter::ContainerWriter(const std::string& path, std::vector<ContainerPartLayout> parts)
    : impl_(std::make_unique<Impl>(path)) {
  // A full disk or file-size limit must be an error, not a signal.
  std::signal(SIGXFSZ, SIG_IGN);
  Impl& m = *impl_;
  if (parts.size() > UINT32_MAX) throw IoError(path, "internal: too many parts");
  for (size_t p = 0; p < parts.size(); ++p) {
    const ContainerPartLayout& l = parts[p];
    if (l.tiles_x < 1 || l.tiles_y < 1 || l.channels < 1)
      throw IoError(path, "internal: part " + std::to_string(p) + " has an empty grid or no channels");
    const uint64_t tiles = static_cast<uint64_t>(l.tiles_x) * static_cast<uint64_t>(l.tiles_y);
    if (tiles > kMaxBlobsPerPart / static_cast<uint64_t>(l.channels))
      throw IoError(path, "internal: part " + std::to_string(p) + " has too many tiles");
    for (const auto& [key, value] : l.attributes)
      if (key.size() > UINT32_MAX || value.size() > UINT32_MAX)
        throw IoError(path, "internal: an attribute of part " + std::to_string(p) + " is over 4 GiB");
    m.slots.emplace_back(tiles * static_cast<uint64_t>(l.channels));
  }
  m.parts = std::move(parts);

  m.fd = ::open(m.file.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (m.fd < 0) throw IoError(path, std::string("cannot create: ") + std::strerror(errno));
  std::vector<uint8_t> header(kMagic, kMagic + 8);
  append_u32(header, kContainerVersion);
  append_u32(header, 0);
  m.write_or_fail(header.data(), header.size(), 0, "the header");
}

ContainerWriter::~ContainerWriter() = default;

void ContainerWriter::put(int part, int tx, int ty, int channel, const uint8_t* data, size_t size) {
  Impl& m = *impl_;
  const size_t i = m.slot_index(part, tx, ty, channel);
  {
    std::lock_guard<std::mutex> lock(m.mu);
    if (m.committed) throw IoError(m.path, "internal: put after commit");
    if (m.failed) throw IoError(m.path, "an earlier write failed");
    Impl::Slot& s = m.slots[part][i];
    if (s.state != Impl::Slot::kEmpty) throw IoError(m.path, "internal: " + tile_name(part, tx, ty, channel) + " put twice");
    s.state = Impl::Slot::kWriting;  // claims the slot; the write itself runs unlocked
  }
  const uint32_t crc = crc_of(data, size);
  const uint64_t offset = m.end.fetch_add(size);
  m.write_or_fail(data, size, offset, "a tile");
  std::lock_guard<std::mutex> lock(m.mu);
  Impl::Slot& s = m.slots[part][i];
  s.offset = offset;
  s.size = size;
  s.crc = crc;
  s.state = Impl::Slot::kDone;
}

void ContainerWriter::put_copy(int part, int tx, int ty, int channel, const ContainerReader& source, int source_part,
                               int source_tx, int source_ty, int source_channel) {
  std::vector<uint8_t> blob;
  source.read_blob(source_part, source_tx, source_ty, source_channel, &blob);
  put(part, tx, ty, channel, blob.data(), blob.size());
}

void ContainerWriter::put_part_copy(int part, const ContainerReader& source, int source_part) {
  Impl& m = *impl_;
  const ContainerPartLayout& l = m.layout(part);
  if (source.tiles_x(source_part) != l.tiles_x || source.tiles_y(source_part) != l.tiles_y ||
      source.channels(source_part) != l.channels)
    throw IoError(m.path, "internal: part " + std::to_string(source_part) + " of " + source.path() +
                              " does not match the grid and channels of part " + std::to_string(part));
  std::vector<uint8_t> blob;  // one buffer for the whole part
  for (int ty = 0; ty < l.tiles_y; ++ty)
    for (int tx = 0; tx < l.tiles_x; ++tx)
      for (int c = 0; c < l.channels; ++c) {
        source.read_blob(source_part, tx, ty, c, &blob);
        put(part, tx, ty, c, blob.data(), blob.size());
      }
}

void ContainerWriter::set_attributes(int part, ContainerAttributes attributes) {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  m.layout(part);  // checks the index
  if (m.committed) throw IoError(m.path, "internal: attributes set after commit");
  m.parts[part].attributes = std::move(attributes);
}

void ContainerWriter::commit() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  if (m.committed) throw IoError(m.path, "internal: commit called twice");
  if (m.failed) throw IoError(m.path, "cannot commit: an earlier write or commit failed");
  size_t missing = 0, total = 0;
  std::string first;
  for (size_t p = 0; p < m.slots.size(); ++p) {
    const ContainerPartLayout& l = m.parts[p];
    for (size_t i = 0; i < m.slots[p].size(); ++i, ++total) {
      if (m.slots[p][i].state == Impl::Slot::kDone) continue;
      if (missing++ == 0) {
        const int c = static_cast<int>(i % l.channels), t = static_cast<int>(i / l.channels);
        first = tile_name(static_cast<int>(p), t % l.tiles_x, t / l.tiles_x, c);
      }
    }
  }
  if (missing > 0)
    throw IoError(m.path, "internal: " + std::to_string(missing) + " of " + std::to_string(total) +
                              " tiles were never written (first: " + first + ")");
  // Every put has finished (all slots done under this lock), so `end` is final.
  const uint64_t index_offset = m.end.load();
  const std::vector<uint8_t> index = m.encode_index();
  std::vector<uint8_t> trailer;
  append_u64(trailer, index_offset);
  append_u64(trailer, index.size());
  append_u32(trailer, crc_of(index.data(), index.size()));
  append_u32(trailer, 0);
  trailer.insert(trailer.end(), kEndMagic, kEndMagic + 8);
  m.write_or_fail(index.data(), index.size(), index_offset, "the index");
  m.write_or_fail(trailer.data(), trailer.size(), index_offset + index.size(), "the trailer");
  // From here the file is closed: a failure cannot be retried.
  m.failed = true;
  const int fd = m.fd;
  m.fd = -1;
  if (::close(fd) != 0) throw IoError(m.path, std::string("cannot write: ") + std::strerror(errno));
  m.file.commit();
  m.failed = false;
  m.committed = true;
}

// ---------------------------------------------------------------- reader

struct ContainerReader::Impl {
  struct BlobEntry {
    uint64_t offset = 0, size = 0;
    uint32_t crc = 0;
  };
  struct Part {
    ContainerAttributes attributes;
    int tiles_x = 0, tiles_y = 0, channels = 0;
    std::vector<BlobEntry> blobs;  // index order
  };

  std::vector<Part> parts;

  const Part& part_at(int part, const std::string& path) const {
    if (part < 0 || part >= static_cast<int>(parts.size()))
      throw IoError(path, "part " + std::to_string(part) + " is outside the store's " + std::to_string(parts.size()) +
                              " parts");
    return parts[part];
  }

  const BlobEntry& blob_at(int part, int tx, int ty, int channel, const std::string& path) const {
    const Part& p = part_at(part, path);
    if (tx < 0 || tx >= p.tiles_x || ty < 0 || ty >= p.tiles_y || channel < 0 || channel >= p.channels)
      throw IoError(path, tile_name(part, tx, ty, channel) + " is outside the part");
    return p.blobs[(static_cast<size_t>(ty) * p.tiles_x + tx) * p.channels + channel];
  }

  void parse_index(const std::vector<uint8_t>& index, uint64_t index_offset, const std::string& path);
};

void ContainerReader::Impl::parse_index(const std::vector<uint8_t>& index, uint64_t index_offset,
                                        const std::string& path) {
  IndexCursor in(index, path);
  const uint32_t part_count = in.u32("part count");
  // Counts are checked against the bytes left before anything is reserved,
  // so a damaged count cannot make the reader allocate more than the file.
  if (part_count > in.left() / kMinPartSize) in.fail("part count " + std::to_string(part_count));
  parts.resize(part_count);
  for (uint32_t p = 0; p < part_count; ++p) {
    Part& part = parts[p];
    const std::string which = "part " + std::to_string(p);
    const uint32_t attribute_count = in.u32("attribute count");
    if (attribute_count > in.left() / kMinAttributeSize)
      in.fail(which + " attribute count " + std::to_string(attribute_count));
    for (uint32_t a = 0; a < attribute_count; ++a) {
      std::string key = in.bytes("attribute key");
      std::string value = in.bytes("attribute value");
      if (!part.attributes.emplace(std::move(key), std::move(value)).second) in.fail(which + " has a duplicate attribute");
    }
    const uint32_t tiles_x = in.u32("tile grid"), tiles_y = in.u32("tile grid"), channels = in.u32("tile grid");
    if (tiles_x < 1 || tiles_y < 1 || channels < 1 || tiles_x > INT_MAX || tiles_y > INT_MAX || channels > INT_MAX)
      in.fail(which + " grid " + std::to_string(tiles_x) + "x" + std::to_string(tiles_y) + "x" +
              std::to_string(channels));
    const uint64_t entries_left = in.left() / kBlobEntrySize;
    const uint64_t tiles = static_cast<uint64_t>(tiles_x) * tiles_y;  // < 2^62: no overflow
    if (tiles > entries_left || tiles * channels > entries_left)      // tiles * channels < 2^31 * entries_left
      in.fail(which + " has more tiles than the index holds");
    part.tiles_x = static_cast<int>(tiles_x);
    part.tiles_y = static_cast<int>(tiles_y);
    part.channels = static_cast<int>(channels);
    part.blobs.resize(tiles * channels);
    for (size_t i = 0; i < part.blobs.size(); ++i) {
      BlobEntry& b = part.blobs[i];
      b.offset = in.u64("tile offset");
      b.size = in.u64("tile size");
      b.crc = in.u32("tile checksum");
      if (b.offset < kHeaderSize || b.offset > index_offset || b.size > index_offset - b.offset) {
        const int c = static_cast<int>(i % channels), t = static_cast<int>(i / channels);
        in.fail(tile_name(static_cast<int>(p), t % part.tiles_x, t / part.tiles_x, c) + " lies outside the file");
      }
    }
  }
  if (in.left() != 0) in.fail(std::to_string(in.left()) + " bytes after the last part");
}

ContainerReader::ContainerReader(std::shared_ptr<const ByteSource> source)
    : source_(std::move(source)), path_(source_->name()), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const std::string& path = path_;
  const uint64_t file_size = source_->size();

  const auto read_exactly = [&](uint8_t* dst, uint64_t size, uint64_t offset, const char* what) {
    if (source_->read_at(offset, size, dst) != size) throw IoError(path, std::string("truncated (") + what + " missing)");
  };

  // Header: magic, then the version before anything whose layout it governs.
  uint8_t header[kHeaderSize];
  if (file_size < 8) throw IoError(path, "not a Lenswave store (too short)");
  read_exactly(header, 8, 0, "the header");
  if (std::memcmp(header, kMagic, 8) != 0) throw IoError(path, "not a Lenswave store (no LWSTORE magic)");
  if (file_size < kHeaderSize) throw IoError(path, "truncated (" + std::to_string(file_size) + " bytes)");
  read_exactly(header + 8, kHeaderSize - 8, 8, "the header");
  const uint32_t version = load_u32(header + 8);
  if (version > kContainerVersion)
    throw IoError(path, "made by a newer Lenswave (store format " + std::to_string(version) + "; this one reads up to " +
                            std::to_string(kContainerVersion) + ")");
  if (version != kContainerVersion) throw IoError(path, "unknown store format " + std::to_string(version));

  // Trailer: where the index is and its checksum.
  if (file_size < kHeaderSize + kTrailerSize)
    throw IoError(path, "truncated or unfinished (" + std::to_string(file_size) + " bytes, no index)");
  uint8_t trailer[kTrailerSize];
  read_exactly(trailer, kTrailerSize, file_size - kTrailerSize, "the trailer");
  if (std::memcmp(trailer + 24, kEndMagic, 8) != 0)
    throw IoError(path, "truncated or unfinished (no end marker)");
  const uint64_t index_offset = load_u64(trailer), index_size = load_u64(trailer + 8);
  const uint32_t index_crc = load_u32(trailer + 16);
  const uint64_t index_end = file_size - kTrailerSize;
  if (index_offset < kHeaderSize || index_offset > index_end || index_size != index_end - index_offset)
    throw IoError(path, "damaged trailer (index of " + std::to_string(index_size) + " bytes at " +
                            std::to_string(index_offset) + " in a file of " + std::to_string(file_size) + ")");

  // Index: bounded by the file size, checksummed, then parsed.
  std::vector<uint8_t> index(index_size);
  read_exactly(index.data(), index_size, index_offset, "the index");
  if (crc_of(index.data(), index.size()) != index_crc) throw IoError(path, "damaged index (checksum)");
  m.parse_index(index, index_offset, path);
}

ContainerReader::~ContainerReader() = default;

int ContainerReader::parts() const { return static_cast<int>(impl_->parts.size()); }

const ContainerAttributes& ContainerReader::attributes(int part) const {
  return impl_->part_at(part, path_).attributes;
}
int ContainerReader::tiles_x(int part) const { return impl_->part_at(part, path_).tiles_x; }
int ContainerReader::tiles_y(int part) const { return impl_->part_at(part, path_).tiles_y; }
int ContainerReader::channels(int part) const { return impl_->part_at(part, path_).channels; }

uint64_t ContainerReader::blob_size(int part, int tx, int ty, int channel) const {
  return impl_->blob_at(part, tx, ty, channel, path_).size;
}

void ContainerReader::read_blob(int part, int tx, int ty, int channel, std::vector<uint8_t>* out) const {
  const Impl::BlobEntry& b = impl_->blob_at(part, tx, ty, channel, path_);
  out->resize(b.size);  // b.size <= the file's size at open (checked in the index)
  if (source_->read_at(b.offset, out->size(), out->data()) != b.size)
    throw IoError(path_, "cannot read " + tile_name(part, tx, ty, channel) + ": file truncated since it was opened");
  if (crc_of(out->data(), out->size()) != b.crc)
    throw IoError(path_, tile_name(part, tx, ty, channel) + " is corrupt (checksum)");
}

void ContainerReader::read_blobs(const std::vector<BlobKey>& keys, std::vector<std::vector<uint8_t>>* out) const {
  out->resize(keys.size());
  std::vector<ByteRange> ranges;
  ranges.reserve(keys.size());
  std::vector<const Impl::BlobEntry*> entries(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    const BlobKey& k = keys[i];
    entries[i] = &impl_->blob_at(k.part, k.tx, k.ty, k.channel, path_);
    (*out)[i].resize(entries[i]->size);
    if (entries[i]->size > 0) ranges.push_back({entries[i]->offset, entries[i]->size, (*out)[i].data()});
  }
  source_->read_ranges(ranges);
  for (size_t i = 0; i < keys.size(); ++i)
    if (crc_of((*out)[i].data(), (*out)[i].size()) != entries[i]->crc) {
      const BlobKey& k = keys[i];
      throw IoError(path_, tile_name(k.part, k.tx, k.ty, k.channel) + " is corrupt (checksum)");
    }
}

bool has_container_magic(const uint8_t* bytes, size_t size) {
  return size >= 8 && std::memcmp(bytes, kMagic, 8) == 0;
}

}  // namespace lw
