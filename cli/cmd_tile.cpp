// `lenswave tile`: surfaces between contours on adjacent slices (Meyers).
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "cli/commands.h"
#include "io/contour_io.h"
#include "io/io_error.h"
#include "tiling/greedy_tiling.h"
#include "tiling/multires_tiling.h"
#include "tiling/optimal_tiling.h"

namespace lw::cli {

void add_tile(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "tile",
      "Tile contours on adjacent slices into a surface mesh.\n"
      "Contour files: one \"x y\" per line, a blank line between contours, \"z VALUE\" before a contour sets its\n"
      "height (default: its index). All contours of all files, in order, form the stack: each is one slice, and\n"
      "each consecutive pair is tiled into one band of the mesh.");
  auto files = std::make_shared<std::vector<std::string>>();
  auto stack = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto method = std::make_shared<std::string>("filterbank");
  auto cost = std::make_shared<std::string>("area");
  auto base = std::make_shared<int>(64);
  auto stats = std::make_shared<bool>(false);
  cmd->add_option("CONTOURS", *files, "Contour files (a pair A B, or a stack)");
  cmd->add_option("--stack", *stack, "A file holding a whole stack of contours (after any CONTOURS)");
  cmd->add_option("-o,--output", *out, "Mesh: .obj, .ply or .stl")->required();
  cmd->add_option("--method", *method,
                  "filterbank (multiresolution, default), fku (optimal, Fuchs-Kedem-Uselton), greedy-cs "
                  "(Christiansen-Sederberg), greedy-gd (Ganapathy-Dennehy)")
      ->check(CLI::IsMember({"filterbank", "fku", "greedy-cs", "greedy-gd"}));
  cmd->add_option("--base", *base, "Base-case size of the multiresolution method (default 64)")->check(CLI::Range(4, 1 << 20));
  cmd->add_option("--cost", *cost, "Goal function: area (default) or span (total span length)")
      ->check(CLI::IsMember({"area", "span"}));
  cmd->add_flag("--stats", *stats, "Print one JSON line: cost, seconds, vertices, triangles, edges_examined");
  cmd->callback([=] {
    if (!stack->empty()) files->push_back(*stack);
    if (files->empty()) throw IoError(*out, "give contour files (a pair A B, or --stack FILE)");
    std::vector<tiling::Contour> contours;
    for (const std::string& f : *files)
      for (const tiling::Contour& c : read_contours(f)) contours.push_back(c);
    if (contours.size() < 2) throw IoError((*files)[0], "tiling needs at least two contours (two slices)");
    const tiling::TileCost goal = *cost == "span" ? tiling::TileCost::kSpanLength : tiling::TileCost::kArea;
    Mesh mesh;
    double total = 0, seconds = 0;
    long long examined = 0;
    int shared = -1;  // where the previous band's Q (this band's P) sits in the mesh
    std::vector<tiling::Point2> shared_points;
    for (size_t s = 0; s + 1 < contours.size(); ++s) {
      tiling::Contour p = contours[s], q = contours[s + 1];
      tiling::make_counter_clockwise(&p);
      tiling::make_counter_clockwise(&q);
      const auto t0 = std::chrono::steady_clock::now();
      tiling::Band band;
      if (*method == "filterbank") {
        tiling::MultiresOptions o;
        o.base = *base;
        o.cost = goal;
        tiling::MultiresResult r = tiling::filter_bank_tiling(p, q, o);
        band = r.band;
        examined += r.edges_examined;
        p = r.p;  // the band refers to the resampled contours
        q = r.q;
      } else if (*method == "fku") {
        band = tiling::optimal_tiling(p, q, goal);
      } else {
        band = tiling::greedy_tiling(p, q,
                                     *method == "greedy-cs" ? tiling::GreedyRule::kShorterDiagonal
                                                            : tiling::GreedyRule::kNormalizedArcLength,
                                     goal);
      }
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      total += band.cost;
      const bool same = shared >= 0 && shared_points.size() == p.points.size() &&
                        std::equal(p.points.begin(), p.points.end(), shared_points.begin(),
                                   [](const tiling::Point2& a, const tiling::Point2& b) { return a.x == b.x && a.y == b.y; });
      shared = append_band(p, q, band, &mesh, same ? shared : -1);
      shared_points = q.points;
    }
    write_mesh(*out, mesh);
    if (*stats)
      std::printf("{\"cost\": %.9g, \"seconds\": %.6f, \"vertices\": %zu, \"triangles\": %zu, \"edges_examined\": %lld}\n",
                  total, seconds, mesh.vertices.size(), mesh.triangles.size(), examined);
  });
}

}  // namespace lw::cli
