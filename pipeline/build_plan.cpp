#include "pipeline/build_plan.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_file.h"
#include "common/io_error.h"
#include "pipeline/source_errors.h"
#include "wavelet/error.h"
#include "wavelet/sizing.h"
#include "wavelet/streaming_decompose.h"
#include "wavelet/streaming_lifting.h"

namespace lw {
namespace {

// Which output of which stage level a sample run of a band's decomposer is
// (widths and positions as the decomposers emit them, see
// streaming_decompose.cpp): role 1: heightwise details (full level width,
// below the level's coarse rows), 2: widthwise details (right half), 0: the
// coarse image of the last level. level: 1..levels within the stage.
struct Emitted {
  int level, role, index;
};
Emitted classify(int width, int height, int levels, int y, int x, int w) {
  for (int j = 1; j <= levels; ++j) {
    const int wk = width >> (j - 1), nh = (height >> (j - 1)) / 2;
    if (x > 0 && x == wk / 2) return {j, 2, y};
    if (x == 0 && w == wk) return {j, 1, y - nh};
  }
  return {levels, 0, y};  // x == 0, half the last level's width
}

// Pushes zero rows from read0 on through the decomposer a band task runs
// (on a narrow image: which rows come out does not depend on the width)
// until every output of the band came out; *read1: the rows pushed. False
// when some never can (the halo above is too short).
bool dry_run(const BalancedScheme& scheme, bool integer, int width, int height, int first_level, int levels, int row0,
             int row1, int read0, int* read1) {
  // next[j][role]: the next output expected; done once it reaches the end.
  std::vector<std::array<int, 3>> next(levels + 1), end(levels + 1);
  for (int j = 1; j <= levels; ++j) {
    next[j] = {j == levels ? row0 >> j : 0, row0 >> j, row0 >> j};
    end[j] = {j == levels ? row1 >> j : 0, row1 >> j, row1 >> j};
  }
  bool gap = false;
  const auto seen = [&](int y, int x, int w) {
    const Emitted e = classify(width, height, levels, y, x, w);
    int& n = next[e.level][e.role];
    if (e.index < (row0 >> e.level) || n >= end[e.level][e.role]) return;
    if (e.index == n) ++n;
    else gap = true;  // an output of the band was skipped: it never comes
  };
  const auto complete = [&] {
    for (int j = 1; j <= levels; ++j)
      for (int r = 0; r < 3; ++r)
        if (next[j][r] < end[j][r]) return false;
    return true;
  };
  if (integer) {
    std::vector<int32_t> row(width, 0);
    IntegerStreamingDecomposer d(scheme, width, height, levels, [&](int y, int x, int w, const int32_t*) { seen(y, x, w); },
                                 first_level, read0);
    for (int r = read0; r < height && !gap && !complete(); ++r) {
      d.push_row(row.data());
      *read1 = r + 1;
    }
  } else {
    std::vector<float> row(width, 0.f);
    StreamingDecomposer d(scheme, width, height, levels, [&](int y, int x, int w, const float*) { seen(y, x, w); },
                          first_level, read0);
    for (int r = read0; r < height && !gap && !complete(); ++r) {
      d.push_row(row.data());
      *read1 = r + 1;
    }
  }
  return !gap && complete();
}

// The narrowest width the decomposer takes for these levels (a dry run's).
int narrow_width(const BalancedScheme& scheme, int width, int height, int first_level, int levels) {
  for (int w = 1 << levels; w < width; w += 1 << levels) {
    try {
      check_levels(w << (first_level - 1), height << (first_level - 1), first_level - 1 + levels, scheme, "plan");
      return w;
    } catch (const WaveletError&) {
    }
  }
  return width;
}

std::string absolute(const std::string& path, const std::string& workdir) {
  return !path.empty() && path[0] == '/' ? path : workdir + "/" + path;
}

// One band of a stage: rows (and columns) of the stage's input image
// (level first - 1); col1 == 0: the whole width.
struct BandRows {
  int row0, row1, read0, read1, col0 = 0, col1 = 0, read_col0 = 0, read_col1 = 0;
};
struct StagePlan {
  int first_level, last_level;
  std::vector<BandRows> bands;
};

// The grid of R x C blocks a stage of w x h splits into, from at most
// `rows` x `cols` units: the most blocks up to `most`, and of those the
// grid with the shortest cuts, (R-1) * w + (C-1) * h: the halo a cut
// costs is about the same per sample of cut in both directions.
std::pair<int, int> block_grid(int w, int h, int rows, int cols, int most) {
  std::pair<int, int> best{1, 1};
  long long best_cut = 0;
  for (int r = 1; r <= std::min(rows, most); ++r) {
    const int c = std::min(cols, most / r);
    const long long cut = static_cast<long long>(r - 1) * w + static_cast<long long>(c - 1) * h;
    const int n = r * c, best_n = best.first * best.second;
    if (n > best_n || (n == best_n && cut < best_cut)) {
      best = {r, c};
      best_cut = cut;
    }
  }
  return best;
}

// The columns halo of columns col0..col1-1 of a w x h stage input: the
// rows halo of the transposed sizes (the same 1D kernels run both ways),
// widened to multiples of 2^levels (the window's samples then sit at the
// whole image's phase at every level) and until the window takes the levels.
void block_read_cols(const BalancedScheme& scheme, bool integer, int w, int h, int first_level, int levels, int col0,
                     int col1, int* read0, int* read1) {
  const int nh = narrow_width(scheme, h, w, first_level, levels);
  band_read_rows(scheme, integer, nh, w, first_level, levels, col0, col1, read0, read1);
  const int step = 1 << levels;
  *read0 = *read0 / step * step;
  *read1 = std::min(w, (*read1 + step - 1) / step * step);
  for (;;) {
    try {
      check_levels((*read1 - *read0) << (first_level - 1), h << (first_level - 1), first_level - 1 + levels, scheme,
                   "plan");
      return;
    } catch (const WaveletError&) {
      if (*read0 == 0 && *read1 == w) throw;
      *read0 = std::max(0, *read0 - step);
      *read1 = std::min(w, *read1 + step);
    }
  }
}

// The stages of one slice of PW x PH (padded) in at most n tasks a stage.
// A level ends a stage only where its coarse image is a whole number of
// tiles in both directions (aligned()): otherwise a tile would hold
// samples of two stages (coarse samples that the next stage transforms
// further, and this stage's details beside them), which no task could
// code whole; such a level and all after it stay in the last stage.
// A source without column windows (SliceSource::column_windows: each
// block would decode every row of its band, whatever its columns) gets
// rows alone at stage 0 wherever they give as many tasks as blocks would.
std::vector<StagePlan> plan_stages(const BalancedScheme& scheme, bool integer, int PW, int PH, int T, int L, int n,
                                   bool column_windows) {
  std::vector<StagePlan> stages;
  const auto aligned = [&](int level) { return (PH >> level) % T == 0 && (PW >> level) % T == 0; };
  const long long total = static_cast<long long>(PW) * PH;
  int k = 0;  // levels done
  for (;;) {
    const int h = PH >> k, w = PW >> k;
    // Each band about one task's share of the slice (a stage's bands do a
    // quarter of the stage before's work per level): every task then costs
    // about the same, and later stages do not start many tiny processes.
    const long long share = (static_cast<long long>(h) * w * n + total - 1) / total;
    const int most = static_cast<int>(std::min<long long>(n, share));
    // Named ints, not a structured binding: the lambdas below use them, which
    // C++17 does not allow of bindings (clang refuses it; fuzz builds use clang).
    std::pair<int, int> grid = block_grid(w, h, h / (T << 1), w / (T << 1), most);
    if (k == 0 && !column_windows) {
      const std::pair<int, int> bands = block_grid(w, h, h / (T << 1), 1, most);
      if (bands.first >= grid.first * grid.second) grid = bands;
    }
    const int R = grid.first, C = grid.second;
    const bool split = k + 1 < L && aligned(k + 1) && R * C >= 2;
    StagePlan s;
    s.first_level = k + 1;
    if (!split) {  // the rest on one task
      s.last_level = L;
      s.bands.push_back({0, h, 0, h});
      stages.push_back(s);
      return stages;
    }
    int most_levels = 1;  // as many levels as keep the stage's blocks (a whole side takes any)
    while (k + most_levels + 1 < L && aligned(k + most_levels + 1) &&
           (R == 1 || h / (T << (most_levels + 1)) >= R) && (C == 1 || w / (T << (most_levels + 1)) >= C))
      ++most_levels;
    // The rows and columns of the blocks, with their halos, for d levels.
    std::vector<BandRows> rows, cols;
    const auto cut = [&](int d) {
      const int unit = T << d, urows = h / unit, ucols = w / unit;
      const int nw = narrow_width(scheme, w, h, k + 1, d);
      rows.assign(R, {});
      cols.assign(C, {});
      for (int b = 0; b < R; ++b) {
        BandRows& r = rows[b];
        r.row0 = static_cast<int>(static_cast<long long>(urows) * b / R) * unit;
        r.row1 = static_cast<int>(static_cast<long long>(urows) * (b + 1) / R) * unit;
        band_read_rows(scheme, integer, nw, h, k + 1, d, r.row0, r.row1, &r.read0, &r.read1);
      }
      for (int b = 0; b < C && C > 1; ++b) {
        BandRows& c = cols[b];
        c.col0 = static_cast<int>(static_cast<long long>(ucols) * b / C) * unit;
        c.col1 = static_cast<int>(static_cast<long long>(ucols) * (b + 1) / C) * unit;
        block_read_cols(scheme, integer, w, h, k + 1, d, c.col0, c.col1, &c.read_col0, &c.read_col1);
      }
    };
    // The depth whose stage ends soonest: its largest block's window (the
    // halo grows as 2^d) plus the next stage's work (a quarter a level),
    // both as parts of this stage's image.
    int d = most_levels;
    double soonest = INFINITY;
    for (int e = 1; e <= most_levels; ++e) {
      cut(e);
      double largest = 0;
      for (const BandRows& r : rows)
        for (const BandRows& c : cols)
          largest = std::max(largest, static_cast<double>(r.read1 - r.read0) *
                                          (C > 1 ? c.read_col1 - c.read_col0 : w));
      const double end = largest / (static_cast<double>(h) * w) + std::ldexp(1.0, -2 * e);
      if (end < soonest) {
        soonest = end;
        d = e;
      }
    }
    cut(d);
    s.last_level = k + d;
    for (const BandRows& r : rows)
      for (const BandRows& c : cols)
        s.bands.push_back({r.row0, r.row1, r.read0, r.read1, c.col0, c.col1, c.read_col0, c.read_col1});
    stages.push_back(s);
    k += d;
  }
}

std::string part_name(const std::string& parts, int id, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "/task-%04d.%s", id, ext);
  return parts + buf;
}

}  // namespace

void band_read_rows(const BalancedScheme& scheme, bool integer, int width, int height, int first_level, int levels,
                    int row0, int row1, int* read0, int* read1) {
  for (int r0 = row0; r0 >= 0; --r0) {
    if (dry_run(scheme, integer, width, height, first_level, levels, row0, row1, r0, read1)) {
      *read0 = r0;
      return;
    }
  }
  throw WaveletError("plan", "internal: no halo gives rows " + std::to_string(row0) + "-" + std::to_string(row1));
}

StoreBuildOptions store_build_options(const PlanOptions& p, const std::string& out) {
  StoreBuildOptions o;
  o.build.filter = p.filter;
  o.build.levels = p.levels;
  o.build.tile_size = p.tile_size;
  o.build.threads = p.threads;
  o.allow_nonfinite = p.allow_nonfinite;
  try {
    o.build.fit = parse_fit(p.fit);
    o.build.layout = parse_layout(p.layout);
  } catch (const std::invalid_argument& e) {
    throw IoError(out, e.what());
  }
  parse_store_choices(p.compression, p.codec, p.transform, p.color, out, &o);
  if (!p.spacing.empty()) {
    char tail = 0;
    if (std::sscanf(p.spacing.c_str(), "%f,%f,%f%c", &o.spacing[0], &o.spacing[1], &o.spacing[2], &tail) != 3 ||
        !(o.spacing[0] > 0 && o.spacing[1] > 0 && o.spacing[2] > 0) || !std::isfinite(o.spacing[0]) ||
        !std::isfinite(o.spacing[1]) || !std::isfinite(o.spacing[2]))
      throw IoError(out, "--spacing wants X,Y,Z (three positive numbers), got '" + p.spacing + "'");
  }
  return o;
}

std::unique_ptr<SliceSource> open_plan_inputs(const BuildPlan& plan) {
  RawSpec spec;
  if (!plan.options.raw.empty()) {
    try {
      spec = parse_raw_spec(plan.options.raw);
    } catch (const std::invalid_argument& e) {
      throw IoError(plan.inputs.at(0), e.what());
    }
  }
  return open_slices(plan.inputs, plan.options.raw.empty() ? nullptr : &spec);
}

BuildPlan make_build_plan(const std::vector<std::string>& inputs, const std::string& output, const PlanOptions& o,
                          int tasks, long long min_task_samples) {
  if (tasks < 1) throw IoError(output, "--tasks wants at least 1");
  if (min_task_samples < 0) throw IoError(output, "--min-task-samples wants 0 or more");
  BuildPlan plan;
  char cwd[4096];
  if (!::getcwd(cwd, sizeof cwd)) throw IoError(output, "cannot find the working folder");
  plan.workdir = cwd;
  plan.output = output;
  plan.inputs = inputs;
  plan.options = o;
  const auto src = open_plan_inputs(plan);
  const StoreBuildOptions so = store_build_options(o, output);
  const ResolvedBuild rb = resolve_build(*src, output, so);
  const int count = src->count();
  plan.slices = count;
  const std::string parts = absolute(output, plan.workdir) + ".parts";
  const char* ext = store_extension(rb.kind.codec);
  // No more tasks than the work justifies (min_task_samples each).
  const long long slice_samples = static_cast<long long>(src->info().width) * src->info().height *
                                  static_cast<long long>(src->info().channels.size());
  const auto most = [&](long long samples) {
    return min_task_samples == 0 ? tasks : static_cast<int>(std::clamp<long long>(samples / min_task_samples, 1, tasks));
  };
  const int bands_a_slice = std::min(tasks / count, most(slice_samples));
  const bool bands = rb.streaming && count < tasks && bands_a_slice >= 2;
  if (!bands) {  // slice ranges
    const int n = std::min({tasks, count, most(slice_samples * count)});
    for (int i = 0; i < n; ++i) {
      PlanTask t;
      t.id = i;
      t.kind = "slices";
      t.first_slice = static_cast<int>(static_cast<long long>(count) * i / n);
      t.last_slice = static_cast<int>(static_cast<long long>(count) * (i + 1) / n) - 1;
      t.part_file = part_name(parts, i, ext);
      plan.tasks.push_back(t);
    }
    return plan;
  }
  const PartHeader h = rb.header(*src, 0, so);
  const BalancedScheme& scheme = BalancedScheme::of(*rb.filters);
  const bool integer = rb.kind.transform == TransformKind::kInteger;
  std::vector<StagePlan> stages;
  with_source_wavelet_errors(src->name(0), [&] {
    stages = plan_stages(scheme, integer, h.padded_width, h.padded_height, h.tile_size, rb.levels, bands_a_slice,
                         src->column_windows);
  });
  plan.stages = static_cast<int>(stages.size());
  // Stage by stage, slice by slice; a band needs the bands of the stage
  // before whose coarse rows (and columns) overlap those it reads.
  std::vector<std::vector<int>> ids(count);  // per slice: the previous stage's task ids
  for (size_t s = 0; s < stages.size(); ++s) {
    const StagePlan& st = stages[s];
    const bool last = s + 1 == stages.size();
    for (int z = 0; z < count; ++z) {
      std::vector<int> mine;
      for (const BandRows& b : st.bands) {
        PlanTask t;
        t.id = static_cast<int>(plan.tasks.size());
        t.stage = static_cast<int>(s);
        t.kind = "band";
        t.first_slice = t.last_slice = z;
        t.first_level = st.first_level;
        t.last_level = st.last_level;
        t.row0 = b.row0;
        t.row1 = b.row1;
        t.read0 = b.read0;
        t.read1 = b.read1;
        t.col0 = b.col0;
        t.col1 = b.col1;
        t.read_col0 = b.read_col0;
        t.read_col1 = b.read_col1;
        t.part_file = part_name(parts, t.id, ext);
        if (!last) t.coarse_file = part_name(parts, t.id, "coarse");
        if (s > 0) {
          const int shift = stages[s - 1].last_level - stages[s - 1].first_level + 1;
          for (int prev : ids[z]) {
            const PlanTask& p = plan.tasks[prev];
            const bool cols = p.col1 == 0 || b.col1 == 0 ||
                              ((p.col0 >> shift) < b.read_col1 && (p.col1 >> shift) > b.read_col0);
            if ((p.row0 >> shift) < b.read1 && (p.row1 >> shift) > b.read0 && cols) t.needs.push_back(prev);
          }
        }
        mine.push_back(t.id);
        plan.tasks.push_back(t);
      }
      ids[z] = mine;
    }
  }
  return plan;
}

void enter_plan_workdir(const BuildPlan& plan) {
  if (::chdir(plan.workdir.c_str()) != 0)
    throw IoError(plan.workdir, std::string("cannot enter the plan's workdir: ") + std::strerror(errno));
}

std::string build_plan_json(const BuildPlan& p) {
  using nlohmann::json;
  json j;
  j["version"] = p.version;
  j["workdir"] = p.workdir;
  j["output"] = p.output;
  j["inputs"] = p.inputs;
  const PlanOptions& o = p.options;
  j["options"] = {{"filter", o.filter}, {"fit", o.fit}, {"layout", o.layout}, {"compression", o.compression},
                  {"codec", o.codec}, {"transform", o.transform}, {"color", o.color}, {"raw", o.raw},
                  {"spacing", o.spacing}, {"levels", o.levels}, {"tile_size", o.tile_size}, {"threads", o.threads},
                  {"allow_nonfinite", o.allow_nonfinite}};
  j["stages"] = p.stages;
  j["slices"] = p.slices;
  j["tasks"] = json::array();
  for (const PlanTask& t : p.tasks) {
    json a = {{"id", t.id}, {"stage", t.stage}, {"kind", t.kind}, {"slices", {t.first_slice, t.last_slice}}};
    if (t.kind == "band") {
      a["levels"] = {t.first_level, t.last_level};
      a["rows"] = {t.row0, t.row1};
      a["read_rows"] = {t.read0, t.read1};
      if (t.col1 > 0) {
        a["cols"] = {t.col0, t.col1};
        a["read_cols"] = {t.read_col0, t.read_col1};
      }
      if (!t.coarse_file.empty()) a["coarse_file"] = t.coarse_file;
    }
    a["part_file"] = t.part_file;
    a["needs"] = t.needs;
    j["tasks"].push_back(a);
  }
  return j.dump(1) + "\n";
}

void write_build_plan(const BuildPlan& plan, const std::string& path) {
  const std::string text = build_plan_json(plan);
  write_stream_atomically(path, [&](std::ostream& out) { out << text; });
}

BuildPlan read_build_plan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open the plan");
  BuildPlan p;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    p.version = j.at("version").get<int>();
    if (p.version != 1) throw IoError(path, "plan version " + std::to_string(p.version) + " (this Lenswave reads 1)");
    p.workdir = j.at("workdir").get<std::string>();
    p.output = j.at("output").get<std::string>();
    p.inputs = j.at("inputs").get<std::vector<std::string>>();
    const auto& o = j.at("options");
    PlanOptions& q = p.options;
    q.filter = o.at("filter");
    q.fit = o.at("fit");
    q.layout = o.at("layout");
    q.compression = o.at("compression");
    q.codec = o.at("codec");
    q.transform = o.at("transform");
    q.color = o.at("color");
    q.raw = o.at("raw");
    q.spacing = o.at("spacing");
    q.levels = o.at("levels");
    q.tile_size = o.at("tile_size");
    q.threads = o.at("threads");
    q.allow_nonfinite = o.at("allow_nonfinite");
    p.stages = j.at("stages");
    p.slices = j.at("slices");
    for (const auto& a : j.at("tasks")) {
      PlanTask t;
      t.id = a.at("id");
      t.stage = a.at("stage");
      t.kind = a.at("kind");
      t.first_slice = a.at("slices").at(0);
      t.last_slice = a.at("slices").at(1);
      if (t.kind == "band") {
        t.first_level = a.at("levels").at(0);
        t.last_level = a.at("levels").at(1);
        t.row0 = a.at("rows").at(0);
        t.row1 = a.at("rows").at(1);
        t.read0 = a.at("read_rows").at(0);
        t.read1 = a.at("read_rows").at(1);
        if (a.contains("cols")) {
          t.col0 = a.at("cols").at(0);
          t.col1 = a.at("cols").at(1);
          t.read_col0 = a.at("read_cols").at(0);
          t.read_col1 = a.at("read_cols").at(1);
          if (!(t.read_col0 >= 0 && t.read_col0 <= t.col0 && t.col0 < t.col1 && t.col1 <= t.read_col1))
            throw IoError(path, "task " + std::to_string(t.id) + " has columns out of order");
        }
        if (a.contains("coarse_file")) t.coarse_file = a.at("coarse_file");
      } else if (t.kind != "slices") {
        throw IoError(path, "task " + std::to_string(t.id) + " has an unknown kind '" + t.kind + "'");
      }
      t.part_file = a.at("part_file");
      t.needs = a.at("needs").get<std::vector<int>>();
      if (t.id != static_cast<int>(p.tasks.size())) throw IoError(path, "task ids must be 0, 1, 2, ... in order");
      for (int n : t.needs)
        if (n < 0 || n >= t.id) throw IoError(path, "task " + std::to_string(t.id) + " needs an unknown task");
      p.tasks.push_back(t);
    }
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path, std::string("not a build plan: ") + e.what());
  }
  if (p.tasks.empty()) throw IoError(path, "a plan without tasks");
  return p;
}

}  // namespace lw
