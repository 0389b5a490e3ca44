#include <ImfFrameBuffer.h>
#include <ImfTiledInputPart.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <tuple>

#include "common/io_error.h"
#include "store/exr/exr_header.h"
#include "store/exr/exr_header_check.h"
#include "store/exr/exr_store.h"
#include "store/exr/exr_stream.h"

namespace lw {

struct ExrStoreReader::Handle {
  std::unique_ptr<ExrInputStream> stream;
  std::unique_ptr<Imf::MultiPartInputFile> file;
  std::vector<std::unique_ptr<Imf::TiledInputPart>> parts;  // opened on first use
  std::vector<float> band;                                  // a run of tiles, every channel
};

ExrStoreReader::Lease::Lease(const ExrStoreReader& owner, std::unique_ptr<Handle> h) : owner_(&owner), h_(std::move(h)) {}

ExrStoreReader::Lease::~Lease() {
  if (!h_) return;  // moved from
  std::lock_guard<std::mutex> lock(owner_->mu_);
  owner_->idle_.push_back(std::move(h_));
}

Imf::MultiPartInputFile& ExrStoreReader::Lease::file() { return *h_->file; }

std::unique_ptr<ExrStoreReader::Handle> ExrStoreReader::open_handle() const {
  auto h = std::make_unique<Handle>();
  try {
    h->stream = std::make_unique<ExrInputStream>(shared_source());
    h->file = std::make_unique<Imf::MultiPartInputFile>(*h->stream);
  } catch (const std::exception& e) {
    throw IoError(name(), std::string("cannot read OpenEXR: ") + e.what());
  }
  h->parts.resize(static_cast<size_t>(std::max(0, h->file->parts())));
  return h;
}

ExrStoreReader::Lease ExrStoreReader::lease() const {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!idle_.empty()) {
      std::unique_ptr<Handle> h = std::move(idle_.back());
      idle_.pop_back();
      return Lease(*this, std::move(h));
    }
  }
  return Lease(*this, open_handle());
}

ExrStoreReader::ExrStoreReader(std::shared_ptr<const ByteSource> source, size_t cache_bytes)
    : StoreReader(std::move(source), cache_bytes) {
  check_exr_headers(this->source());
  std::unique_ptr<Handle> first = open_handle();
  const int parts = first->file->parts();
  if (parts <= 0) throw IoError(name(), "no parts");
  std::vector<PartHeader> headers;
  for (int p = 0; p < parts; ++p) headers.push_back(from_exr_header(first->file->header(p), name()));
  set_headers(std::move(headers));
  idle_.push_back(std::move(first));
}

ExrStoreReader::~ExrStoreReader() = default;

long long ExrStoreReader::decode(const std::vector<TileKey>& keys, const TileSink& deliver) const {
  // The distinct tiles, row by row: every channel of a tile decodes at once.
  std::vector<std::tuple<int, int, int>> tiles;  // part, ty, tx
  for (const TileKey& k : keys) tiles.emplace_back(k.part, k.ty, k.tx);
  std::sort(tiles.begin(), tiles.end());
  tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
  Lease lease = this->lease();
  Handle& m = lease.handle();
  for (size_t i = 0; i < tiles.size();) {
    const auto [part, ty, tx0] = tiles[i];
    size_t j = i + 1;
    while (j < tiles.size() && std::get<0>(tiles[j]) == part && std::get<1>(tiles[j]) == ty &&
           std::get<2>(tiles[j]) == std::get<2>(tiles[j - 1]) + 1)
      ++j;
    const int tx1 = std::get<2>(tiles[j - 1]);
    const PartHeader& h = header(part);
    const int T = h.tile_size, C = static_cast<int>(h.channels.size());
    const int x0 = tx0 * T, y0 = ty * T;
    const int bw = std::min((tx1 + 1) * T, h.padded_width) - x0, th = std::min(T, h.padded_height - y0);
    m.band.resize(static_cast<size_t>(C) * bw * th);
    try {
      if (!m.parts[part]) m.parts[part] = std::make_unique<Imf::TiledInputPart>(*m.file, part);
      Imf::FrameBuffer fb;
      for (int c = 0; c < C; ++c)
        fb.insert(h.channels[c], Imf::Slice::Make(Imf::FLOAT, m.band.data() + static_cast<size_t>(c) * bw * th,
                                                  Imath::V2i(x0, y0), bw, th, sizeof(float), sizeof(float) * bw));
      m.parts[part]->setFrameBuffer(fb);
      m.parts[part]->readTiles(tx0, tx1, ty, ty);
    } catch (const std::exception& ex) {
      throw IoError(name(), "cannot read tiles " + std::to_string(tx0) + "-" + std::to_string(tx1) + "," +
                                std::to_string(ty) + " of slice " + std::to_string(part) + ": " + ex.what());
    }
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int tw = std::min(T, h.padded_width - tx * T);
      for (int c = 0; c < C; ++c) {
        auto tile = std::make_shared<TileSamples>();
        tile->floats.resize(static_cast<size_t>(tw) * th);
        for (int y = 0; y < th; ++y)
          std::memcpy(tile->floats.data() + static_cast<size_t>(y) * tw,
                      m.band.data() + (static_cast<size_t>(c) * th + y) * bw + (tx * T - x0), sizeof(float) * tw);
        deliver({part, tx, ty, c}, std::move(tile));
      }
    }
    i = j;
  }
  return static_cast<long long>(tiles.size());
}

}  // namespace lw
