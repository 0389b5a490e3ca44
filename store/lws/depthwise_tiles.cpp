#include "store/lws/depthwise_tiles.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <tuple>

#include "common/io_error.h"
#include "wavelet/balanced_scheme.h"
#include "wavelet/depthwise_lifting.h"
#include "wavelet/filter_set.h"
#include "wavelet/parallel.h"

namespace lw {

namespace {
// One tile position of one channel of one group: what is inverted at once.
struct Unit {
  int first, tx, ty, channel;
  bool operator<(const Unit& o) const {
    return std::tie(first, tx, ty, channel) < std::tie(o.first, o.tx, o.ty, o.channel);
  }
};
bool key_less(const TileKey& a, const TileKey& b) {
  return std::tie(a.part, a.ty, a.tx, a.channel) < std::tie(b.part, b.ty, b.tx, b.channel);
}

// Where a tile meets the region transformed along z (tile coordinates).
struct Overlap {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0, tw = 0, th = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool whole() const { return x0 == 0 && y0 == 0 && x1 == tw && y1 == th; }
};
Overlap overlap(const PartHeader& h, int tx, int ty) {
  const int ts = h.tile_size;
  Overlap o;
  o.tw = std::min(ts, h.padded_width - tx * ts);
  o.th = std::min(ts, h.padded_height - ty * ts);
  o.x1 = std::min(o.tw, (h.padded_width >> h.depthwise_context) - tx * ts);
  o.y1 = std::min(o.th, (h.padded_height >> h.depthwise_context) - ty * ts);
  return o;
}
}  // namespace

long long decode_depthwise_tiles(const PartHeader& h0, int parts, const std::vector<TileKey>& keys,
                                 const StoredTileDecoder& decode_stored, const TileDelivery& deliver) {
  const BalancedScheme& scheme = BalancedScheme::of(find_filter_set(h0.depthwise_filter));
  // A stored tile is its slice's own where its group is too short to
  // transform or the tile lies outside the region.
  const auto own = [&](const TileKey& k) {
    return depth_group(k.part, parts, h0.depthwise_levels, scheme).levels == 0 || overlap(h0, k.tx, k.ty).empty();
  };
  // Which group positions each unit must decode: the cones of its wanted
  // slices, and the slices themselves where the tile is partly outside
  // the region (those samples are the slice's own).
  std::map<Unit, std::vector<char>> units;
  std::vector<TileKey> stored;
  for (const TileKey& k : keys) {
    if (own(k)) {
      stored.push_back(k);
      continue;
    }
    const DepthGroup g = depth_group(k.part, parts, h0.depthwise_levels, scheme);
    std::vector<char>& need = units[{g.first, k.tx, k.ty, k.channel}];
    need.resize(g.count, 0);
    for (int i : depth_cone(k.part - g.first, g.count, scheme, g.levels)) need[i] = 1;
    if (!overlap(h0, k.tx, k.ty).whole()) need[k.part - g.first] = 1;
  }
  for (const auto& [u, need] : units)
    for (int i = 0; i < static_cast<int>(need.size()); ++i)
      if (need[i]) stored.push_back({u.first + i, u.tx, u.ty, u.channel});
  std::sort(stored.begin(), stored.end(), key_less);
  stored.erase(std::unique(stored.begin(), stored.end()), stored.end());

  std::map<std::tuple<int, int, int, int>, std::shared_ptr<const TileSamples>> got;
  std::mutex mu;
  decode_stored(stored, [&](const TileKey& k, std::shared_ptr<const TileSamples> t) {
    if (own(k)) return deliver(k, std::move(t));
    std::lock_guard<std::mutex> lock(mu);
    got[{k.part, k.tx, k.ty, k.channel}] = std::move(t);
  });

  std::vector<std::pair<Unit, std::vector<char>>> work(units.begin(), units.end());
  parallel_for(static_cast<int>(work.size()), 0, [&](int b, int e) {
    std::vector<int32_t> planes;
    for (int w = b; w < e; ++w) {
      const Unit& u = work[w].first;
      const std::vector<char>& need = work[w].second;
      const DepthGroup g = depth_group(u.first, parts, h0.depthwise_levels, scheme);
      const Overlap r = overlap(h0, u.tx, u.ty);
      const int rw = r.x1 - r.x0, rh = r.y1 - r.y0;
      const size_t size = static_cast<size_t>(rw) * rh;
      const auto stored_tile = [&](int i) -> const TileSamples& {
        const TileSamples& t = *got.at({u.first + i, u.tx, u.ty, u.channel});
        if (t.ints.size() < static_cast<size_t>(r.tw) * r.th)
          throw IoError(h0.source, "internal: a depthwise tile was decoded short");
        return t;
      };
      // The region's samples of the group, plane after plane, inverted along z.
      planes.assign(size * g.count, 0);
      for (int i = 0; i < g.count; ++i) {
        if (!need[i]) continue;
        const TileSamples& t = stored_tile(i);
        for (int y = 0; y < rh; ++y)
          std::memcpy(planes.data() + size * i + static_cast<size_t>(y) * rw,
                      t.ints.data() + static_cast<size_t>(r.y0 + y) * r.tw + r.x0, rw * sizeof(int32_t));
      }
      depth_reconstruct(planes.data(), static_cast<std::ptrdiff_t>(size), static_cast<std::ptrdiff_t>(size), g.count,
                        scheme, g.levels, 1);
      // Every slice whose cone (and own tile, if needed) was decoded is right now.
      for (int z = 0; z < g.count; ++z) {
        const std::vector<int> cone = depth_cone(z, g.count, scheme, g.levels);
        if (!std::all_of(cone.begin(), cone.end(), [&](int i) { return need[i] != 0; })) continue;
        auto tile = std::make_shared<TileSamples>();
        if (r.whole()) {
          tile->ints.assign(planes.begin() + size * z, planes.begin() + size * (z + 1));
        } else {
          if (!need[z]) continue;
          const TileSamples& t = stored_tile(z);
          tile->ints.assign(t.ints.begin(), t.ints.begin() + static_cast<size_t>(r.tw) * r.th);
          for (int y = 0; y < rh; ++y)
            std::memcpy(tile->ints.data() + static_cast<size_t>(r.y0 + y) * r.tw + r.x0,
                        planes.data() + size * z + static_cast<size_t>(y) * rw, rw * sizeof(int32_t));
        }
        tile->rows = r.th;
        deliver({u.first + z, u.tx, u.ty, u.channel}, std::move(tile));
      }
    }
  });
  return static_cast<long long>(stored.size());
}

}  // namespace lw
