#include "pipeline/build_task.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/slice_build.h"
#include "pipeline/source_errors.h"
#include "store/tile_part.h"
#include "wavelet/sizing.h"
#include "wavelet/streaming_decompose.h"
#include "wavelet/streaming_lifting.h"

namespace lw {
namespace {

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

void make_folder_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos || slash == 0) return;
  const std::string dir = path.substr(0, slash);
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST)
    throw IoError(dir, std::string("cannot create the parts folder: ") + std::strerror(errno));
}

// A coarse file: rows row0..row1-1 and columns col0..col0+width-1 of the
// coarse image of one stage, each row C planes of `width` samples, int32
// or float32 (4 bytes), after a 32-byte header: magic "LWCOARSE", u32
// width, row0, row1, channels, is_float, col0. Host byte order: coarse
// files live for one build, on one cluster.
struct CoarseHeader {
  char magic[8] = {'L', 'W', 'C', 'O', 'A', 'R', 'S', 'E'};
  uint32_t width = 0, row0 = 0, row1 = 0, channels = 0, is_float = 0, col0 = 0;
};
static_assert(sizeof(CoarseHeader) == 32, "the coarse file header is 32 bytes");

void write_coarse(const std::string& path, const CoarseHeader& h, const std::vector<uint32_t>& data) {
  AtomicFile f(path);
  const int fd = ::open(f.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError(path, std::string("cannot create: ") + std::strerror(errno));
  const auto write_all = [&](const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    while (n > 0) {
      const ssize_t w = ::write(fd, c, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        const int e = w < 0 ? errno : ENOSPC;
        ::close(fd);
        throw IoError(path, std::string("cannot write: ") + std::strerror(e));
      }
      c += w;
      n -= static_cast<size_t>(w);
    }
  };
  write_all(&h, sizeof h);
  write_all(data.data(), data.size() * 4);
  if (::fsync(fd) != 0) {
    ::close(fd);
    throw IoError(path, "cannot flush to disk");
  }
  ::close(fd);
  f.commit();
}

// Rows of the previous stage's coarse image, from the files of the tasks
// that hold them (whole rows, or blocks of columns).
class CoarseRows {
 public:
  CoarseRows(const BuildPlan& plan, const PlanTask& t, int width, int channels, bool is_float) : channels_(channels) {
    try {
      open_all(plan, t, width, is_float);
    } catch (...) {
      for (File& f : files_) ::close(f.fd);  // no destructor runs after a constructor throws
      throw;
    }
  }
  ~CoarseRows() {
    for (File& f : files_) ::close(f.fd);
  }
  void open_all(const BuildPlan& plan, const PlanTask& t, int width, bool is_float) {
    const int channels = channels_;
    for (int n : t.needs) {
      const std::string& path = plan.tasks[n].coarse_file;
      File f;
      f.path = path;
      f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (f.fd < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
      files_.push_back(f);
      CoarseHeader h;
      if (::pread(f.fd, &h, sizeof h, 0) != static_cast<ssize_t>(sizeof h) ||
          std::memcmp(h.magic, CoarseHeader().magic, 8) != 0)
        throw IoError(path, "not a coarse file of this build");
      if (h.width == 0 || static_cast<long long>(h.col0) + h.width > static_cast<long long>(width) ||
          static_cast<int>(h.channels) != channels || (h.is_float != 0) != is_float || h.row0 > h.row1)
        throw IoError(path, "a coarse file of another build (size, channels or type differ)");
      File& g = files_.back();
      g.row0 = static_cast<int>(h.row0);
      g.row1 = static_cast<int>(h.row1);
      g.col0 = static_cast<int>(h.col0);
      g.width = static_cast<int>(h.width);
      struct stat st;
      if (::fstat(f.fd, &st) != 0 ||
          st.st_size != static_cast<off_t>(sizeof h + static_cast<size_t>(h.row1 - h.row0) * row_bytes(g)))
        throw IoError(path, "truncated coarse file");
    }
  }
  // Columns x0..x1-1 of row y (C planes of x1 - x0 samples, 4 bytes each) into out.
  void read(int y, int x0, int x1, uint32_t* out) {
    const size_t n = static_cast<size_t>(x1 - x0);
    size_t got = 0;
    for (const File& f : files_) {
      const int a = std::max(x0, f.col0), b = std::min(x1, f.col0 + f.width);
      if (y < f.row0 || y >= f.row1 || a >= b) continue;
      buf_.resize(row_bytes(f) / 4);
      const off_t at = static_cast<off_t>(sizeof(CoarseHeader) + static_cast<size_t>(y - f.row0) * row_bytes(f));
      if (::pread(f.fd, buf_.data(), row_bytes(f), at) != static_cast<ssize_t>(row_bytes(f)))
        throw IoError(f.path, "cannot read coarse row " + std::to_string(y));
      for (int c = 0; c < channels_; ++c)
        std::memcpy(out + c * n + (a - x0), buf_.data() + static_cast<size_t>(c) * f.width + (a - f.col0),
                    static_cast<size_t>(b - a) * 4);
      got += static_cast<size_t>(b - a);
    }
    if (got != n)
      throw IoError(files_.empty() ? "plan" : files_[0].path,
                    "internal: the needed tasks hold " + std::to_string(got) + " of " + std::to_string(n) +
                        " coarse samples of row " + std::to_string(y));
  }

 private:
  struct File {
    std::string path;
    int fd = -1, row0 = 0, row1 = 0, col0 = 0, width = 0;
  };
  size_t row_bytes(const File& f) const { return static_cast<size_t>(f.width) * channels_ * 4; }
  int channels_;
  std::vector<File> files_;
  std::vector<uint32_t> buf_;
};

// A band's columns of the stage input (level first - 1): the whole width
// unless the plan split columns.
struct BandColumns {
  int col0, col1, read0, read1;
};
BandColumns band_columns(const PlanTask& t, int stage_width) {
  if (t.col1 == 0) return {0, stage_width, 0, stage_width};
  return {t.col0, t.col1, t.read_col0, t.read_col1};
}

// The tiles a band owns: at every level of its stage, its rows' (and
// columns') heightwise details (below the level's coarse rows) and
// widthwise details (right half); at the last stage also the coarse image.
std::vector<TileIndex> band_tiles(const PlanTask& t, const PartHeader& h, bool last_stage) {
  const int T = h.tile_size, fl = t.first_level;
  const int w0 = h.padded_width >> (fl - 1), h0 = h.padded_height >> (fl - 1);
  const BandColumns bc = band_columns(t, w0);
  std::vector<TileIndex> tiles;
  const auto rect = [&](int x0, int x1, int y0, int y1) {
    for (int ty = y0 / T; ty * T < y1; ++ty)
      for (int tx = x0 / T; tx * T < x1; ++tx) tiles.push_back({tx, ty});
  };
  const int levels = t.last_level - fl + 1;
  for (int j = 1; j <= levels; ++j) {
    const int wk = w0 >> (j - 1), nh = (h0 >> (j - 1)) / 2;
    const int o0 = t.row0 >> j, o1 = t.row1 >> j;
    rect(bc.col0 >> (j - 1), bc.col1 >> (j - 1), nh + o0, nh + o1);                 // heightwise details
    rect(wk / 2 + (bc.col0 >> j), wk / 2 + (bc.col1 >> j), o0, o1);                 // widthwise details
    if (j == levels && last_stage) rect(bc.col0 >> j, bc.col1 >> j, o0, o1);  // the coarse image
  }
  std::sort(tiles.begin(), tiles.end(), [](const TileIndex& a, const TileIndex& b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
  tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
  return tiles;
}

// Rows of the band's window of the image: the real columns x0..x1-1 the
// window needs (at least the last column, which padding repeats), read
// alone where the source can, cut from whole rows where it cannot.
class WindowRows {
 public:
  WindowRows(std::unique_ptr<RowReader> rows, int W, int C, int win0, int win1)
      : rows_(std::move(rows)), C_(C), x0_(std::min(win0, W - 1)), x1_(std::max(std::min(win1, W), x0_ + 1)) {
    windowed_ = x0_ == 0 && x1_ == W ? false : rows_->columns(x0_, x1_);
    row_.resize(static_cast<size_t>(windowed_ || (x0_ == 0 && x1_ == W) ? x1_ - x0_ : W) * C);
  }
  int x0() const { return x0_; }
  int count() const { return x1_ - x0_; }
  void skip(int n) { rows_->skip(n, row_.data()); }
  // The next row's window: C planes of count() samples.
  const float* next() {
    rows_->next(row_.data());
    const size_t full = row_.size() / C_, n = static_cast<size_t>(count());
    if (full != n)  // cut the window from the whole row, in place (planes move left)
      for (int c = 0; c < C_; ++c) std::memmove(row_.data() + c * n, row_.data() + c * full + x0_, n * sizeof(float));
    return row_.data();
  }

 private:
  std::unique_ptr<RowReader> rows_;
  int C_, x0_, x1_;
  bool windowed_ = false;
  std::vector<float> row_;
};

void run_band(const BuildPlan& plan, const PlanTask& t, const SliceSource& src, const StoreBuildOptions& so,
              const ResolvedBuild& rb) {
  const int z = t.first_slice;
  PartHeader header = rb.header(src, z, so);
  const bool integer = rb.kind.transform == TransformKind::kInteger;
  const bool last_stage = t.coarse_file.empty();
  const int fl = t.first_level, levels = t.last_level - fl + 1;
  const int W = src.info().width, H = src.info().height, C = static_cast<int>(src.info().channels.size());
  const int SW = header.padded_width >> (fl - 1), SH = header.padded_height >> (fl - 1);  // the stage's input
  const BandColumns bc = band_columns(t, SW);
  const int WW = bc.read1 - bc.read0;  // the window the decomposers see
  const BalancedScheme& scheme = BalancedScheme::of(*rb.filters);
  make_folder_of(t.part_file);
  TilePartWriter part(t.part_file, header, band_tiles(t, header, last_stage));

  // The coarse block this band keeps for the next stage.
  const int c0 = t.row0 >> levels, c1 = t.row1 >> levels;
  const int cx0 = bc.col0 >> levels, cw = (bc.col1 - bc.col0) >> levels;
  std::vector<uint32_t> coarse(last_stage ? 0 : static_cast<size_t>(c1 - c0) * cw * C);
  long long coarse_done = 0;
  // An output run of the window's decomposer, at its place in the whole
  // layout, cut to the band's own columns (the samples near the window's
  // cut edges are not the whole image's): heightwise details of level j
  // (x 0, the window's level width), widthwise details (x half that), or
  // the last level's coarse image.
  const auto emit = [&](int c, int y, int x, int w, const auto* v) {
    int gx = 0, own0 = 0, own1 = 0;
    bool is_coarse = true;
    for (int j = 1; j <= levels && is_coarse; ++j) {
      const int wwk = WW >> (j - 1), swk = SW >> (j - 1);
      if (x > 0 && x == wwk / 2) {
        gx = swk / 2 + (bc.read0 >> j) - x;
        own0 = swk / 2 + (bc.col0 >> j);
        own1 = swk / 2 + (bc.col1 >> j);
        is_coarse = false;
      } else if (x == 0 && w == wwk) {
        gx = bc.read0 >> (j - 1);
        own0 = bc.col0 >> (j - 1);
        own1 = bc.col1 >> (j - 1);
        is_coarse = false;
      }
    }
    if (is_coarse) {
      gx = bc.read0 >> levels;
      own0 = bc.col0 >> levels;
      own1 = bc.col1 >> levels;
    }
    const int a = std::max(gx + x, own0), b = std::min(gx + x + w, own1);  // global columns kept
    if (a >= b) return;
    const auto* s = v + (a - gx - x);
    if (is_coarse && !last_stage) {
      if (y < c0 || y >= c1) return;
      std::memcpy(coarse.data() + (static_cast<size_t>(y - c0) * C + c) * cw + (a - cx0), s,
                  static_cast<size_t>(b - a) * 4);
      coarse_done += b - a;
      return;
    }
    part.put(c, y, a, b - a, s);
  };

  std::unique_ptr<WindowRows> image;
  std::unique_ptr<CoarseRows> prev;
  if (fl == 1) {
    image = std::make_unique<WindowRows>(src.open(z), W, C, bc.read0, bc.read1);
    image->skip(std::min(t.read0, H - 1));  // a band below the image starts at its last row
  } else {
    prev = std::make_unique<CoarseRows>(plan, t, SW, C, !integer);
  }
  const double largest = integer ? 0 : largest_float_input(*rb.filters, rb.levels);
  float flo = INFINITY, fhi = -INFINITY;
  int32_t ilo = INT32_MAX, ihi = INT32_MIN;
  const auto check_float = [&](const float* row, int n, int x0, int y) {
    const SampleCheck k = check_finite_and_range(row, static_cast<size_t>(n) * C, largest);
    if (k.nonfinite != SampleCheck::kNone && !so.allow_nonfinite)
      throw IoError(src.name(z), "pixel " + std::to_string(x0 + k.nonfinite % n) + "," + std::to_string(y) +
                                     " is NaN or infinite (--allow-nonfinite stores it anyway)");
    if (k.too_large != SampleCheck::kNone)
      throw IoError(src.name(z), "values too large for the float transform at these levels (scale the data, or use fewer --levels)");
    flo = std::min(flo, k.lo);
    fhi = std::max(fhi, k.hi);
  };

  // An OpenEXR part writes its header first: stage 0 reads its rows once
  // to check them and find their range before any tile (build_store's
  // first pass, over this band's rows).
  const bool header_first = header.codec == StoreCodec::kExr;
  if (header_first && fl == 1) {
    WindowRows rows(src.open(z), W, C, bc.read0, bc.read1);
    rows.skip(std::min(t.read0, H - 1));
    for (int y = t.read0; y < t.read1 && (y < H || y == t.read0); ++y)
      check_float(rows.next(), rows.count(), rows.x0(), std::min(y, H - 1));
    part.set_value_range(std::isfinite(flo) ? flo : 0.f, std::isfinite(fhi) ? fhi : 0.f);
  }
  with_source_wavelet_errors(src.name(z), [&] {
    if (integer) {
      std::vector<std::unique_ptr<IntegerStreamingDecomposer>> dec;
      for (int c = 0; c < C; ++c)
        dec.push_back(std::make_unique<IntegerStreamingDecomposer>(
            scheme, WW, SH, levels, [&, c](int y, int x, int w, const int32_t* v) { emit(c, y, x, w, v); }, fl,
            t.read0));
      std::vector<int32_t> padded(static_cast<size_t>(WW) * C);
      for (int y = t.read0; y < t.read1; ++y) {
        if (prev) {
          prev->read(y, bc.read0, bc.read1, reinterpret_cast<uint32_t*>(padded.data()));
        } else if (y < H || y == t.read0) {  // below the image: its last row again
          const float* row = image->next();
          pad_integer_row(row, image->count(), WW, C, header.color, padded.data(), &ilo, &ihi);
        }
        for (int c = 0; c < C; ++c) dec[c]->push_row(padded.data() + static_cast<size_t>(c) * WW);
      }
    } else {
      std::vector<std::unique_ptr<StreamingDecomposer>> dec;
      for (int c = 0; c < C; ++c)
        dec.push_back(std::make_unique<StreamingDecomposer>(
            scheme, WW, SH, levels, [&, c](int y, int x, int w, const float* v) { emit(c, y, x, w, v); }, fl,
            t.read0));
      std::vector<float> padded(static_cast<size_t>(WW) * C);
      for (int y = t.read0; y < t.read1; ++y) {
        if (prev) {
          prev->read(y, bc.read0, bc.read1, reinterpret_cast<uint32_t*>(padded.data()));
        } else if (y < H || y == t.read0) {
          const float* row = image->next();
          check_float(row, image->count(), image->x0(), std::min(y, H - 1));
          pad_float_row(row, image->count(), WW, C, padded.data());
        }
        for (int c = 0; c < C; ++c) dec[c]->push_row(padded.data() + static_cast<size_t>(c) * WW);
      }
    }
  });
  // Stage 0 finds its rows' value range; merge joins the bands'.
  if (fl == 1 && !header_first) {
    if (integer) part.set_value_range(static_cast<float>(ilo), static_cast<float>(ihi));
    else part.set_value_range(std::isfinite(flo) ? flo : 0.f, std::isfinite(fhi) ? fhi : 0.f);
  }
  if (!last_stage) {
    const long long want = static_cast<long long>(c1 - c0) * cw * C;
    if (coarse_done != want)
      throw IoError(t.coarse_file, "internal: the band's halo gave " + std::to_string(coarse_done) + " of " +
                                       std::to_string(want) + " coarse samples");
    CoarseHeader ch;
    ch.width = static_cast<uint32_t>(cw);
    ch.row0 = static_cast<uint32_t>(c0);
    ch.row1 = static_cast<uint32_t>(c1);
    ch.channels = static_cast<uint32_t>(C);
    ch.is_float = integer ? 0 : 1;
    ch.col0 = static_cast<uint32_t>(cx0);
    write_coarse(t.coarse_file, ch, coarse);
  }
  part.commit();  // last: the part file's existence says the task is done
}

}  // namespace

std::string missing_task_file(const PlanTask& t) {
  if (!exists(t.part_file)) return "task " + std::to_string(t.id) + " is not done yet: no " + t.part_file;
  if (!t.coarse_file.empty() && !exists(t.coarse_file))
    return "task " + std::to_string(t.id) + " is not done yet: no " + t.coarse_file;
  return "";
}

void run_build_task(const BuildPlan& plan, int task) {
  if (task < 0 || task >= static_cast<int>(plan.tasks.size()))
    throw IoError(plan.output, "no task " + std::to_string(task) + " in the plan (tasks 0-" +
                                   std::to_string(plan.tasks.size() - 1) + ")");
  const PlanTask& t = plan.tasks[task];
  for (int n : t.needs) {
    const std::string m = missing_task_file(plan.tasks[n]);
    if (!m.empty()) throw IoError(plan.output, "task " + std::to_string(task) + " needs " + m);
  }
  const auto src = open_plan_inputs(plan);
  StoreBuildOptions so = store_build_options(plan.options, plan.output);
  if (t.kind == "slices") {
    so.first_slice = t.first_slice;
    so.last_slice = t.last_slice;
    make_folder_of(t.part_file);
    build_store(*src, t.part_file, so);
    return;
  }
  const ResolvedBuild rb = resolve_build(*src, plan.output, so);
  run_band(plan, t, *src, so, rb);
}

}  // namespace lw
