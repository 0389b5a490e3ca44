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

// A coarse file: rows row0..row1-1 of the coarse image of one stage, each
// row C planes of `width` samples, int32 or float32 (4 bytes), after a
// 32-byte header: magic "LWCOARSE", u32 width, row0, row1, channels, is_float,
// reserved. Host byte order: coarse files live for one build, on one cluster.
struct CoarseHeader {
  char magic[8] = {'L', 'W', 'C', 'O', 'A', 'R', 'S', 'E'};
  uint32_t width = 0, row0 = 0, row1 = 0, channels = 0, is_float = 0, reserved = 0;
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
// that hold them.
class CoarseRows {
 public:
  CoarseRows(const BuildPlan& plan, const PlanTask& t, int width, int channels, bool is_float)
      : width_(width), channels_(channels) {
    for (int n : t.needs) {
      const std::string& path = plan.tasks[n].coarse_file;
      File f;
      f.path = path;
      f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (f.fd < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
      CoarseHeader h;
      if (::pread(f.fd, &h, sizeof h, 0) != static_cast<ssize_t>(sizeof h) ||
          std::memcmp(h.magic, CoarseHeader().magic, 8) != 0)
        throw IoError(path, "not a coarse file of this build");
      if (static_cast<int>(h.width) != width || static_cast<int>(h.channels) != channels ||
          (h.is_float != 0) != is_float || h.row0 > h.row1)
        throw IoError(path, "a coarse file of another build (size, channels or type differ)");
      struct stat st;
      if (::fstat(f.fd, &st) != 0 ||
          st.st_size != static_cast<off_t>(sizeof h + static_cast<size_t>(h.row1 - h.row0) * row_bytes()))
        throw IoError(path, "truncated coarse file");
      f.row0 = static_cast<int>(h.row0);
      f.row1 = static_cast<int>(h.row1);
      files_.push_back(std::move(f));
    }
  }
  ~CoarseRows() {
    for (File& f : files_) ::close(f.fd);
  }
  size_t row_bytes() const { return static_cast<size_t>(width_) * channels_ * 4; }
  // Row y (C planes of width samples, 4 bytes each) into out.
  void read(int y, void* out) const {
    for (const File& f : files_)
      if (y >= f.row0 && y < f.row1) {
        const off_t at = static_cast<off_t>(sizeof(CoarseHeader) + static_cast<size_t>(y - f.row0) * row_bytes());
        if (::pread(f.fd, out, row_bytes(), at) != static_cast<ssize_t>(row_bytes()))
          throw IoError(f.path, "cannot read coarse row " + std::to_string(y));
        return;
      }
    throw IoError(files_.empty() ? "plan" : files_[0].path, "internal: no needed task holds coarse row " + std::to_string(y));
  }

 private:
  struct File {
    std::string path;
    int fd = -1, row0 = 0, row1 = 0;
  };
  int width_, channels_;
  std::vector<File> files_;
};

// The tiles a band owns: at every level of its stage, its rows' heightwise
// details (full level width) and widthwise details (right half); at the
// last stage also the coarse image.
std::vector<TileIndex> band_tiles(const PlanTask& t, const PartHeader& h, bool last_stage) {
  const int T = h.tile_size, fl = t.first_level;
  const int w0 = h.padded_width >> (fl - 1), h0 = h.padded_height >> (fl - 1);
  std::vector<TileIndex> tiles;
  const auto rect = [&](int x0, int x1, int y0, int y1) {
    for (int ty = y0 / T; ty * T < y1; ++ty)
      for (int tx = x0 / T; tx * T < x1; ++tx) tiles.push_back({tx, ty});
  };
  const int levels = t.last_level - fl + 1;
  for (int j = 1; j <= levels; ++j) {
    const int wk = w0 >> (j - 1), nh = (h0 >> (j - 1)) / 2;
    const int o0 = t.row0 >> j, o1 = t.row1 >> j;
    rect(0, wk, nh + o0, nh + o1);    // heightwise details
    rect(wk / 2, wk, o0, o1);         // widthwise details
    if (j == levels && last_stage) rect(0, wk / 2, o0, o1);  // the coarse image
  }
  std::sort(tiles.begin(), tiles.end(), [](const TileIndex& a, const TileIndex& b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
  tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
  return tiles;
}

void run_band(const BuildPlan& plan, const PlanTask& t, const SliceSource& src, const StoreBuildOptions& so,
              const ResolvedBuild& rb) {
  const int z = t.first_slice;
  PartHeader header = rb.header(src, z, so);
  const bool integer = rb.kind.transform == TransformKind::kInteger;
  const bool last_stage = t.coarse_file.empty();
  const int fl = t.first_level, levels = t.last_level - fl + 1;
  const int W = src.info().width, H = src.info().height, C = static_cast<int>(src.info().channels.size());
  const int SW = header.padded_width >> (fl - 1), SH = header.padded_height >> (fl - 1);  // the stage's input
  const BalancedScheme& scheme = BalancedScheme::of(*rb.filters);
  make_folder_of(t.part_file);
  TilePartWriter part(t.part_file, header, band_tiles(t, header, last_stage));

  // The coarse rows this band keeps for the next stage.
  const int c0 = t.row0 >> levels, c1 = t.row1 >> levels, cw = SW >> levels;
  std::vector<uint32_t> coarse(last_stage ? 0 : static_cast<size_t>(c1 - c0) * cw * C);
  long long coarse_done = 0;
  const auto keep = [&](int c, int y, int x, int w, const void* v) {
    if (last_stage || x != 0 || w != cw || y < c0 || y >= c1) return false;
    std::memcpy(coarse.data() + (static_cast<size_t>(y - c0) * C + c) * cw, v, static_cast<size_t>(cw) * 4);
    ++coarse_done;
    return true;
  };

  std::unique_ptr<RowReader> image;
  std::unique_ptr<CoarseRows> prev;
  std::vector<float> row(static_cast<size_t>(W) * C);
  if (fl == 1) {
    image = src.open(z);
    image->skip(std::min(t.read0, H - 1), row.data());  // a band below the image starts at its last row
  } else {
    prev = std::make_unique<CoarseRows>(plan, t, SW, C, !integer);
  }
  const double largest = integer ? 0 : largest_float_input(*rb.filters, rb.levels);
  float flo = INFINITY, fhi = -INFINITY;
  int32_t ilo = INT32_MAX, ihi = INT32_MIN;
  const auto check_float = [&](int y) {
    const SampleCheck k = check_finite_and_range(row.data(), row.size(), largest);
    if (k.nonfinite != SampleCheck::kNone && !so.allow_nonfinite)
      throw IoError(src.name(z), "pixel " + std::to_string(k.nonfinite % W) + "," + std::to_string(y) +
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
    const auto rows = src.open(z);
    rows->skip(std::min(t.read0, H - 1), row.data());
    for (int y = t.read0; y < t.read1 && (y < H || y == t.read0); ++y) {
      rows->next(row.data());
      check_float(std::min(y, H - 1));
    }
    part.set_value_range(std::isfinite(flo) ? flo : 0.f, std::isfinite(fhi) ? fhi : 0.f);
  }
  with_source_wavelet_errors(src.name(z), [&] {
    if (integer) {
      std::vector<std::unique_ptr<IntegerStreamingDecomposer>> dec;
      for (int c = 0; c < C; ++c)
        dec.push_back(std::make_unique<IntegerStreamingDecomposer>(
            scheme, SW, SH, levels,
            [&, c](int y, int x, int w, const int32_t* v) {
              if (!keep(c, y, x, w, v)) part.put(c, y, x, w, v);
            },
            fl, t.read0));
      std::vector<int32_t> padded(static_cast<size_t>(SW) * C);
      for (int y = t.read0; y < t.read1; ++y) {
        if (prev) {
          prev->read(y, padded.data());
        } else if (y < H || y == t.read0) {  // below the image: its last row again
          image->next(row.data());
          pad_integer_row(row.data(), W, SW, C, header.color, padded.data(), &ilo, &ihi);
        }
        for (int c = 0; c < C; ++c) dec[c]->push_row(padded.data() + static_cast<size_t>(c) * SW);
      }
    } else {
      std::vector<std::unique_ptr<StreamingDecomposer>> dec;
      for (int c = 0; c < C; ++c)
        dec.push_back(std::make_unique<StreamingDecomposer>(
            scheme, SW, SH, levels,
            [&, c](int y, int x, int w, const float* v) {
              if (!keep(c, y, x, w, v)) part.put(c, y, x, w, v);
            },
            fl, t.read0));
      std::vector<float> padded(static_cast<size_t>(SW) * C);
      for (int y = t.read0; y < t.read1; ++y) {
        if (prev) {
          prev->read(y, padded.data());
        } else if (y < H || y == t.read0) {
          image->next(row.data());
          check_float(std::min(y, H - 1));
          pad_float_row(row.data(), W, SW, C, padded.data());
        }
        for (int c = 0; c < C; ++c) dec[c]->push_row(padded.data() + static_cast<size_t>(c) * SW);
      }
    }
  });
  // Stage 0 finds its rows' value range; merge joins the bands'.
  if (fl == 1 && !header_first) {
    if (integer) part.set_value_range(static_cast<float>(ilo), static_cast<float>(ihi));
    else part.set_value_range(std::isfinite(flo) ? flo : 0.f, std::isfinite(fhi) ? fhi : 0.f);
  }
  if (!last_stage) {
    if (coarse_done != static_cast<long long>(c1 - c0) * C)
      throw IoError(t.coarse_file, "internal: the band's halo gave " + std::to_string(coarse_done) + " of " +
                                       std::to_string(static_cast<long long>(c1 - c0) * C) + " coarse rows");
    CoarseHeader ch;
    ch.width = static_cast<uint32_t>(cw);
    ch.row0 = static_cast<uint32_t>(c0);
    ch.row1 = static_cast<uint32_t>(c1);
    ch.channels = static_cast<uint32_t>(C);
    ch.is_float = integer ? 0 : 1;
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
