#include "io/store_reader.h"

#include <ImfFrameBuffer.h>
#include <ImfMultiPartInputFile.h>
#include <ImfTiledInputPart.h>

#include <cstring>
#include <list>
#include <set>
#include <unordered_map>
#include <exception>
#include <vector>

#include "io/exr_header_check.h"
#include "io/io_error.h"
#include "io/store_exr.h"

namespace lw {

struct StoreReader::Impl {
  struct Key {
    int part, tx, ty;
    bool operator==(const Key& o) const { return part == o.part && tx == o.tx && ty == o.ty; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return std::hash<long long>()((static_cast<long long>(k.part) << 40) ^ (static_cast<long long>(k.ty) << 20) ^ k.tx);
    }
  };
  struct Entry {
    Key key;
    std::vector<float> data;  // channel after channel, h rows of w samples
    int w, h;
  };
  std::unique_ptr<Imf::MultiPartInputFile> exr;
  std::vector<std::unique_ptr<Imf::TiledInputPart>> parts;  // opened on first use
  std::vector<float> band;
  std::list<Entry> lru;  // most recent first
  std::unordered_map<Key, std::list<Entry>::iterator, KeyHash> index;
  size_t bytes = 0, capacity = 0;
};

StoreReader::StoreReader(const std::string& path, size_t cache_bytes) : path_(path), impl_(std::make_unique<Impl>()) {
  impl_->capacity = cache_bytes;
  if (is_container_file(path)) {
    compact_ = std::make_unique<CompactStoreReader>(path, cache_bytes);
    for (int p = 0; p < compact_->parts(); ++p) headers_.push_back(compact_->header(p));
    check_parts_agree();
    return;
  }
  check_exr_headers(path);
  try {
    impl_->exr = std::make_unique<Imf::MultiPartInputFile>(path.c_str());
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot read OpenEXR: ") + e.what());
  }
  const int parts = impl_->exr->parts();
  if (parts <= 0) throw IoError(path, "no parts");
  for (int p = 0; p < parts; ++p) headers_.push_back(from_exr_header(impl_->exr->header(p), path));
  check_parts_agree();
}

void StoreReader::check_parts_agree() const {
  for (const PartHeader& h : headers_)
    if (h.filter != headers_[0].filter || h.levels != headers_[0].levels ||
        h.padded_width != headers_[0].padded_width || h.padded_height != headers_[0].padded_height ||
        h.channels != headers_[0].channels || h.transform != headers_[0].transform || h.color != headers_[0].color)
      throw IoError(path_, "slices of the store disagree on filter, levels, size, channels or transform");
  // Each part is one dataset slice: distinct, and inside the dataset.
  std::set<int> seen;
  for (const PartHeader& h : headers_) {
    if (h.slice_count != headers_[0].slice_count || h.slice >= h.slice_count)
      throw IoError(path_, "slices of the store disagree on lenswave.sliceCount");
    if (!seen.insert(h.slice).second) throw IoError(path_, "two parts hold slice " + std::to_string(h.slice));
  }
}

long long StoreReader::tiles_read() const { return compact_ ? compact_->tiles_read() : tiles_read_; }

void StoreReader::reset_tiles_read() {
  if (compact_) compact_->reset_tiles_read();
  tiles_read_ = 0;
}

namespace {
void check_rect(const std::string& path, const PartHeader& h, int channel, const Rect& r) {
  if (r.x < 0 || r.y < 0 || r.x + r.width > h.padded_width || r.y + r.height > h.padded_height || channel < 0 ||
      channel >= static_cast<int>(h.channels.size()))
    throw IoError(path, "internal: read outside the transform");
}
}  // namespace

void StoreReader::read(int slice, int channel, const Rect& r, int32_t* dst, std::ptrdiff_t dst_stride) const {
  const PartHeader& h = header(slice);
  if (r.width <= 0 || r.height <= 0) return;
  check_rect(path_, h, channel, r);
  if (!compact_ || h.transform != TransformKind::kInteger)
    throw IoError(path_, "internal: integer read of a float-transform store");
  compact_->read(slice, channel, r, dst, dst_stride);
}

StoreReader::~StoreReader() = default;

const PartHeader& StoreReader::header(int slice) const {
  if (slice < 0 || slice >= slices())
    throw IoError(path_, "slice " + std::to_string(slice) + " is outside 0.." + std::to_string(slices() - 1));
  return headers_[slice];
}

void StoreReader::clear_cache() const {
  if (compact_) compact_->clear_cache();
  std::lock_guard<std::mutex> lock(mu_);
  impl_->lru.clear();
  impl_->index.clear();
  impl_->bytes = 0;
}

void StoreReader::read(int slice, int channel, const Rect& r, float* dst, std::ptrdiff_t dst_stride) const {
  const PartHeader& h = header(slice);
  if (r.width <= 0 || r.height <= 0) return;
  check_rect(path_, h, channel, r);
  if (compact_) {
    compact_->read(slice, channel, r, dst, dst_stride);
    return;
  }
  const int T = h.tile_size, C = static_cast<int>(h.channels.size());
  std::lock_guard<std::mutex> lock(mu_);
  Impl& m = *impl_;
  if (m.parts.size() < headers_.size()) m.parts.resize(headers_.size());
  // Decodes tiles tx0..tx1 of row ty in one call (OpenEXR spreads the
  // decompression over its thread pool) and files each in the cache.
  const auto decode_run = [&](int tx0, int tx1, int ty) {
    const int x0 = tx0 * T, y0 = ty * T;
    const int bw = std::min((tx1 + 1) * T, h.padded_width) - x0, th = std::min(T, h.padded_height - y0);
    m.band.resize(static_cast<size_t>(C) * bw * th);
    try {
      if (!m.parts[slice]) m.parts[slice] = std::make_unique<Imf::TiledInputPart>(*m.exr, slice);
      Imf::FrameBuffer fb;
      for (int c = 0; c < C; ++c)
        fb.insert(h.channels[c], Imf::Slice::Make(Imf::FLOAT, m.band.data() + static_cast<size_t>(c) * bw * th,
                                                  Imath::V2i(x0, y0), bw, th, sizeof(float), sizeof(float) * bw));
      m.parts[slice]->setFrameBuffer(fb);
      m.parts[slice]->readTiles(tx0, tx1, ty, ty);
    } catch (const std::exception& ex) {
      throw IoError(path_, "cannot read tiles " + std::to_string(tx0) + "-" + std::to_string(tx1) + "," +
                               std::to_string(ty) + " of slice " + std::to_string(slice) + ": " + ex.what());
    }
    for (int tx = tx0; tx <= tx1; ++tx) {
      Impl::Entry e{{slice, tx, ty}, {}, std::min(T, h.padded_width - tx * T), th};
      e.data.resize(static_cast<size_t>(C) * e.w * e.h);
      for (int c = 0; c < C; ++c)
        for (int y = 0; y < th; ++y)
          std::memcpy(e.data.data() + (static_cast<size_t>(c) * th + y) * e.w,
                      m.band.data() + (static_cast<size_t>(c) * th + y) * bw + (tx * T - x0), sizeof(float) * e.w);
      ++tiles_read_;
      m.bytes += e.data.size() * sizeof(float);
      const Impl::Key key = e.key;
      m.lru.push_front(std::move(e));
      m.index[key] = m.lru.begin();
    }
  };
  const auto evict = [&] {
    while (m.bytes > m.capacity && m.lru.size() > 1) {
      m.bytes -= m.lru.back().data.size() * sizeof(float);
      m.index.erase(m.lru.back().key);
      m.lru.pop_back();
    }
  };
  const int tx0 = r.x / T, tx1 = (r.x + r.width - 1) / T;
  for (int ty = r.y / T; ty * T < r.y + r.height; ++ty) {
    // Runs of tiles not in the cache are decoded together.
    for (int tx = tx0; tx <= tx1;) {
      if (m.index.count({slice, tx, ty})) {
        ++tx;
        continue;
      }
      int end = tx;
      while (end + 1 <= tx1 && !m.index.count({slice, end + 1, ty})) ++end;
      decode_run(tx, end, ty);
      tx = end + 1;
    }
    for (int tx = tx0; tx <= tx1; ++tx) {
      auto it = m.index.find({slice, tx, ty});
      m.lru.splice(m.lru.begin(), m.lru, it->second);  // now the most recent
      const Impl::Entry& e = *it->second;
      const int x0 = std::max(r.x, tx * T), x1 = std::min(r.x + r.width, tx * T + e.w);
      const int y0 = std::max(r.y, ty * T), y1 = std::min(r.y + r.height, ty * T + e.h);
      for (int y = y0; y < y1; ++y)
        std::memcpy(dst + (y - r.y) * dst_stride + (x0 - r.x),
                    e.data.data() + (static_cast<size_t>(channel) * e.h + (y - ty * T)) * e.w + (x0 - tx * T),
                    sizeof(float) * (x1 - x0));
    }
    evict();
  }
}

}  // namespace lw
