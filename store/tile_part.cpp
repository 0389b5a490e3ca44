#include "store/tile_part.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <type_traits>

#include "codec/coefficient_codec.h"
#include "common/atomic_file.h"
#include "common/io_error.h"
#include "store/exr/exr_tile_part.h"
#include "store/lws/container.h"
#include "store/lws/lws_header.h"
#include "store/lws/tile_order.h"

namespace lw {
namespace {

constexpr const char* kTilesKey = "lenswave.partTiles";

// Flushes a file (or folder) to the disk; a failure is an error, since the
// plan's next stage takes a part file's existence as its completeness.
void fsync_path(const std::string& path, bool folder) {
  const int fd = ::open(path.c_str(), (folder ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return;  // a folder that cannot be opened: nothing to flush
  const int r = ::fsync(fd);
  ::close(fd);
  if (r != 0 && !folder) throw IoError(path, "cannot flush to disk");
}

std::string folder_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

struct Pending {
  std::vector<int32_t> ints;
  std::vector<float> floats;
  long long filled = 0;
};

}  // namespace

struct TilePartWriter::Impl {
  std::string path;
  PartHeader header;
  std::vector<TileIndex> tiles;
  std::map<TileIndex, int> slot;  // tile -> its index in this file
  std::map<int, Pending> pending;
  std::unique_ptr<ContainerWriter> out;
  std::vector<uint8_t> bytes;
  // OpenEXR stores: the tiles in an OpenEXR file (store/exr/exr_tile_part.h).
  std::unique_ptr<AtomicFile> exr_file;
  std::unique_ptr<ExrTilePartWriter> exr;

  template <class T>
  void put(int channel, int y, int x, int width, const T* samples) {
    const int ts = header.tile_size, ty = y / ts, th = std::min(ts, header.padded_height - ty * ts);
    const int channels = static_cast<int>(header.channels.size());
    for (int tx = x / ts; tx * ts < x + width; ++tx) {
      const auto it = slot.find({tx, ty});
      if (it == slot.end()) continue;
      const int x0 = tx * ts, tw = std::min(ts, header.padded_width - x0);
      const int s0 = std::max(x, x0), s1 = std::min(x + width, x0 + tw);
      Pending& p = pending[it->second];
      std::vector<T>& data = [&]() -> std::vector<T>& {
        if constexpr (std::is_same_v<T, int32_t>) return p.ints;
        else return p.floats;
      }();
      if (data.empty()) data.resize(static_cast<size_t>(channels) * tw * th);
      std::copy(samples + (s0 - x), samples + (s1 - x),
                data.begin() + static_cast<std::ptrdiff_t>(channel) * tw * th +
                    static_cast<std::ptrdiff_t>(y - ty * ts) * tw + (s0 - x0));
      p.filled += s1 - s0;
      if (p.filled == static_cast<long long>(channels) * tw * th) {
        // The same calls as the compact store's writer: the same bytes.
        const size_t plane = static_cast<size_t>(tw) * th;
        for (int c = 0; c < channels; ++c) {
          bytes.clear();
          if constexpr (std::is_same_v<T, int32_t>) encode_int_tile(p.ints.data() + c * plane, tw, th, tw, &bytes);
          else encode_float_tile(p.floats.data() + c * plane, tw, th, tw, &bytes);
          out->put(0, it->second, 0, c, bytes.data(), bytes.size());
        }
        pending.erase(it->second);
      }
    }
  }

  ContainerAttributes attributes() const {
    ContainerAttributes a = to_attributes(header);
    std::string list;
    for (const TileIndex& t : tiles) list += (list.empty() ? "" : " ") + std::to_string(t.first) + "," + std::to_string(t.second);
    a[kTilesKey] = list;
    return a;
  }
};

TilePartWriter::TilePartWriter(const std::string& path, const PartHeader& header, std::vector<TileIndex> tiles)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (tiles.empty()) throw IoError(path, "internal: a tile part with no tiles");
  m.path = path;
  m.header = header;
  m.tiles = std::move(tiles);
  if (header.codec == StoreCodec::kExr) {
    std::sort(m.tiles.begin(), m.tiles.end(), [](const TileIndex& a, const TileIndex& b) {
      return a.second != b.second ? a.second < b.second : a.first < b.first;
    });
    m.exr_file = std::make_unique<AtomicFile>(path);
    m.exr = std::make_unique<ExrTilePartWriter>(path, m.exr_file->temp_path(), header, m.tiles);
    return;
  }
  // In the whole store's file order (Morton, store/lws/tile_order.h): tiles
  // that follow each other there follow each other here, so the merge
  // copies them as one run.
  const int ts = header.tile_size;
  const uint32_t gx = static_cast<uint32_t>((header.padded_width + ts - 1) / ts);
  const uint32_t gy = static_cast<uint32_t>((header.padded_height + ts - 1) / ts);
  for (const TileIndex& t : m.tiles)
    if (t.first < 0 || t.second < 0 || static_cast<uint32_t>(t.first) >= gx || static_cast<uint32_t>(t.second) >= gy)
      throw IoError(path, "internal: a tile outside the part's grid");
  std::sort(m.tiles.begin(), m.tiles.end(), [&](const TileIndex& a, const TileIndex& b) {
    return morton_rank(a.first, a.second, gx, gy) < morton_rank(b.first, b.second, gx, gy);
  });
  for (size_t i = 0; i < m.tiles.size(); ++i) m.slot[m.tiles[i]] = static_cast<int>(i);
  std::vector<ContainerPartLayout> layout(1);
  layout[0].attributes = m.attributes();
  layout[0].tiles_x = static_cast<int>(m.tiles.size());
  layout[0].tiles_y = 1;
  layout[0].channels = static_cast<int>(header.channels.size());
  m.out = std::make_unique<ContainerWriter>(path, std::move(layout));
}

TilePartWriter::~TilePartWriter() = default;

void TilePartWriter::put(int channel, int y, int x, int width, const int32_t* samples) {
  if (impl_->exr) throw IoError(impl_->path, "internal: integer samples for an OpenEXR tile part");
  impl_->put(channel, y, x, width, samples);
}
void TilePartWriter::put(int channel, int y, int x, int width, const float* samples) {
  if (impl_->exr) return impl_->exr->put(channel, y, x, width, samples);
  impl_->put(channel, y, x, width, samples);
}

void TilePartWriter::set_value_range(float lo, float hi) {
  if (impl_->exr) return impl_->exr->set_value_range(lo, hi);
  impl_->header.value_min = lo;
  impl_->header.value_max = hi;
  impl_->out->set_attributes(0, impl_->attributes());
}

void TilePartWriter::commit() {
  Impl& m = *impl_;
  if (m.exr) {
    m.exr->finish();
    fsync_path(m.exr_file->temp_path(), false);
    m.exr_file->commit();
    fsync_path(folder_of(m.path), true);
    return;
  }
  if (!m.pending.empty())
    throw IoError(m.path, "internal: " + std::to_string(m.pending.size()) + " tile(s) of this task are incomplete");
  m.out->commit();  // throws if a tile was never put
  fsync_path(m.path, false);
  fsync_path(folder_of(m.path), true);
}

struct TilePartReader::Impl {
  std::string path;
  std::unique_ptr<ContainerReader> container;
  PartHeader header;
  std::vector<TileIndex> tiles;
};

TilePartReader::TilePartReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  if (is_exr_file(path)) {
    m.header = read_exr_tile_part(path, &m.tiles);
    return;
  }
  m.container = std::make_unique<ContainerReader>(std::make_shared<FileByteSource>(path));
  if (m.container->parts() != 1) throw IoError(path, "not a task's part file (one part expected)");
  ContainerAttributes a = m.container->attributes(0);
  const auto it = a.find(kTilesKey);
  if (it == a.end()) throw IoError(path, "not a task's part file (no lenswave.partTiles)");
  std::istringstream list(it->second);
  std::string item;
  while (list >> item) {
    int tx = -1, ty = -1;
    char comma = 0, tail = 0;
    if (std::sscanf(item.c_str(), "%d%c%d%c", &tx, &comma, &ty, &tail) != 3 || comma != ',' || tx < 0 || ty < 0)
      throw IoError(path, "damaged lenswave.partTiles entry '" + item + "'");
    m.tiles.push_back({tx, ty});
  }
  a.erase(it);
  m.header = from_attributes(a, path);
  const int ts = m.header.tile_size;
  const int tiles_x = (m.header.padded_width + ts - 1) / ts, tiles_y = (m.header.padded_height + ts - 1) / ts;
  for (const TileIndex& t : m.tiles)
    if (t.first >= tiles_x || t.second >= tiles_y) throw IoError(path, "a tile outside the part's grid");
  if (m.container->tiles_x(0) != static_cast<int>(m.tiles.size()) || m.container->tiles_y(0) != 1 ||
      m.container->channels(0) != static_cast<int>(m.header.channels.size()))
    throw IoError(path, "the tile list does not match the file's tiles");
}

TilePartReader::~TilePartReader() = default;
const std::string& TilePartReader::path() const { return impl_->path; }
const PartHeader& TilePartReader::header() const { return impl_->header; }
const std::vector<TileIndex>& TilePartReader::tiles() const { return impl_->tiles; }
const ContainerReader& TilePartReader::container() const {
  if (!impl_->container) throw IoError(impl_->path, "internal: an OpenEXR tile part has no compact container");
  return *impl_->container;
}

}  // namespace lw
