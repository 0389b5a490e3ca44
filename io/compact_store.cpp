#include "io/compact_store.h"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <tuple>
#include <type_traits>
#include <unordered_map>

#include "codec/coefficient_codec.h"
#include "io/io_error.h"
#include "wavelet/parallel.h"

namespace lw {
namespace {

struct Grid {
  int tiles_x, tiles_y;
};
Grid grid_of(const PartHeader& h) {
  return {(h.padded_width + h.tile_size - 1) / h.tile_size, (h.padded_height + h.tile_size - 1) / h.tile_size};
}

// A tile being filled: channel after channel, th rows of tw samples.
struct PendingTile {
  std::vector<int32_t> ints;
  std::vector<float> floats;
  long long filled = 0;
};

struct Job {
  int part = 0, tx = 0, ty = 0, tw = 0, th = 0;
  PendingTile tile;
};

}  // namespace

struct CompactStoreWriter::Impl {
  std::string path;
  std::vector<PartHeader> parts;
  std::unique_ptr<ContainerWriter> out;
  std::vector<std::unordered_map<long long, PendingTile>> pending;  // per part, by tile index
  mutable std::mutex mu;

  // Coding pool: finished tiles wait here, a bounded queue so that a fast
  // transform cannot run ahead of the coders and fill memory.
  std::mutex qmu;
  std::condition_variable has_work, has_room;
  std::deque<Job> queue;
  size_t capacity = 64;
  bool closing = false;
  std::exception_ptr error;
  std::vector<std::thread> workers;

  void work() {
    std::vector<uint8_t> bytes;
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(qmu);
        has_work.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;
        job = std::move(queue.front());
        queue.pop_front();
        has_room.notify_one();
        if (error) continue;  // drain without work after a failure
      }
      try {
        const size_t plane = static_cast<size_t>(job.tw) * job.th;
        const int channels = static_cast<int>(parts[job.part].channels.size());
        for (int c = 0; c < channels; ++c) {
          bytes.clear();
          if (!job.tile.ints.empty()) encode_int_tile(job.tile.ints.data() + c * plane, job.tw, job.th, job.tw, &bytes);
          else encode_float_tile(job.tile.floats.data() + c * plane, job.tw, job.th, job.tw, &bytes);
          out->put(job.part, job.tx, job.ty, c, bytes.data(), bytes.size());
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(qmu);
        if (!error) error = std::current_exception();
        has_room.notify_all();
      }
    }
  }

  void enqueue(Job&& job) {
    std::unique_lock<std::mutex> lock(qmu);
    has_room.wait(lock, [&] { return error || queue.size() < capacity; });
    if (error) std::rethrow_exception(error);
    queue.push_back(std::move(job));
    has_work.notify_one();
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(qmu);
      closing = true;
    }
    has_work.notify_all();
    for (std::thread& t : workers)
      if (t.joinable()) t.join();
    workers.clear();
  }

  template <class T>
  void put(int part, int channel, int y, int x, int width, const T* samples) {
    const PartHeader& h = parts.at(part);
    constexpr bool integer = std::is_same_v<T, int32_t>;
    if (integer != (h.transform == TransformKind::kInteger))
      throw IoError(path, "internal: samples of the wrong type for this part's transform");
    const int T_ = h.tile_size;
    const Grid g = grid_of(h);
    const int ty = y / T_, th = std::min(T_, h.padded_height - ty * T_);
    const size_t channels = h.channels.size();
    std::vector<Job> done;
    {
      std::lock_guard<std::mutex> lock(mu);
      for (int tx = x / T_; tx * T_ < x + width; ++tx) {
        const int x0 = tx * T_, tw = std::min(T_, h.padded_width - x0);
        const int s0 = std::max(x, x0), s1 = std::min(x + width, x0 + tw);
        const long long key = static_cast<long long>(ty) * g.tiles_x + tx;
        PendingTile& t = pending[part][key];
        std::vector<T>& data = [&]() -> std::vector<T>& {
          if constexpr (integer) return t.ints;
          else return t.floats;
        }();
        if (data.empty()) data.resize(channels * tw * th);
        std::copy(samples + (s0 - x), samples + (s1 - x),
                  data.begin() + static_cast<std::ptrdiff_t>(channel) * tw * th +
                      static_cast<std::ptrdiff_t>(y - ty * T_) * tw + (s0 - x0));
        t.filled += s1 - s0;
        if (t.filled == static_cast<long long>(channels) * tw * th) {
          done.push_back({part, tx, ty, tw, th, std::move(t)});
          pending[part].erase(key);
        }
      }
    }
    for (Job& j : done) enqueue(std::move(j));
  }
};

CompactStoreWriter::CompactStoreWriter(const std::string& path, const std::vector<PartHeader>& parts)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.parts = parts;
  m.pending.resize(parts.size());
  std::vector<ContainerPartLayout> layouts;
  for (const PartHeader& h : parts) {
    const Grid g = grid_of(h);
    layouts.push_back({to_attributes(h), g.tiles_x, g.tiles_y, static_cast<int>(h.channels.size())});
  }
  m.out = std::make_unique<ContainerWriter>(path, std::move(layouts));
  const int workers = std::max(1, hardware_threads());
  for (int i = 0; i < workers; ++i) m.workers.emplace_back([&m] { m.work(); });
}

CompactStoreWriter::~CompactStoreWriter() {
  impl_->stop();
}

void CompactStoreWriter::put(int part, int channel, int y, int x, int width, const float* samples) {
  impl_->put(part, channel, y, x, width, samples);
}

void CompactStoreWriter::put(int part, int channel, int y, int x, int width, const int32_t* samples) {
  impl_->put(part, channel, y, x, width, samples);
}

void CompactStoreWriter::put_copy(int part, const ContainerReader& source, int source_part) {
  impl_->out->put_part_copy(part, source, source_part);
}

void CompactStoreWriter::set_value_range(int part, float lo, float hi) {
  PartHeader& h = impl_->parts.at(part);
  h.value_min = lo;
  h.value_max = hi;
  impl_->out->set_attributes(part, to_attributes(h));
}

size_t CompactStoreWriter::pending_tiles() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  size_t n = 0;
  for (const auto& p : impl_->pending) n += p.size();
  return n;
}

void CompactStoreWriter::commit() {
  Impl& m = *impl_;
  m.stop();
  if (m.error) std::rethrow_exception(m.error);
  m.out->commit();
}

// --- reading ---

CompactStoreReader::CompactStoreReader(const std::string& path, size_t cache_bytes)
    : path_(path), container_(std::make_unique<ContainerReader>(path)), cache_(cache_bytes) {
  if (container_->parts() <= 0) throw IoError(path, "no parts");
  for (int p = 0; p < container_->parts(); ++p) {
    PartHeader h = from_attributes(container_->attributes(p), path);
    const Grid g = grid_of(h);
    if (container_->tiles_x(p) != g.tiles_x || container_->tiles_y(p) != g.tiles_y ||
        container_->channels(p) != static_cast<int>(h.channels.size()))
      throw IoError(path, "the tile grid of slice " + std::to_string(h.slice) + " does not match its header");
    headers_.push_back(std::move(h));
  }
}

CompactStoreReader::~CompactStoreReader() = default;

template <class T>
std::shared_ptr<const std::vector<T>> CompactStoreReader::tile(int part, int tx, int ty, int channel) const {
  const TileKey key{part, tx, ty, channel};
  if (auto hit = cache_.lookup<std::vector<T>>(key)) return hit;
  const PartHeader& h = headers_[part];
  const int T_ = h.tile_size;
  const int tw = std::min(T_, h.padded_width - tx * T_), th = std::min(T_, h.padded_height - ty * T_);
  thread_local std::vector<uint8_t> bytes;
  container_->read_blob(part, tx, ty, channel, &bytes);
  auto values = std::make_shared<std::vector<T>>(static_cast<size_t>(tw) * th);
  try {
    if constexpr (std::is_same_v<T, int32_t>) decode_int_tile(bytes.data(), bytes.size(), tw, th, values->data(), tw);
    else decode_float_tile(bytes.data(), bytes.size(), tw, th, values->data(), tw);
  } catch (const CodecError& e) {
    throw IoError(path_, "tile " + std::to_string(tx) + "," + std::to_string(ty) + " channel " + std::to_string(channel) +
                             " of slice " + std::to_string(h.slice) + " is corrupt (" + e.what() + ")");
  }
  ++tiles_read_;
  cache_.insert<std::vector<T>>(key, values, values->size() * sizeof(T));
  return values;
}

template <class T, class Out>
void CompactStoreReader::read_rect(int part, int channel, const Rect& r, Out* dst, std::ptrdiff_t stride) const {
  const PartHeader& h = headers_[part];
  const int T_ = h.tile_size;
  const int tx0 = r.x / T_, tx1 = (r.x + r.width - 1) / T_;
  const int ty0 = r.y / T_, ty1 = (r.y + r.height - 1) / T_;
  const int nx = tx1 - tx0 + 1, count = nx * (ty1 - ty0 + 1);
  std::vector<std::shared_ptr<const std::vector<T>>> tiles(count);
  const auto fetch = [&](int b, int e) {
    for (int i = b; i < e; ++i) tiles[i] = tile<T>(part, tx0 + i % nx, ty0 + i / nx, channel);
  };
  // Many tiles (a context, a deep window): decode them on all cores.
  if (count >= 8) parallel_for(count, 0, fetch);
  else fetch(0, count);
  for (int i = 0; i < count; ++i) {
    const int tx = tx0 + i % nx, ty = ty0 + i / nx;
    const int tw = std::min(T_, h.padded_width - tx * T_);
    const int x0 = std::max(r.x, tx * T_), x1 = std::min(r.x + r.width, tx * T_ + tw);
    const int y0 = std::max(r.y, ty * T_), y1 = std::min(r.y + r.height, ty * T_ + T_);
    const std::vector<T>& v = *tiles[i];
    for (int y = y0; y < y1; ++y) {
      const T* s = v.data() + static_cast<size_t>(y - ty * T_) * tw + (x0 - tx * T_);
      Out* d = dst + (y - r.y) * stride + (x0 - r.x);
      if constexpr (std::is_same_v<T, Out>) std::memcpy(d, s, sizeof(T) * (x1 - x0));
      else
        for (int x = 0; x < x1 - x0; ++x) d[x] = static_cast<Out>(s[x]);
    }
  }
}

void CompactStoreReader::prefetch(int part, const std::vector<int>& channels, const std::vector<Rect>& rects) const {
  const PartHeader& h = headers_[part];
  const int T_ = h.tile_size;
  std::vector<TileKey> keys;
  for (const Rect& r : rects) {
    if (r.width <= 0 || r.height <= 0) continue;
    for (int ty = r.y / T_; ty <= (r.y + r.height - 1) / T_; ++ty)
      for (int tx = r.x / T_; tx <= (r.x + r.width - 1) / T_; ++tx)
        for (int c : channels) keys.push_back({part, tx, ty, c});
  }
  std::sort(keys.begin(), keys.end(), [](const TileKey& a, const TileKey& b) {
    return std::tie(a.ty, a.tx, a.channel) < std::tie(b.ty, b.tx, b.channel);
  });
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  const bool integer = h.transform == TransformKind::kInteger;
  parallel_for(static_cast<int>(keys.size()), 0, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      if (integer) tile<int32_t>(part, keys[i].tx, keys[i].ty, keys[i].channel);
      else tile<float>(part, keys[i].tx, keys[i].ty, keys[i].channel);
    }
  });
}

void CompactStoreReader::read(int part, int channel, const Rect& r, int32_t* dst, std::ptrdiff_t stride) const {
  if (headers_[part].transform != TransformKind::kInteger)
    throw IoError(path_, "internal: integer read of a float-transform slice");
  read_rect<int32_t>(part, channel, r, dst, stride);
}

void CompactStoreReader::read(int part, int channel, const Rect& r, float* dst, std::ptrdiff_t stride) const {
  if (headers_[part].transform == TransformKind::kInteger) read_rect<int32_t>(part, channel, r, dst, stride);
  else read_rect<float>(part, channel, r, dst, stride);
}

}  // namespace lw
