#include <ImfFrameBuffer.h>
#include <ImfMultiPartInputFile.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfTiledInputPart.h>
#include <ImfStdIO.h>
#include <ImfTiledInputFile.h>
#include <ImfTiledOutputFile.h>
#include <ImfTiledOutputPart.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <exception>
#include <fstream>
#include <mutex>
#include <unordered_map>

#include "common/atomic_file.h"
#include "common/exr_threads.h"
#include "common/io_error.h"
#include "store/exr/exr_header.h"
#include "store/exr/exr_store.h"
#include "store/exr/exr_tile_part.h"
#include "store/tile_part.h"

namespace lw {

namespace {
struct Tile {
  std::vector<float> data;  // channel after channel, h rows of w samples
  long long filled = 0;
};

// One part of a multi-part store while it is built: a single-part OpenEXR
// file of its own, unlinked as soon as it is open (nothing is left behind
// however the process ends), read back through the stream opened before.
// Parts built side by side would otherwise interleave their tiles in the
// order they finish; commit() copies the parts in order (copyPixels: the
// coded tiles as they are), so the file does not depend on the threads.
struct PartFile {
  std::string name;
  std::ofstream write;
  std::ifstream read;  // the same file, opened before its name goes
  std::unique_ptr<Imf::StdOFStream> out_stream;
  std::unique_ptr<Imf::TiledOutputFile> out;

  PartFile(const std::string& path, const Imf::Header& header) : name(path) {
    write.open(path, std::ios::out | std::ios::trunc | std::ios::binary);
    if (write) read.open(path, std::ios::in | std::ios::binary);
    ::unlink(path.c_str());
    if (!write || !read) throw IoError(path, "cannot create a temporary part file");
    out_stream = std::make_unique<Imf::StdOFStream>(write, path.c_str());
    out = std::make_unique<Imf::TiledOutputFile>(*out_stream, header);
  }
};
}  // namespace

struct ExrStoreWriter::Impl {
  std::string path;
  AtomicFile file;
  std::vector<PartHeader> parts;
  std::unique_ptr<Imf::MultiPartOutputFile> exr;
  std::vector<std::unordered_map<long long, Tile>> pending;  // per part, by tile index
  std::vector<long long> written;
  std::vector<std::unique_ptr<PartFile>> part_files;  // multi-part stores: per part, made on its first tile
  mutable std::mutex mu;

  explicit Impl(const std::string& p) : path(p), file(p) {}

  std::vector<float> band;  // tiles written together, side by side

  // Writes finished tiles tx0..tx1 of tile row ty in one call, so that
  // OpenEXR compresses them in parallel on its thread pool.
  void write_tiles(int part, int tx0, int tx1, int ty, const std::vector<Tile*>& tiles) {
    const PartHeader& h = parts[part];
    const int T = h.tile_size, C = static_cast<int>(h.channels.size());
    const int x0 = tx0 * T, y0 = ty * T;
    const int bw = std::min((tx1 + 1) * T, h.padded_width) - x0, th = std::min(T, h.padded_height - y0);
    band.resize(static_cast<size_t>(C) * bw * th);
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int tw = std::min(T, h.padded_width - tx * T);
      const Tile& t = *tiles[tx - tx0];
      for (int c = 0; c < C; ++c)
        for (int y = 0; y < th; ++y)
          std::copy_n(t.data.data() + (static_cast<size_t>(c) * th + y) * tw, tw,
                      band.data() + (static_cast<size_t>(c) * th + y) * bw + (tx * T - x0));
    }
    Imf::FrameBuffer fb;
    for (int c = 0; c < C; ++c)
      fb.insert(h.channels[c], Imf::Slice::Make(Imf::FLOAT, band.data() + static_cast<size_t>(c) * bw * th,
                                                Imath::V2i(x0, y0), bw, th, sizeof(float), sizeof(float) * bw));
    if (parts.size() > 1) {
      std::unique_ptr<PartFile>& f = part_files[part];
      if (!f) f = std::make_unique<PartFile>(file.temp_path() + ".part" + std::to_string(part), exr->header(part));
      f->out->setFrameBuffer(fb);
      f->out->writeTiles(tx0, tx1, ty, ty);
    } else {
      Imf::TiledOutputPart out(*exr, part);
      out.setFrameBuffer(fb);
      out.writeTiles(tx0, tx1, ty, ty);
    }
    written[part] += tx1 - tx0 + 1;
    if (parts.size() > 1) copy_complete_parts();
  }

  long long tiles_of(size_t p) const {
    const PartHeader& h = parts[p];
    return static_cast<long long>((h.padded_width + h.tile_size - 1) / h.tile_size) *
           ((h.padded_height + h.tile_size - 1) / h.tile_size);
  }

  // The parts built in their own files are copied into the store in order,
  // each as soon as it and every part before it are complete: so the open
  // part files are about the parts in flight, not every slice of a stack
  // (two descriptors each; a 1000-slice stack would pass the usual limit
  // of 1024).
  size_t next_copy = 0;  // parts before it are in the store
  void copy_complete_parts() {
    for (; next_copy < parts.size() && written[next_copy] == tiles_of(next_copy); ++next_copy) {
      std::unique_ptr<PartFile>& f = part_files[next_copy];
      if (!f) continue;  // written into the store directly (copy_part)
      f->out.reset();    // writes its offset table
      f->write.flush();
      if (!f->write) throw IoError(path, "cannot write a temporary part file (disk full?)");
      Imf::StdIFStream in(f->read, f->name.c_str());
      Imf::TiledInputFile src(in);
      Imf::TiledOutputPart dst(*exr, static_cast<int>(next_copy));
      dst.copyPixels(src);
      f.reset();
    }
  }
};

ExrStoreWriter::ExrStoreWriter(const std::string& path, const std::vector<PartHeader>& parts) {
  if (parts.empty()) throw IoError(path, "internal: a store needs at least one part");
  for (const PartHeader& p : parts)
    if (p.transform != TransformKind::kFloat || p.codec != StoreCodec::kExr)
      throw IoError(path, "an OpenEXR store holds the float transform only (name the store .lws for the integer one)");
  impl_ = std::make_unique<Impl>(path);
  // A full disk or file-size limit must be an error, not a signal.
  std::signal(SIGXFSZ, SIG_IGN);
  use_all_cores_for_openexr();
  impl_->parts = parts;
  impl_->pending.resize(parts.size());
  impl_->written.assign(parts.size(), 0);
  impl_->part_files.resize(parts.size());
  try {
    std::vector<Imf::Header> headers;
    for (const PartHeader& p : parts) headers.push_back(to_exr_header(p));
    impl_->exr = std::make_unique<Imf::MultiPartOutputFile>(impl_->file.temp_path().c_str(), headers.data(),
                                                             static_cast<int>(headers.size()));
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot create the store: ") + e.what());
  }
}

ExrStoreWriter::~ExrStoreWriter() = default;

void ExrStoreWriter::put(int, int, int, int, int, const int32_t*) {
  throw IoError(impl_->path, "internal: integer samples for an OpenEXR store");
}

void ExrStoreWriter::put(int part, int channel, int y, int x, int width, const float* samples) {
  Impl& m = *impl_;
  const PartHeader& h = m.parts[part];
  const int T = h.tile_size;
  const int tiles_x = (h.padded_width + T - 1) / T;
  const int ty = y / T;
  const int th = std::min(T, h.padded_height - ty * T);
  const size_t channels = h.channels.size();
  std::lock_guard<std::mutex> lock(m.mu);
  // Tiles this run finishes are adjacent: gather them and write them at once.
  int done0 = -1, done1 = -1;
  std::vector<Tile*> done;
  const auto flush = [&] {
    if (done.empty()) return;
    try {
      m.write_tiles(part, done0, done1, ty, done);
    } catch (const std::exception& e) {
      throw IoError(m.path, std::string("cannot write tiles: ") + e.what());
    }
    for (int tx = done0; tx <= done1; ++tx) m.pending[part].erase(static_cast<long long>(ty) * tiles_x + tx);
    done.clear();
  };
  for (int tx = x / T; tx * T < x + width; ++tx) {
    const int x0 = tx * T, tw = std::min(T, h.padded_width - x0);
    const int s0 = std::max(x, x0), s1 = std::min(x + width, x0 + tw);
    Tile& t = m.pending[part][static_cast<long long>(ty) * tiles_x + tx];
    if (t.data.empty()) t.data.resize(channels * tw * th);
    std::copy(samples + (s0 - x), samples + (s1 - x),
              t.data.begin() + static_cast<std::ptrdiff_t>(channel) * tw * th + static_cast<std::ptrdiff_t>(y - ty * T) * tw +
                  (s0 - x0));
    t.filled += s1 - s0;
    if (t.filled == static_cast<long long>(channels) * tw * th) {
      if (done.empty()) done0 = tx;
      else if (tx != done1 + 1) flush(), done0 = tx;
      done1 = tx;
      done.push_back(&t);
    }
  }
  flush();
}

void ExrStoreWriter::set_value_range(int, float, float) {
  throw IoError(impl_->path, "internal: an OpenEXR store's header is written first");
}

void ExrStoreWriter::copy_part(int part, const StoreReader& source, int source_part) {
  const auto* exr = dynamic_cast<const ExrStoreReader*>(&source);
  if (!exr) throw IoError(source.name(), "is not an OpenEXR store like " + impl_->path);
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  ExrStoreReader::Lease lease = exr->lease();
  try {
    Imf::TiledInputPart src(lease.file(), source_part);
    Imf::TiledOutputPart dst(*m.exr, part);
    dst.copyPixels(src);
  } catch (const std::exception& e) {
    throw IoError(m.path, std::string("cannot copy the tiles of ") + source.name() + ": " + e.what());
  }
  m.written[part] = m.tiles_of(part);
}

void ExrStoreWriter::copy_tile_parts(int part, const std::vector<const TilePartReader*>& sources,
                                     const std::vector<std::pair<int, int>>& order) {
  Impl& m = *impl_;
  const PartHeader& h = m.parts.at(part);
  for (const TilePartReader* s : sources) {
    const PartHeader& g = s->header();
    if (g.codec != StoreCodec::kExr || g.padded_width != h.padded_width || g.padded_height != h.padded_height ||
        g.tile_size != h.tile_size || g.channels != h.channels || g.compression != h.compression)
      throw IoError(s->path(), "its tiles do not fit part " + std::to_string(part) + " of " + m.path);
  }
  if (static_cast<long long>(order.size()) != m.tiles_of(part))
    throw IoError(m.path, "internal: a tile order of " + std::to_string(order.size()) + " tiles for a part of " +
                              std::to_string(m.tiles_of(part)));
  std::lock_guard<std::mutex> lock(m.mu);
  const std::string temp = m.file.temp_path() + ".tiles" + std::to_string(part);
  write_exr_part_from_tiles(temp, h, sources, order);
  std::ifstream read(temp, std::ios::in | std::ios::binary);
  ::unlink(temp.c_str());  // read through the stream opened before
  if (!read) throw IoError(temp, "cannot reopen the temporary part");
  try {
    Imf::StdIFStream in(read, temp.c_str());
    Imf::TiledInputFile src(in);
    Imf::TiledOutputPart dst(*m.exr, part);
    dst.copyPixels(src);
  } catch (const std::exception& e) {
    throw IoError(m.path, std::string("cannot copy the tiles of part ") + std::to_string(part) + ": " + e.what());
  }
  m.written[part] = m.tiles_of(part);
}

size_t ExrStoreWriter::pending_tiles() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  size_t n = 0;
  for (const auto& p : impl_->pending) n += p.size();
  return n;
}

void ExrStoreWriter::commit() {
  Impl& m = *impl_;
  for (size_t p = 0; p < m.parts.size(); ++p) {
    const long long want = m.tiles_of(p);
    if (m.written[p] != want)
      throw IoError(m.path, "internal: part " + std::to_string(p) + " has " + std::to_string(m.written[p]) + " of " +
                                std::to_string(want) + " tiles");
  }
  try {
    m.copy_complete_parts();
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(m.path, std::string("cannot copy the parts into the store: ") + e.what());
  }
  m.exr.reset();  // writes the tile offset tables
  // The destructor cannot report a full disk: read the file back instead.
  try {
    Imf::MultiPartInputFile check(m.file.temp_path().c_str());
    if (check.parts() != static_cast<int>(m.parts.size())) throw IoError(m.path, "parts missing after writing");
    for (int p = 0; p < check.parts(); ++p)
      if (!Imf::TiledInputPart(check, p).isComplete()) throw IoError(m.path, "incomplete after writing (disk full?)");
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(m.path, std::string("written store does not read back (disk full?): ") + e.what());
  }
  m.file.commit();
}

}  // namespace lw
