#include "store/exr/exr_tile_part.h"

#include <ImfFrameBuffer.h>
#include <ImfStringAttribute.h>
#include <ImfTiledInputFile.h>
#include <ImfTiledOutputFile.h>
#include <openexr.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "common/exr_threads.h"
#include "common/io_error.h"
#include "store/exr/exr_header.h"

namespace lw {
namespace {

constexpr const char* kTilesKey = "lenswave.partTiles";

std::string core_error(exr_result_t r) { return exr_get_default_error_message(r); }

// An OpenEXRCore read context, finished however the caller leaves.
struct CoreReader {
  exr_context_t ctxt = nullptr;
  explicit CoreReader(const std::string& path) {
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = [](exr_const_context_t, exr_result_t, const char*) {};  // reported by the caller
    const exr_result_t r = exr_start_read(&ctxt, path.c_str(), &init);
    if (r != EXR_ERR_SUCCESS) {
      exr_finish(&ctxt);
      throw IoError(path, "cannot read the tile part: " + core_error(r));
    }
  }
  ~CoreReader() { exr_finish(&ctxt); }
  CoreReader(const CoreReader&) = delete;
  CoreReader& operator=(const CoreReader&) = delete;
};

exr_compression_t core_compression(ExrCompression c) {
  switch (c) {
    case ExrCompression::kZips: return EXR_COMPRESSION_ZIPS;
    case ExrCompression::kPiz: return EXR_COMPRESSION_PIZ;
    case ExrCompression::kNone: return EXR_COMPRESSION_NONE;
    case ExrCompression::kZip: break;
  }
  return EXR_COMPRESSION_ZIP;
}

struct Gathered {
  std::vector<float> data;  // channel after channel, th rows of tw samples
  long long filled = 0;
};

}  // namespace

struct ExrTilePartWriter::Impl {
  std::string path, temp;
  PartHeader header;
  std::vector<TileIndex> tiles;
  std::map<TileIndex, Gathered> pending;  // held tiles not yet written
  std::unique_ptr<Imf::TiledOutputFile> out;
  std::vector<float> band;

  void open() {
    if (out) return;
    Imf::Header h = to_exr_header(header);
    std::string list;
    for (const TileIndex& t : tiles) list += (list.empty() ? "" : " ") + std::to_string(t.first) + "," + std::to_string(t.second);
    h.insert(kTilesKey, Imf::StringAttribute(list));
    try {
      out = std::make_unique<Imf::TiledOutputFile>(temp.c_str(), h);
    } catch (const std::exception& e) {
      throw IoError(path, std::string("cannot create the tile part: ") + e.what());
    }
  }

  // Finished tiles tx0..tx1 of tile row ty in one call: OpenEXR compresses
  // them side by side on its thread pool.
  void write(int tx0, int tx1, int ty) {
    const int T = header.tile_size, C = static_cast<int>(header.channels.size());
    const int x0 = tx0 * T, y0 = ty * T;
    const int bw = std::min((tx1 + 1) * T, header.padded_width) - x0, th = std::min(T, header.padded_height - y0);
    band.resize(static_cast<size_t>(C) * bw * th);
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int tw = std::min(T, header.padded_width - tx * T);
      const Gathered& g = pending.at({tx, ty});
      for (int c = 0; c < C; ++c)
        for (int y = 0; y < th; ++y)
          std::copy_n(g.data.data() + (static_cast<size_t>(c) * th + y) * tw, tw,
                      band.data() + (static_cast<size_t>(c) * th + y) * bw + (tx * T - x0));
    }
    Imf::FrameBuffer fb;
    for (int c = 0; c < C; ++c)
      fb.insert(header.channels[c], Imf::Slice::Make(Imf::FLOAT, band.data() + static_cast<size_t>(c) * bw * th,
                                                     Imath::V2i(x0, y0), bw, th, sizeof(float), sizeof(float) * bw));
    try {
      out->setFrameBuffer(fb);
      out->writeTiles(tx0, tx1, ty, ty);
    } catch (const std::exception& e) {
      throw IoError(path, std::string("cannot write tiles: ") + e.what());
    }
    for (int tx = tx0; tx <= tx1; ++tx) pending.erase({tx, ty});
  }
};

ExrTilePartWriter::ExrTilePartWriter(const std::string& path, const std::string& temp, const PartHeader& header,
                                     const std::vector<TileIndex>& tiles)
    : impl_(std::make_unique<Impl>()) {
  if (header.codec != StoreCodec::kExr || header.transform != TransformKind::kFloat)
    throw IoError(path, "internal: an OpenEXR tile part holds float-transform tiles");
  std::signal(SIGXFSZ, SIG_IGN);  // a full disk or size limit: an error, not a signal
  use_all_cores_for_openexr();
  Impl& m = *impl_;
  m.path = path;
  m.temp = temp;
  m.header = header;
  m.tiles = tiles;
  for (const TileIndex& t : tiles)
    if (!m.pending.emplace(t, Gathered()).second) throw IoError(path, "internal: a tile part lists a tile twice");
}

ExrTilePartWriter::~ExrTilePartWriter() = default;

void ExrTilePartWriter::set_value_range(float lo, float hi) {
  Impl& m = *impl_;
  if (m.out) throw IoError(m.path, "internal: an OpenEXR tile part's range is set before its first tile");
  m.header.value_min = lo;
  m.header.value_max = hi;
}

void ExrTilePartWriter::put(int channel, int y, int x, int width, const float* samples) {
  Impl& m = *impl_;
  m.open();
  const PartHeader& h = m.header;
  const int T = h.tile_size, ty = y / T, th = std::min(T, h.padded_height - ty * T);
  const long long C = static_cast<long long>(h.channels.size());
  int run0 = -1, run1 = -1;  // finished adjacent tiles, written together
  for (int tx = x / T; tx * T < x + width; ++tx) {
    const auto it = m.pending.find({tx, ty});
    if (it == m.pending.end()) continue;  // not this task's (or written)
    const int x0 = tx * T, tw = std::min(T, h.padded_width - x0);
    const int s0 = std::max(x, x0), s1 = std::min(x + width, x0 + tw);
    Gathered& g = it->second;
    if (g.data.empty()) g.data.resize(static_cast<size_t>(C) * tw * th);
    std::copy(samples + (s0 - x), samples + (s1 - x),
              g.data.begin() + static_cast<std::ptrdiff_t>(channel) * tw * th +
                  static_cast<std::ptrdiff_t>(y - ty * T) * tw + (s0 - x0));
    g.filled += s1 - s0;
    if (g.filled == C * tw * th) {
      if (run0 >= 0 && tx != run1 + 1) m.write(run0, run1, ty), run0 = -1;
      if (run0 < 0) run0 = tx;
      run1 = tx;
    }
  }
  if (run0 >= 0) m.write(run0, run1, ty);
}

void ExrTilePartWriter::finish() {
  Impl& m = *impl_;
  if (!m.pending.empty())
    throw IoError(m.path, "internal: " + std::to_string(m.pending.size()) + " tile(s) of this task are incomplete");
  m.out.reset();  // writes the offset table; cannot report a full disk
  CoreReader check(m.temp);
  for (const TileIndex& t : m.tiles) {
    exr_chunk_info_t ci;
    const exr_result_t r = exr_read_tile_chunk_info(check.ctxt, 0, t.first, t.second, 0, 0, &ci);
    if (r != EXR_ERR_SUCCESS) throw IoError(m.path, "written tile part does not read back (disk full?): " + core_error(r));
  }
}

bool is_exr_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char magic[4] = {0, 0, 0, 0};
  f.read(reinterpret_cast<char*>(magic), 4);
  return f && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01;
}

PartHeader read_exr_tile_part(const std::string& path, std::vector<TileIndex>* tiles) {
  try {
    // OpenEXR opens a file with tiles missing (it rebuilds the offset table
    // from the chunks there); only the header is used here.
    Imf::TiledInputFile in(path.c_str());
    const Imf::Header& hdr = in.header();
    const auto* list = hdr.findTypedAttribute<Imf::StringAttribute>(kTilesKey);
    if (!list) throw IoError(path, "not a task's part file (no lenswave.partTiles)");
    PartHeader h = from_exr_header(hdr, path);
    std::istringstream items(list->value());
    std::string item;
    const int T = h.tile_size, gx = (h.padded_width + T - 1) / T, gy = (h.padded_height + T - 1) / T;
    tiles->clear();
    while (items >> item) {
      int tx = -1, ty = -1;
      char comma = 0, tail = 0;
      if (std::sscanf(item.c_str(), "%d%c%d%c", &tx, &comma, &ty, &tail) != 3 || comma != ',' || tx < 0 || ty < 0 ||
          tx >= gx || ty >= gy)
        throw IoError(path, "damaged lenswave.partTiles entry '" + item + "'");
      tiles->push_back({tx, ty});
    }
    return h;
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(path, std::string("not a task's part file: ") + e.what());
  }
}

void write_exr_part_from_tiles(const std::string& path, const PartHeader& header,
                               const std::vector<const TilePartReader*>& sources, const std::vector<TileIndex>& order) {
  // A reader holds its file's chunk table, which is as long as the whole
  // part's: at most a few are open. The build's order walks the bands top
  // to bottom (each stage's a little behind the one before), so few are
  // in use at once.
  constexpr size_t kOpenReaders = 8;
  std::vector<std::unique_ptr<CoreReader>> readers(sources.size());
  std::vector<size_t> open;  // sources with a reader, least recently used first
  const auto reader = [&](size_t s) -> const CoreReader& {
    const auto at = std::find(open.begin(), open.end(), s);
    if (at != open.end()) {
      open.erase(at);
    } else {
      if (open.size() == kOpenReaders) {
        readers[open.front()].reset();
        open.erase(open.begin());
      }
      readers[s] = std::make_unique<CoreReader>(sources[s]->path());
    }
    open.push_back(s);
    return *readers[s];
  };
  std::map<TileIndex, size_t> from;  // tile -> its source
  for (size_t s = 0; s < sources.size(); ++s) {
    for (const TileIndex& t : sources[s]->tiles())
      if (!from.emplace(t, s).second)
        throw IoError(sources[s]->path(), "holds tile " + std::to_string(t.first) + "," + std::to_string(t.second) +
                                              " that " + sources[from[t]]->path() + " holds too");
  }
  // The temporary, finished and removed on any error.
  struct Output {
    const std::string& path;
    exr_context_t ctxt = nullptr;
    bool done = false;
    ~Output() {
      if (done) return;
      exr_finish(&ctxt);
      std::remove(path.c_str());
    }
  } out{path};
  const auto check = [&](exr_result_t r, const char* what) {
    if (r != EXR_ERR_SUCCESS) throw IoError(path, std::string("cannot ") + what + ": " + core_error(r));
  };
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = [](exr_const_context_t, exr_result_t, const char*) {};
  check(exr_start_write(&out.ctxt, path.c_str(), EXR_WRITE_FILE_DIRECTLY, &init), "create a temporary part");
  int part = 0;
  check(exr_add_part(out.ctxt, "", EXR_STORAGE_TILED, &part), "add a part");
  // What copyPixels compares: data window, tiles, line order, compression, channels.
  check(exr_initialize_required_attr_simple(out.ctxt, part, header.padded_width, header.padded_height,
                                            core_compression(header.compression)),
        "set the header");
  check(exr_set_tile_descriptor(out.ctxt, part, static_cast<uint32_t>(header.tile_size),
                                static_cast<uint32_t>(header.tile_size), EXR_TILE_ONE_LEVEL, EXR_TILE_ROUND_DOWN),
        "set the tiles");
  check(exr_set_lineorder(out.ctxt, part, EXR_LINEORDER_RANDOM_Y), "set the line order");
  for (const std::string& c : header.channels)
    check(exr_add_channel(out.ctxt, part, c.c_str(), EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1),
          "add a channel");
  check(exr_write_header(out.ctxt), "write the header");
  std::vector<char> packed;
  for (const TileIndex& t : order) {
    const auto it = from.find(t);
    if (it == from.end())
      throw IoError(path, "no task's part file holds tile " + std::to_string(t.first) + "," + std::to_string(t.second));
    const CoreReader& src = reader(it->second);
    exr_chunk_info_t ci;
    exr_result_t r = exr_read_tile_chunk_info(src.ctxt, 0, t.first, t.second, 0, 0, &ci);
    if (r == EXR_ERR_SUCCESS) {
      packed.resize(ci.packed_size);
      r = exr_read_chunk(src.ctxt, 0, &ci, packed.data());
    }
    if (r != EXR_ERR_SUCCESS)
      throw IoError(sources[it->second]->path(), "cannot read tile " + std::to_string(t.first) + "," +
                                                     std::to_string(t.second) + ": " + core_error(r));
    check(exr_write_tile_chunk(out.ctxt, part, t.first, t.second, 0, 0, packed.data(), packed.size()), "write a tile");
  }
  out.done = true;
  const exr_result_t r = exr_finish(&out.ctxt);
  if (r != EXR_ERR_SUCCESS) {
    std::remove(path.c_str());
    throw IoError(path, "cannot finish the temporary part: " + core_error(r));
  }
}

}  // namespace lw
