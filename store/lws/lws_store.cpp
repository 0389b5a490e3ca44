#include "store/lws/lws_store.h"

#include <algorithm>
#include <atomic>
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
#include "common/io_error.h"
#include "store/lws/depthwise_tiles.h"
#include "store/lws/lws_header.h"
#include "store/tile_part.h"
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

struct LwsStoreWriter::Impl {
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

LwsStoreWriter::LwsStoreWriter(const std::string& path, const std::vector<PartHeader>& parts)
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

LwsStoreWriter::~LwsStoreWriter() {
  impl_->stop();
}

void LwsStoreWriter::put(int part, int channel, int y, int x, int width, const float* samples) {
  impl_->put(part, channel, y, x, width, samples);
}

void LwsStoreWriter::put(int part, int channel, int y, int x, int width, const int32_t* samples) {
  impl_->put(part, channel, y, x, width, samples);
}

void LwsStoreWriter::copy_part(int part, const StoreReader& source, int source_part) {
  const auto* lws = dynamic_cast<const LwsStoreReader*>(&source);
  if (!lws) throw IoError(source.name(), "is not a compact store like " + impl_->path);
  // Its tiles are a group's transform along z, not the slice's own.
  if (source.header(source_part).depthwise_levels > 0 || impl_->parts.at(part).depthwise_levels > 0)
    throw IoError(source.name(), "is a depthwise store (format 4): its parts cannot be copied one by one");
  impl_->out->put_part_copy(part, lws->container(), source_part);
}

void LwsStoreWriter::copy_tiles(int part, const TilePartReader& source) {
  const PartHeader& h = impl_->parts.at(part);
  const PartHeader& s = source.header();
  if (s.padded_width != h.padded_width || s.padded_height != h.padded_height || s.tile_size != h.tile_size ||
      s.channels != h.channels || s.transform != h.transform)
    throw IoError(source.path(), "was built with another grid, channels or transform than " + impl_->path);
  const auto& tiles = source.tiles();
  const int channels = static_cast<int>(h.channels.size());
  for (size_t i = 0; i < tiles.size(); ++i)
    for (int c = 0; c < channels; ++c)
      impl_->out->put_copy(part, tiles[i].first, tiles[i].second, c, source.container(), 0, static_cast<int>(i), 0, c);
}

void LwsStoreWriter::set_value_range(int part, float lo, float hi) {
  PartHeader& h = impl_->parts.at(part);
  h.value_min = lo;
  h.value_max = hi;
  impl_->out->set_attributes(part, to_attributes(h));
}

size_t LwsStoreWriter::pending_tiles() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  size_t n = 0;
  for (const auto& p : impl_->pending) n += p.size();
  return n;
}

void LwsStoreWriter::commit() {
  Impl& m = *impl_;
  m.stop();
  if (m.error) std::rethrow_exception(m.error);
  m.out->commit();
}

// --- reading ---

LwsStoreReader::LwsStoreReader(std::shared_ptr<const ByteSource> source, size_t cache_bytes)
    : StoreReader(source, cache_bytes), container_(std::make_unique<ContainerReader>(std::move(source))) {
  const std::string& path = name();
  if (container_->parts() <= 0) throw IoError(path, "no parts");
  std::vector<PartHeader> headers;
  for (int p = 0; p < container_->parts(); ++p) {
    PartHeader h = from_attributes(container_->attributes(p), path);
    const Grid g = grid_of(h);
    if (container_->tiles_x(p) != g.tiles_x || container_->tiles_y(p) != g.tiles_y ||
        container_->channels(p) != static_cast<int>(h.channels.size()))
      throw IoError(path, "the tile grid of slice " + std::to_string(h.slice) + " does not match its header");
    headers.push_back(std::move(h));
  }
  set_headers(std::move(headers));
}

LwsStoreReader::~LwsStoreReader() = default;

long long LwsStoreReader::decode(const std::vector<TileKey>& keys, const TileSink& deliver) const {
  return decode_top_rows(keys, std::vector<int>(keys.size(), TileSamples::kAllRows), deliver);
}

long long LwsStoreReader::decode_top_rows(const std::vector<TileKey>& keys, const std::vector<int>& rows,
                                          const TileSink& deliver) const {
  if (header(0).depthwise_levels == 0) return decode_stored(keys, rows, deliver);
  // Format 4: the slices' tiles from the parts' (whole tiles: the z
  // inverse wants every row of each).
  return decode_depthwise_tiles(header(0), parts(), keys, [&](const std::vector<TileKey>& stored, const TileSink& to) {
    decode_stored(stored, std::vector<int>(stored.size(), TileSamples::kAllRows), to);
  }, deliver);
}

long long LwsStoreReader::decode_stored(const std::vector<TileKey>& keys, const std::vector<int>& rows,
                                        const TileSink& deliver) const {
  const auto corrupt = [&](const TileKey& k, const char* reason) {
    const PartHeader& h = header(k.part);
    return IoError(name(), "tile " + std::to_string(k.tx) + "," + std::to_string(k.ty) + " channel " +
                               std::to_string(k.channel) + " of slice " + std::to_string(h.slice) + " is corrupt (" +
                               reason + ")");
  };
  const auto tile_width = [&](const TileKey& k) {
    const PartHeader& h = header(k.part);
    return std::min(h.tile_size, h.padded_width - k.tx * h.tile_size);
  };
  const auto one = [&](const TileKey& k, const std::vector<uint8_t>& bytes, int rows_wanted) {
    const PartHeader& h = header(k.part);
    const int ts = h.tile_size;
    const int tw = std::min(ts, h.padded_width - k.tx * ts), th = std::min(ts, h.padded_height - k.ty * ts);
    auto tile = std::make_shared<TileSamples>();
    try {
      if (h.transform == TransformKind::kInteger) {
        // Integer tiles decode row by row: a window that covers only the
        // top of a tile stops there.
        const int n = std::clamp(rows_wanted, 1, th);
        tile->ints.resize(static_cast<size_t>(tw) * n);
        decode_int_tile_rows(bytes.data(), bytes.size(), tw, th, n, tile->ints.data(), tw);
        tile->rows = n;
      } else {
        tile->floats.resize(static_cast<size_t>(tw) * th);
        decode_float_tile(bytes.data(), bytes.size(), tw, th, tile->floats.data(), tw);
        tile->rows = th;
      }
    } catch (const CodecError& e) {
      throw corrupt(k, e.what());
    }
    deliver(k, std::move(tile));
  };
  // Two integer tiles of one width decode together on one thread
  // (decode_int_tile_rows_pair(): the entropy decoders' dependency chains
  // of one tile leave the core idle, two tiles' interleave); others alone.
  const auto two = [&](const TileKey& ka, const std::vector<uint8_t>& bytes_a, int rows_a, const TileKey& kb,
                       const std::vector<uint8_t>& bytes_b, int rows_b) {
    const bool ints = header(ka.part).transform == TransformKind::kInteger &&
                      header(kb.part).transform == TransformKind::kInteger;
    if (!ints || tile_width(ka) != tile_width(kb)) {
      one(ka, bytes_a, rows_a);
      one(kb, bytes_b, rows_b);
      return;
    }
    const TileKey* keys2[2] = {&ka, &kb};
    const std::vector<uint8_t>* bytes2[2] = {&bytes_a, &bytes_b};
    const int rows2[2] = {rows_a, rows_b};
    std::shared_ptr<TileSamples> tiles2[2];
    IntTileToDecode jobs[2];
    for (int i = 0; i < 2; ++i) {
      const PartHeader& h = header(keys2[i]->part);
      const int tw = tile_width(*keys2[i]), th = std::min(h.tile_size, h.padded_height - keys2[i]->ty * h.tile_size);
      const int n = std::clamp(rows2[i], 1, th);
      tiles2[i] = std::make_shared<TileSamples>();
      tiles2[i]->ints.resize(static_cast<size_t>(tw) * n);
      tiles2[i]->rows = n;
      jobs[i] = {bytes2[i]->data(), bytes2[i]->size(), tw, th, n, tiles2[i]->ints.data(), tw, {}};
    }
    decode_int_tile_rows_pair(&jobs[0], &jobs[1]);
    for (int i = 0; i < 2; ++i) {  // as one() on each in turn: a is delivered before b's error
      if (!jobs[i].error.empty()) throw corrupt(*keys2[i], jobs[i].error.c_str());
      deliver(*keys2[i], std::move(tiles2[i]));
    }
  };
  // The coded bytes of a batch come in one vectored read (a remote source
  // turns it into few requests), in pieces of at most kBatchBytes so that a
  // whole-level read does not hold every coded tile at once.
  constexpr uint64_t kBatchBytes = 16u << 20;
  std::vector<ContainerReader::BlobKey> batch;
  // Format 3 reads index pages on demand: every page the keys need, first,
  // in one vectored read, so the sizes below cost no further reads.
  batch.reserve(keys.size());
  for (const TileKey& k : keys) batch.push_back({k.part, k.tx, k.ty, k.channel});
  container_->fetch_index(batch);
  std::vector<std::vector<uint8_t>> blobs;
  std::vector<int> order;
  size_t begin = 0;
  while (begin < keys.size()) {
    size_t end = begin;
    uint64_t bytes = 0;
    batch.clear();
    while (end < keys.size() && (end == begin || bytes < kBatchBytes)) {
      const TileKey& k = keys[end++];
      batch.push_back({k.part, k.tx, k.ty, k.channel});
      bytes += container_->blob_size(k.part, k.tx, k.ty, k.channel);
    }
    container_->read_blobs(batch, &blobs);
    const int count = static_cast<int>(end - begin);
    // Many tiles (a context, a deep window, a prefetch): on all cores,
    // each thread taking the next tile as it finishes one, the largest
    // blobs first (tiles differ in cost many times over: an all-zero tile
    // is one byte, a coarse band's a few bits a value), so that the threads
    // finish together.
    const int threads = std::min(count, hardware_threads());
    if (count >= 4 && threads > 1) {
      order.resize(static_cast<size_t>(count));
      for (int i = 0; i < count; ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return blobs[a].size() > blobs[b].size(); });
      // Two at a time: neighbours in that order, of about the same cost.
      std::atomic<int> next{0};
      parallel_for(threads, threads, [&](int, int) {
        for (int i; (i = next.fetch_add(2, std::memory_order_relaxed)) < count;) {
          const int a = order[i];
          if (i + 1 == count) {
            one(keys[begin + a], blobs[a], rows[begin + a]);
            break;
          }
          const int b = order[i + 1];
          two(keys[begin + a], blobs[a], rows[begin + a], keys[begin + b], blobs[b], rows[begin + b]);
        }
      });
    } else {
      int i = 0;
      for (; i + 1 < count; i += 2)
        two(keys[begin + i], blobs[i], rows[begin + i], keys[begin + i + 1], blobs[i + 1], rows[begin + i + 1]);
      if (i < count) one(keys[begin + i], blobs[i], rows[begin + i]);
    }
    begin = end;
  }
  return static_cast<long long>(keys.size());
}

}  // namespace lw
