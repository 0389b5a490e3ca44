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
#include <functional>
#include <cstring>
#include <mutex>
#include <unordered_map>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "store/lws/tile_order.h"

namespace lw {

namespace {

constexpr uint8_t kMagic[8] = {'L', 'W', 'S', 'T', 'O', 'R', 'E', 0};
constexpr uint8_t kEndMagic[8] = {'L', 'W', 'E', 'N', 'D', 0, 0, 0};
constexpr uint64_t kHeaderSize = 16;
constexpr uint64_t kTrailerSize = 32;
constexpr uint64_t kBlobEntrySize = 20;  // format 2: u64 offset, u64 size, u32 crc
constexpr uint64_t kPageEntrySize = 8;   // format 3: u32 size, u32 crc
constexpr uint64_t kPageRefSize = 28;    // format 3: u64 data offset, u64 data size, u64 page offset, u32 crc
// Tiles an index page covers: an aligned 64x64-tile square of the Morton
// order, so a window's entries come from one or a few pages, and the root
// directory of a 10^11-pixel image (64x64 tiles) is ~6000 references (~170 KB).
constexpr uint32_t kPageTiles = 4096;
// What the reader reads from the end at open: the trailer and, for all but
// huge stores, the whole root directory, in one read.
constexpr uint64_t kTailRead = 16 << 10;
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

// A part's attributes, as both index formats hold them: a count, then key
// and value with their lengths; keys unique.
void read_attributes(IndexCursor& in, const std::string& which, ContainerAttributes* out) {
  const uint32_t attribute_count = in.u32("attribute count");
  if (attribute_count > in.left() / kMinAttributeSize)
    in.fail(which + " attribute count " + std::to_string(attribute_count));
  for (uint32_t a = 0; a < attribute_count; ++a) {
    std::string key = in.bytes("attribute key");
    std::string value = in.bytes("attribute value");
    if (!out->emplace(std::move(key), std::move(value)).second) in.fail(which + " has a duplicate attribute");
  }
}

}  // namespace

// ---------------------------------------------------------------- writer

struct ContainerWriter::Impl {
  struct Slot {
    enum State : uint8_t { kEmpty, kWriting, kDone };
    uint64_t offset = 0, size = 0;  // in its origin until commit, then in the file
    uint32_t crc = 0;
    uint32_t origin = 0;  // 0: the spill; k: sources[k - 1] (a copy by reference)
    State state = kEmpty;
  };

  std::string path;
  uint32_t version = kContainerVersion;
  AtomicFile file;
  int fd = -1;     // the temporary that becomes the file
  int spill = -1;  // blobs as they are put (unlinked: gone when closed)
  std::vector<ContainerPartLayout> parts;
  std::vector<std::vector<Slot>> slots;  // per part, in grid order
  // Local files whose blobs are copied by reference (put_copy): kept open
  // until commit copies the runs straight from them.
  std::vector<std::shared_ptr<const ByteSource>> sources;
  std::vector<int> source_fds;
  std::unordered_map<const ByteSource*, uint32_t> origins;  // a source -> its origin number
  // Where the next blob goes in the spill: reserved with fetch_add so
  // writes need no lock.
  std::atomic<uint64_t> end{0};
  std::mutex mu;  // guards the slots' states and `committed`
  bool committed = false;
  std::atomic<bool> failed{false};  // a write failed: the file is unusable

  explicit Impl(const std::string& p) : path(p), file(p) {}
  ~Impl() {
    if (fd >= 0) ::close(fd);
    if (spill >= 0) ::close(spill);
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

  [[noreturn]] void fail_write(int err, const char* what) {
    failed = true;
    throw IoError(path, std::string("cannot write ") + what + ": " + std::strerror(err));
  }

  void write_or_fail(int to, const uint8_t* data, size_t size, uint64_t offset, const char* what) {
    const int err = pwrite_all(to, data, size, offset);
    if (err != 0) fail_write(err, what);
  }

  // Copies `size` bytes of file `in` at `from` to the file at `to`: in the
  // kernel where it can (copy_file_range), else through a buffer.
  void copy_range(int in, uint64_t from, uint64_t to, uint64_t size) {
    while (size > 0) {
      loff_t src = static_cast<loff_t>(from), dst = static_cast<loff_t>(to);
      const ssize_t n = ::copy_file_range(in, &src, fd, &dst, size, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EXDEV || errno == ENOSYS || errno == EINVAL || errno == EOPNOTSUPP || errno == EBADF)) {
        copy_through_buffer(in, from, to, size);
        return;
      }
      if (n < 0) fail_write(errno, "a tile");
      if (n == 0) fail_write(EIO, "a tile (its source is short)");
      from += static_cast<uint64_t>(n);
      to += static_cast<uint64_t>(n);
      size -= static_cast<uint64_t>(n);
    }
  }

  void copy_through_buffer(int in, uint64_t from, uint64_t to, uint64_t size) {
    std::vector<uint8_t> buffer(std::min<uint64_t>(size, 1u << 20));
    while (size > 0) {
      const size_t n = static_cast<size_t>(std::min<uint64_t>(size, buffer.size()));
      const ssize_t got = ::pread(in, buffer.data(), n, static_cast<off_t>(from));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) fail_write(got < 0 ? errno : EIO, "a tile (cannot read it back from its source)");
      write_or_fail(fd, buffer.data(), static_cast<size_t>(got), to, "a tile");
      from += static_cast<uint64_t>(got);
      to += static_cast<uint64_t>(got);
      size -= static_cast<uint64_t>(got);
    }
  }

  int origin_fd(uint32_t origin) const { return origin == 0 ? spill : source_fds[origin - 1]; }

  // The final order of a part's blobs: format 3 tiles in Morton order
  // (store/lws/tile_order.h), format 2 grid order; a tile's channels together.
  void for_each_blob_in_file_order(size_t p, const std::function<void(Slot&)>& visit) {
    const ContainerPartLayout& l = parts[p];
    const auto tile = [&](uint32_t tx, uint32_t ty) {
      for (int c = 0; c < l.channels; ++c) visit(slots[p][slot_index(static_cast<int>(p), tx, ty, c)]);
    };
    if (version >= 3) {
      for_each_tile_in_morton_order(l.tiles_x, l.tiles_y, tile);
    } else {
      for (int ty = 0; ty < l.tiles_y; ++ty)
        for (int tx = 0; tx < l.tiles_x; ++tx) tile(tx, ty);
    }
  }

  // Moves every blob from its origin (the spill, or a file copied from) to
  // its place in the file, from offset kHeaderSize on; blobs adjacent in
  // their origin go in one copy. Returns the end of the blobs.
  uint64_t place_blobs() {
    uint64_t cursor = kHeaderSize;
    uint64_t run_from = 0, run_to = cursor, run_size = 0;
    uint32_t run_origin = 0;
    for (size_t p = 0; p < parts.size(); ++p)
      for_each_blob_in_file_order(p, [&](Slot& s) {
        if (run_size > 0 && (s.origin != run_origin || s.offset != run_from + run_size)) {
          copy_range(origin_fd(run_origin), run_from, run_to, run_size);
          run_size = 0;
        }
        if (run_size == 0) {
          run_origin = s.origin;
          run_from = s.offset;
          run_to = cursor;
        }
        run_size += s.size;
        s.offset = cursor;
        cursor += s.size;
      });
    if (run_size > 0) copy_range(origin_fd(run_origin), run_from, run_to, run_size);
    return cursor;
  }

  // The origin number of `source` for copies by reference (registered on
  // first use), or 0 when it is not a local file (the blob is then read).
  uint32_t origin_of(const std::shared_ptr<const ByteSource>& source) {
    const auto known = origins.find(source.get());
    if (known != origins.end()) return known->second;
    const auto* file = dynamic_cast<const FileByteSource*>(source.get());
    if (!file || file->fd() < 0) return 0;
    sources.push_back(source);
    source_fds.push_back(file->fd());
    return origins[source.get()] = static_cast<uint32_t>(sources.size());
  }

  // Claims a slot for a blob that stays where it is until commit.
  void put_reference(int part, int tx, int ty, int channel, uint32_t origin, uint64_t offset, uint64_t size,
                     uint32_t crc) {
    const size_t i = slot_index(part, tx, ty, channel);
    if (version >= 3 && size > UINT32_MAX)
      throw IoError(path, "internal: " + tile_name(part, tx, ty, channel) + " is over 4 GiB");
    Slot& s = slots[part][i];
    if (committed) throw IoError(path, "internal: put after commit");
    if (s.state != Slot::kEmpty) throw IoError(path, "internal: " + tile_name(part, tx, ty, channel) + " put twice");
    s = {offset, size, crc, origin, Slot::kDone};
  }

  void append_attributes_and_grid(std::vector<uint8_t>& out, const ContainerPartLayout& l) const {
    append_u32(out, static_cast<uint32_t>(l.attributes.size()));
    for (const auto& [key, value] : l.attributes) {
      append_bytes(out, key);
      append_bytes(out, value);
    }
    append_u32(out, static_cast<uint32_t>(l.tiles_x));
    append_u32(out, static_cast<uint32_t>(l.tiles_y));
    append_u32(out, static_cast<uint32_t>(l.channels));
  }

  // Format 2: the whole index, blobs in grid order.
  std::vector<uint8_t> encode_flat_index() const {
    std::vector<uint8_t> out;
    append_u32(out, static_cast<uint32_t>(parts.size()));
    for (size_t p = 0; p < parts.size(); ++p) {
      append_attributes_and_grid(out, parts[p]);
      for (const Slot& s : slots[p]) {
        append_u64(out, s.offset);
        append_u64(out, s.size);
        append_u32(out, s.crc);
      }
    }
    return out;
  }

  // Format 3: the index pages (returned in *pages, to go at pages_offset)
  // and the root directory that finds them.
  std::vector<uint8_t> encode_paged_index(uint64_t pages_offset, std::vector<uint8_t>* pages) {
    std::vector<uint8_t> root;
    append_u32(root, static_cast<uint32_t>(parts.size()));
    for (size_t p = 0; p < parts.size(); ++p) {
      const ContainerPartLayout& l = parts[p];
      append_attributes_and_grid(root, l);
      append_u32(root, kPageTiles);
      const size_t blobs_per_page = static_cast<size_t>(kPageTiles) * l.channels;
      size_t in_page = 0;
      uint64_t data_offset = 0, data_size = 0;
      size_t page_start = pages->size();
      const auto close_page = [&] {
        append_u64(root, data_offset);
        append_u64(root, data_size);
        append_u64(root, pages_offset + page_start);
        append_u32(root, crc_of(pages->data() + page_start, pages->size() - page_start));
        in_page = 0;
        data_size = 0;
        page_start = pages->size();
      };
      for_each_blob_in_file_order(p, [&](Slot& s) {
        if (in_page == 0) data_offset = s.offset;
        append_u32(*pages, static_cast<uint32_t>(s.size));
        append_u32(*pages, s.crc);
        data_size += s.size;
        if (++in_page == blobs_per_page) close_page();
      });
      if (in_page > 0) close_page();
    }
    return root;
  }
};

ContainerWriter::ContainerWriter(const std::string& path, std::vector<ContainerPartLayout> parts, uint32_t version)
    : impl_(std::make_unique<Impl>(path)) {
  // A full disk or file-size limit must be an error, not a signal.
  std::signal(SIGXFSZ, SIG_IGN);
  Impl& m = *impl_;
  if (version != 2 && version != 3) throw IoError(path, "internal: cannot write store format " + std::to_string(version));
  m.version = version;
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
  // Next to the file, so that commit's copy stays on one file system; its
  // name goes at once, so nothing is left behind however the process ends.
  const std::string spill_path = m.file.temp_path() + ".spill";
  m.spill = ::open(spill_path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (m.spill < 0) throw IoError(path, std::string("cannot create a spill file: ") + std::strerror(errno));
  ::unlink(spill_path.c_str());
  std::vector<uint8_t> header(kMagic, kMagic + 8);
  append_u32(header, m.version);
  append_u32(header, 0);
  m.write_or_fail(m.fd, header.data(), header.size(), 0, "the header");
}

ContainerWriter::~ContainerWriter() = default;

void ContainerWriter::put(int part, int tx, int ty, int channel, const uint8_t* data, size_t size) {
  Impl& m = *impl_;
  const size_t i = m.slot_index(part, tx, ty, channel);
  if (m.version >= 3 && size > UINT32_MAX)
    throw IoError(m.path, "internal: " + tile_name(part, tx, ty, channel) + " is over 4 GiB");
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
  m.write_or_fail(m.spill, data, size, offset, "a tile");
  std::lock_guard<std::mutex> lock(m.mu);
  Impl::Slot& s = m.slots[part][i];
  s.offset = offset;
  s.size = size;
  s.crc = crc;
  s.state = Impl::Slot::kDone;
}

void ContainerWriter::put_copy(int part, int tx, int ty, int channel, const ContainerReader& source, int source_part,
                               int source_tx, int source_ty, int source_channel) {
  Impl& m = *impl_;
  {
    std::lock_guard<std::mutex> lock(m.mu);
    if (m.failed) throw IoError(m.path, "an earlier write failed");
    if (const uint32_t origin = m.origin_of(source.shared_source())) {
      const ContainerReader::BlobEntry b = source.blob_entry(source_part, source_tx, source_ty, source_channel);
      m.put_reference(part, tx, ty, channel, origin, b.offset, b.size, b.crc);
      return;
    }
  }
  std::vector<uint8_t> blob;  // not a local file: read (and checked) now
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
  // In the source's file order (Morton for format 3), so that reads run
  // forward through it and, copied by reference, the part is one run.
  const auto tile = [&](uint32_t tx, uint32_t ty) {
    for (int c = 0; c < l.channels; ++c) put_copy(part, tx, ty, c, source, source_part, tx, ty, c);
  };
  if (source.version() >= 3) {
    for_each_tile_in_morton_order(l.tiles_x, l.tiles_y, tile);
  } else {
    for (int ty = 0; ty < l.tiles_y; ++ty)
      for (int tx = 0; tx < l.tiles_x; ++tx) tile(tx, ty);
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
  // Every put has finished (all slots done under this lock): the spill is
  // complete. Its order is the order of the puts; the file's is fixed here
  // from the layout alone, so the bytes do not depend on threads or timing.
  // From here a failure leaves the slots half moved: it cannot be retried.
  m.failed = true;
  const uint64_t index_offset = m.place_blobs();
  std::vector<uint8_t> pages, index;
  if (m.version >= 3) {
    index = m.encode_paged_index(index_offset, &pages);
    m.write_or_fail(m.fd, pages.data(), pages.size(), index_offset, "the index pages");
  } else {
    index = m.encode_flat_index();
  }
  const uint64_t root_offset = index_offset + pages.size();
  std::vector<uint8_t> trailer;
  append_u64(trailer, root_offset);
  append_u64(trailer, index.size());
  append_u32(trailer, crc_of(index.data(), index.size()));
  append_u32(trailer, m.version >= 3 ? m.version : 0);  // format 2: reserved, 0
  trailer.insert(trailer.end(), kEndMagic, kEndMagic + 8);
  m.write_or_fail(m.fd, index.data(), index.size(), root_offset, "the index");
  m.write_or_fail(m.fd, trailer.data(), trailer.size(), root_offset + index.size(), "the trailer");
  const int fd = m.fd;
  m.fd = -1;
  if (::close(fd) != 0) throw IoError(m.path, std::string("cannot write: ") + std::strerror(errno));
  ::close(m.spill);
  m.spill = -1;
  m.sources.clear();
  m.source_fds.clear();
  m.origins.clear();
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
  // Format 3: where one index page is and what it covers.
  struct PageRef {
    uint64_t data_offset = 0, data_size = 0, page_offset = 0;
    uint32_t crc = 0;
    uint32_t tiles = 0;  // tiles it covers (page_tiles, the last page fewer)
  };
  struct Page {
    std::vector<BlobEntry> blobs;  // file order: tile by tile, channel by channel
  };
  struct Part {
    ContainerAttributes attributes;
    int tiles_x = 0, tiles_y = 0, channels = 0;
    std::vector<BlobEntry> blobs;  // format 2: the whole index, grid order
    uint32_t page_tiles = 0;       // format 3
    std::vector<PageRef> pages;
    // Pages read so far (null: not yet); set once, under `mu`, never freed
    // before the reader, so lookups need no lock.
    std::unique_ptr<std::atomic<const Page*>[]> loaded;
  };

  uint32_t version = 0;
  std::vector<Part> parts;
  mutable std::mutex mu;  // guards `owned`
  mutable std::vector<std::unique_ptr<Page>> owned;

  const Part& part_at(int part, const std::string& path) const {
    if (part < 0 || part >= static_cast<int>(parts.size()))
      throw IoError(path, "part " + std::to_string(part) + " is outside the store's " + std::to_string(parts.size()) +
                              " parts");
    return parts[part];
  }

  void check_tile(const Part& p, int part, int tx, int ty, int channel, const std::string& path) const {
    if (tx < 0 || tx >= p.tiles_x || ty < 0 || ty >= p.tiles_y || channel < 0 || channel >= p.channels)
      throw IoError(path, tile_name(part, tx, ty, channel) + " is outside the part");
  }

  // Format 3: which page holds a blob, and where in it.
  std::pair<size_t, size_t> page_slot(const Part& p, int tx, int ty, int channel) const {
    const uint64_t rank = morton_rank(tx, ty, p.tiles_x, p.tiles_y);
    return {static_cast<size_t>(rank / p.page_tiles),
            static_cast<size_t>(rank % p.page_tiles) * p.channels + static_cast<size_t>(channel)};
  }

  const BlobEntry& blob_at(const ByteSource& source, int part, int tx, int ty, int channel,
                           const std::string& path) const {
    const Part& p = part_at(part, path);
    check_tile(p, part, tx, ty, channel, path);
    if (version < 3) return p.blobs[(static_cast<size_t>(ty) * p.tiles_x + tx) * p.channels + channel];
    const auto [page, slot] = page_slot(p, tx, ty, channel);
    const Page* loaded = p.loaded[page].load(std::memory_order_acquire);
    if (!loaded) {
      load_pages(source, {{part, page}}, path);
      loaded = p.loaded[page].load(std::memory_order_acquire);
    }
    return loaded->blobs[slot];
  }

  // Reads the pages not read yet of `wanted` (part, page) in one vectored
  // read, checks and keeps them.
  void load_pages(const ByteSource& source, std::vector<std::pair<int, size_t>> wanted, const std::string& path) const;

  void parse_flat_index(const std::vector<uint8_t>& index, uint64_t index_offset, const std::string& path);
  void parse_root(const uint8_t* root, size_t size, uint64_t root_offset, const std::string& path);
};

void ContainerReader::Impl::load_pages(const ByteSource& source, std::vector<std::pair<int, size_t>> wanted,
                                       const std::string& path) const {
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  wanted.erase(std::remove_if(wanted.begin(), wanted.end(),
                              [&](const auto& w) { return parts[w.first].loaded[w.second].load() != nullptr; }),
               wanted.end());
  if (wanted.empty()) return;
  std::vector<std::vector<uint8_t>> bytes(wanted.size());
  std::vector<ByteRange> ranges;
  for (size_t i = 0; i < wanted.size(); ++i) {
    const Part& p = parts[wanted[i].first];
    const PageRef& r = p.pages[wanted[i].second];
    bytes[i].resize(static_cast<size_t>(r.tiles) * p.channels * kPageEntrySize);
    ranges.push_back({r.page_offset, bytes[i].size(), bytes[i].data()});
  }
  source.read_ranges(ranges);
  std::vector<std::unique_ptr<Page>> pages;
  for (size_t i = 0; i < wanted.size(); ++i) {
    const PageRef& r = parts[wanted[i].first].pages[wanted[i].second];
    const std::string which = "index page " + std::to_string(wanted[i].second) + " of part " +
                              std::to_string(wanted[i].first);
    if (crc_of(bytes[i].data(), bytes[i].size()) != r.crc) throw IoError(path, "damaged " + which + " (checksum)");
    auto page = std::make_unique<Page>();
    page->blobs.resize(bytes[i].size() / kPageEntrySize);
    uint64_t offset = r.data_offset, left = r.data_size;
    for (size_t b = 0; b < page->blobs.size(); ++b) {
      BlobEntry& e = page->blobs[b];
      e.offset = offset;
      e.size = load_u32(bytes[i].data() + b * kPageEntrySize);
      e.crc = load_u32(bytes[i].data() + b * kPageEntrySize + 4);
      if (e.size > left) throw IoError(path, "damaged " + which + " (its tiles overrun their data)");
      offset += e.size;
      left -= e.size;
    }
    if (left != 0) throw IoError(path, "damaged " + which + " (its tiles do not fill their data)");
    pages.push_back(std::move(page));
  }
  std::lock_guard<std::mutex> lock(mu);
  for (size_t i = 0; i < wanted.size(); ++i) {
    std::atomic<const Page*>& slot = parts[wanted[i].first].loaded[wanted[i].second];
    if (slot.load() != nullptr) continue;  // another thread read it meanwhile
    slot.store(pages[i].get(), std::memory_order_release);
    owned.push_back(std::move(pages[i]));
  }
}

void ContainerReader::Impl::parse_flat_index(const std::vector<uint8_t>& index, uint64_t index_offset,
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
    read_attributes(in, which, &part.attributes);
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

void ContainerReader::Impl::parse_root(const uint8_t* root, size_t size, uint64_t root_offset,
                                       const std::string& path) {
  const std::vector<uint8_t> bytes(root, root + size);
  IndexCursor in(bytes, path);
  const uint32_t part_count = in.u32("part count");
  // The fewest root bytes a part takes: no attributes, a grid, one page.
  constexpr uint64_t kMinRootPartSize = 4 + 12 + 4 + kPageRefSize;
  if (part_count > in.left() / kMinRootPartSize) in.fail("part count " + std::to_string(part_count));
  parts.resize(part_count);
  for (uint32_t p = 0; p < part_count; ++p) {
    Part& part = parts[p];
    const std::string which = "part " + std::to_string(p);
    read_attributes(in, which, &part.attributes);
    const uint32_t tiles_x = in.u32("tile grid"), tiles_y = in.u32("tile grid"), channels = in.u32("tile grid");
    const uint64_t tiles = static_cast<uint64_t>(tiles_x) * tiles_y;
    if (tiles_x < 1 || tiles_y < 1 || channels < 1 || tiles_x > INT_MAX || tiles_y > INT_MAX || channels > INT_MAX ||
        tiles > kMaxBlobsPerPart / channels)
      in.fail(which + " grid " + std::to_string(tiles_x) + "x" + std::to_string(tiles_y) + "x" +
              std::to_string(channels));
    const uint32_t page_tiles = in.u32("page size");
    if (page_tiles < 1) in.fail(which + " has index pages of 0 tiles");
    const uint64_t page_count = (tiles + page_tiles - 1) / page_tiles;
    if (page_count > in.left() / kPageRefSize) in.fail(which + " has more index pages than the root holds");
    part.tiles_x = static_cast<int>(tiles_x);
    part.tiles_y = static_cast<int>(tiles_y);
    part.channels = static_cast<int>(channels);
    part.page_tiles = page_tiles;
    part.pages.resize(page_count);
    part.loaded = std::make_unique<std::atomic<const Page*>[]>(page_count);
    for (uint64_t i = 0; i < page_count; ++i) {
      PageRef& r = part.pages[i];
      r.data_offset = in.u64("tile data offset");
      r.data_size = in.u64("tile data size");
      r.page_offset = in.u64("index page offset");
      r.crc = in.u32("index page checksum");
      r.tiles = static_cast<uint32_t>(std::min<uint64_t>(page_tiles, tiles - i * page_tiles));
      part.loaded[i].store(nullptr);
    }
  }
  if (in.left() != 0) in.fail(std::to_string(in.left()) + " bytes after the last part");
  // The file is blobs from kHeaderSize, then pages, then the root, each in
  // order without gaps: a damaged offset or size cannot go unnoticed.
  uint64_t data = kHeaderSize;
  for (size_t p = 0; p < parts.size(); ++p)
    for (size_t i = 0; i < parts[p].pages.size(); ++i) {
      const PageRef& r = parts[p].pages[i];
      if (r.data_offset != data || r.data_size > root_offset - data)
        in.fail("the tiles of page " + std::to_string(i) + " of part " + std::to_string(p) + " lie outside the file");
      data += r.data_size;
    }
  uint64_t page = data;
  for (size_t p = 0; p < parts.size(); ++p)
    for (size_t i = 0; i < parts[p].pages.size(); ++i) {
      const PageRef& r = parts[p].pages[i];
      const uint64_t page_size = static_cast<uint64_t>(r.tiles) * parts[p].channels * kPageEntrySize;
      if (r.page_offset != page || page > root_offset || page_size > root_offset - page)
        in.fail("index page " + std::to_string(i) + " of part " + std::to_string(p) + " lies outside the file");
      page += page_size;
    }
  if (page != root_offset) in.fail(std::to_string(root_offset - page) + " bytes between the index pages and the root");
}

ContainerReader::ContainerReader(std::shared_ptr<const ByteSource> source)
    : source_(std::move(source)), path_(source_->name()), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const std::string& path = path_;
  const uint64_t file_size = source_->size();

  const auto read_exactly = [&](uint8_t* dst, uint64_t size, uint64_t offset, const char* what) {
    if (source_->read_at(offset, size, dst) != size) throw IoError(path, std::string("truncated (") + what + " missing)");
  };

  // Format 3 opens from its end alone (a remote store: one suffix read):
  // the trailer names the version and where the root directory is.
  if (file_size >= kHeaderSize + kTrailerSize) {
    const uint64_t tail_size = std::min(file_size, kTailRead);
    std::vector<uint8_t> tail(tail_size);
    read_exactly(tail.data(), tail_size, file_size - tail_size, "the trailer");
    const uint8_t* trailer = tail.data() + tail_size - kTrailerSize;
    const uint32_t trailer_version = load_u32(trailer + 20);
    if (std::memcmp(trailer + 24, kEndMagic, 8) == 0 && trailer_version != 0) {
      if (trailer_version > kContainerVersion)
        throw IoError(path, "made by a newer Lenswave (store format " + std::to_string(trailer_version) +
                                "; this one reads up to " + std::to_string(kContainerVersion) + ")");
      if (trailer_version != 3) throw IoError(path, "damaged trailer (store format " + std::to_string(trailer_version) + ")");
      m.version = 3;
      const uint64_t root_offset = load_u64(trailer), root_size = load_u64(trailer + 8);
      const uint32_t root_crc = load_u32(trailer + 16);
      const uint64_t root_end = file_size - kTrailerSize;
      if (root_offset < kHeaderSize || root_offset > root_end || root_size != root_end - root_offset)
        throw IoError(path, "damaged trailer (index of " + std::to_string(root_size) + " bytes at " +
                                std::to_string(root_offset) + " in a file of " + std::to_string(file_size) + ")");
      std::vector<uint8_t> root;
      const uint8_t* root_bytes = nullptr;
      if (root_size <= tail_size - kTrailerSize) {
        root_bytes = trailer - root_size;
      } else {
        root.resize(root_size);
        read_exactly(root.data(), root_size, root_offset, "the index");
        root_bytes = root.data();
      }
      if (crc_of(root_bytes, root_size) != root_crc) throw IoError(path, "damaged index (checksum)");
      m.parse_root(root_bytes, root_size, root_offset, path);
      return;
    }
  }

  // Format 2: the header, with its version, before anything whose layout it governs.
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
  if (version != 2 && version != 3) throw IoError(path, "unknown store format " + std::to_string(version));
  m.version = 2;

  // Trailer: where the index is and its checksum.
  if (file_size < kHeaderSize + kTrailerSize)
    throw IoError(path, "truncated or unfinished (" + std::to_string(file_size) + " bytes, no index)");
  uint8_t trailer[kTrailerSize];
  read_exactly(trailer, kTrailerSize, file_size - kTrailerSize, "the trailer");
  if (std::memcmp(trailer + 24, kEndMagic, 8) != 0)
    throw IoError(path, "truncated or unfinished (no end marker)");
  // A format-3 file whose trailer says format 2 (0) has a damaged trailer.
  if (version == 3) throw IoError(path, "damaged trailer (store format 0 in a format-3 file)");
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
  m.parse_flat_index(index, index_offset, path);
}

ContainerReader::~ContainerReader() = default;

uint32_t ContainerReader::version() const { return impl_->version; }
int ContainerReader::parts() const { return static_cast<int>(impl_->parts.size()); }

const ContainerAttributes& ContainerReader::attributes(int part) const {
  return impl_->part_at(part, path_).attributes;
}
int ContainerReader::tiles_x(int part) const { return impl_->part_at(part, path_).tiles_x; }
int ContainerReader::tiles_y(int part) const { return impl_->part_at(part, path_).tiles_y; }
int ContainerReader::channels(int part) const { return impl_->part_at(part, path_).channels; }

uint64_t ContainerReader::blob_size(int part, int tx, int ty, int channel) const {
  return impl_->blob_at(*source_, part, tx, ty, channel, path_).size;
}

uint64_t ContainerReader::blob_offset(int part, int tx, int ty, int channel) const {
  return impl_->blob_at(*source_, part, tx, ty, channel, path_).offset;
}

ContainerReader::BlobEntry ContainerReader::blob_entry(int part, int tx, int ty, int channel) const {
  const Impl::BlobEntry& b = impl_->blob_at(*source_, part, tx, ty, channel, path_);
  return {b.offset, b.size, b.crc};
}

void ContainerReader::fetch_index(const std::vector<BlobKey>& keys) const {
  const Impl& m = *impl_;
  if (m.version < 3) return;  // the whole index was read at open
  std::vector<std::pair<int, size_t>> wanted;
  for (const BlobKey& k : keys) {
    const Impl::Part& p = m.part_at(k.part, path_);
    m.check_tile(p, k.part, k.tx, k.ty, k.channel, path_);
    const size_t page = m.page_slot(p, k.tx, k.ty, k.channel).first;
    if (!p.loaded[page].load(std::memory_order_acquire)) wanted.emplace_back(k.part, page);
  }
  m.load_pages(*source_, std::move(wanted), path_);
}

void ContainerReader::read_blob(int part, int tx, int ty, int channel, std::vector<uint8_t>* out) const {
  const Impl::BlobEntry& b = impl_->blob_at(*source_, part, tx, ty, channel, path_);
  out->resize(b.size);  // b.size <= the file's size at open (checked in the index)
  if (source_->read_at(b.offset, out->size(), out->data()) != b.size)
    throw IoError(path_, "cannot read " + tile_name(part, tx, ty, channel) + ": file truncated since it was opened");
  if (crc_of(out->data(), out->size()) != b.crc)
    throw IoError(path_, tile_name(part, tx, ty, channel) + " is corrupt (checksum)");
}

void ContainerReader::read_blobs(const std::vector<BlobKey>& keys, std::vector<std::vector<uint8_t>>* out) const {
  fetch_index(keys);  // every index page the batch needs, in one read
  out->resize(keys.size());
  std::vector<ByteRange> ranges;
  ranges.reserve(keys.size());
  std::vector<const Impl::BlobEntry*> entries(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    const BlobKey& k = keys[i];
    entries[i] = &impl_->blob_at(*source_, k.part, k.tx, k.ty, k.channel, path_);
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

bool has_container_end_marker(const uint8_t* bytes, size_t size) {
  return size >= 8 && std::memcmp(bytes + size - 8, kEndMagic, 8) == 0;
}

}  // namespace lw
