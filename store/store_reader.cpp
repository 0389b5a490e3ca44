// What every format's reader shares: the parts' agreement, rectangle reads
// through the tiles they overlap, and the one decoded-tile cache.
#include <algorithm>
#include <cstring>
#include <set>
#include <tuple>
#include <type_traits>
#include <unordered_map>

#include "common/io_error.h"
#include "store/store.h"

namespace lw {

StoreReader::StoreReader(std::shared_ptr<const ByteSource> source, size_t cache_bytes)
    : source_(std::move(source)), cache_(cache_bytes) {}

StoreReader::~StoreReader() = default;

void StoreReader::set_headers(std::vector<PartHeader> headers) {
  if (headers.empty()) throw IoError(name(), "no parts");
  const PartHeader& a = headers[0];
  for (const PartHeader& h : headers)
    if (h.filter != a.filter || h.levels != a.levels || h.padded_width != a.padded_width ||
        h.padded_height != a.padded_height || h.channels != a.channels || h.transform != a.transform ||
        h.color != a.color || h.depthwise_levels != a.depthwise_levels || h.depthwise_filter != a.depthwise_filter ||
        h.depthwise_context != a.depthwise_context)
      throw IoError(name(), "slices of the store disagree on filter, levels, size, channels or transform");
  // A depthwise store's groups run over its parts: they must be the slices in order.
  if (a.depthwise_levels > 0)
    for (size_t p = 0; p < headers.size(); ++p)
      if (headers[p].slice != static_cast<int>(p) || headers[p].slice_count != static_cast<int>(headers.size()))
        throw IoError(name(), "a depthwise store holds every slice of its dataset, in order");
  // Each part is one dataset slice: distinct, and inside the dataset.
  std::set<int> seen;
  for (const PartHeader& h : headers) {
    if (h.slice_count != a.slice_count || h.slice >= h.slice_count)
      throw IoError(name(), "slices of the store disagree on lenswave.sliceCount");
    if (!seen.insert(h.slice).second) throw IoError(name(), "two parts hold slice " + std::to_string(h.slice));
  }
  headers_ = std::move(headers);
}

const PartHeader& StoreReader::header(int part) const {
  if (part < 0 || part >= parts())
    throw IoError(name(), "part " + std::to_string(part) + " is outside 0.." + std::to_string(parts() - 1));
  return headers_[part];
}

std::vector<std::shared_ptr<const TileSamples>> StoreReader::tiles(const std::vector<TileKey>& keys,
                                                                  const std::vector<int>& rows,
                                                                  bool top_rows_only) const {
  std::vector<std::shared_ptr<const TileSamples>> out(keys.size());
  std::vector<TileKey> missing;
  std::vector<int> missing_rows;
  std::unordered_map<TileKey, size_t, TileKeyHash> slot;
  for (size_t i = 0; i < keys.size(); ++i) {
    out[i] = cache_.lookup<TileSamples>(keys[i]);
    if (out[i] && !out[i]->holds(rows[i])) out[i].reset();  // cached by a window that needed less of it
    if (!out[i]) {
      missing.push_back(keys[i]);
      missing_rows.push_back(rows[i]);
      slot.emplace(keys[i], i);
    }
  }
  if (missing.empty()) return out;
  // Each slot is written by one delivery only, so concurrent deliveries
  // from a format's decoding threads need no lock here.
  const TileSink sink = [&](const TileKey& key, std::shared_ptr<const TileSamples> tile) {
    cache_.insert<TileSamples>(key, tile, (tile->ints.size() + tile->floats.size()) * 4);
    const auto it = slot.find(key);
    if (it != slot.end()) out[it->second] = std::move(tile);
  };
  tiles_read_ += top_rows_only ? decode_top_rows(missing, missing_rows, sink) : decode(missing, sink);
  for (size_t i = 0; i < missing.size(); ++i) {
    const std::shared_ptr<const TileSamples>& t = out[slot.at(missing[i])];
    if (!t || !t->holds(missing_rows[i])) throw IoError(name(), "internal: a tile was not decoded");
  }
  return out;
}

template <class T>
void StoreReader::read_rect(int part, int channel, const Rect& r, T* dst, std::ptrdiff_t stride) const {
  const PartHeader& h = header(part);
  if (r.width <= 0 || r.height <= 0) return;
  if (r.x < 0 || r.y < 0 || r.x + r.width > h.padded_width || r.y + r.height > h.padded_height || channel < 0 ||
      channel >= static_cast<int>(h.channels.size()))
    throw IoError(name(), "internal: read outside the transform");
  const bool integer = h.transform == TransformKind::kInteger;
  if (std::is_same_v<T, int32_t> && !integer) throw IoError(name(), "internal: integer read of a float-transform store");
  const int ts = h.tile_size;
  const int tx0 = r.x / ts, tx1 = (r.x + r.width - 1) / ts;
  const int ty0 = r.y / ts, ty1 = (r.y + r.height - 1) / ts;
  std::vector<TileKey> keys;
  std::vector<int> rows;  // of each tile, from its top, that r covers
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      keys.push_back({part, tx, ty, channel});
      rows.push_back(std::min(ts, r.y + r.height - ty * ts));
    }
  const std::vector<std::shared_ptr<const TileSamples>> got = tiles(keys, rows, false);
  for (size_t i = 0; i < keys.size(); ++i) {
    const int tx = keys[i].tx, ty = keys[i].ty;
    const int tw = std::min(ts, h.padded_width - tx * ts);
    const int x0 = std::max(r.x, tx * ts), x1 = std::min(r.x + r.width, tx * ts + tw);
    const int y0 = std::max(r.y, ty * ts), y1 = std::min(r.y + r.height, ty * ts + ts);
    for (int y = y0; y < y1; ++y) {
      const size_t at = static_cast<size_t>(y - ty * ts) * tw + (x0 - tx * ts);
      T* d = dst + (y - r.y) * stride + (x0 - r.x);
      if (integer) {
        const int32_t* s = got[i]->ints.data() + at;
        if constexpr (std::is_same_v<T, int32_t>) std::memcpy(d, s, sizeof(T) * (x1 - x0));
        else
          for (int x = 0; x < x1 - x0; ++x) d[x] = static_cast<T>(s[x]);
      } else {
        std::memcpy(d, got[i]->floats.data() + at, sizeof(float) * (x1 - x0));
      }
    }
  }
}

void StoreReader::read(int part, int channel, const Rect& r, float* dst, std::ptrdiff_t dst_stride) const {
  read_rect(part, channel, r, dst, dst_stride);
}

void StoreReader::read(int part, int channel, const Rect& r, int32_t* dst, std::ptrdiff_t dst_stride) const {
  read_rect(part, channel, r, dst, dst_stride);
}

void StoreReader::prefetch(int part, const std::vector<int>& channels, const std::vector<Rect>& rects,
                           bool top_rows_only) const {
  const int ts = header(part).tile_size;
  std::vector<std::pair<TileKey, int>> wanted;  // a tile, and the rows from its top a rectangle covers
  for (const Rect& r : rects) {
    if (r.width <= 0 || r.height <= 0) continue;
    for (int ty = r.y / ts; ty <= (r.y + r.height - 1) / ts; ++ty)
      for (int tx = r.x / ts; tx <= (r.x + r.width - 1) / ts; ++tx)
        for (int c : channels) wanted.push_back({{part, tx, ty, c}, std::min(ts, r.y + r.height - ty * ts)});
  }
  // Sorted with the most rows first, so that each tile's first entry holds
  // what every rectangle needs of it.
  std::sort(wanted.begin(), wanted.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first.ty, a.first.tx, a.first.channel, b.second) <
           std::tie(b.first.ty, b.first.tx, b.first.channel, a.second);
  });
  std::vector<TileKey> keys;
  std::vector<int> rows;
  for (const auto& [key, n] : wanted)
    if (keys.empty() || !(keys.back() == key)) {
      keys.push_back(key);
      rows.push_back(n);
    }
  tiles(keys, rows, top_rows_only);
}

}  // namespace lw
