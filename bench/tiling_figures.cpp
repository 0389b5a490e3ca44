// Data for Meyers' Figures 8-10 on real-shaped contour pairs: the head
// phantom's iso-contours on adjacent slices and synthetic "gyri" outlines
// (many harmonics, slowly changing from slice to slice), each sampled at n
// vertices by arc length.
//
//   tiling_figures HEAD_PHANTOM_DIR OUT_DIR [MAX_N]
//
// writes OUT_DIR/fig8_time.csv (method, n, pair, seconds, cost),
// fig9_base.csv (base, n, pair, cost_ratio) and fig10_edges.csv (method, n,
// pair, edges_per_vertex), and prints the summary the notes quote.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "io/slice_source.h"
#include "tiling/iso_contour.h"
#include "tiling/multires_tiling.h"
#include "tiling/optimal_tiling.h"

using namespace lw;
using namespace lw::tiling;

namespace {

// `c` resampled at n points evenly spaced along its length.
Contour by_arc_length(const Contour& c, int n) {
  const int m = static_cast<int>(c.points.size());
  std::vector<double> acc(m + 1, 0.0);
  for (int i = 0; i < m; ++i) {
    const Point2 &a = c.points[i], &b = c.points[(i + 1) % m];
    acc[i + 1] = acc[i] + std::hypot(b.x - a.x, b.y - a.y);
  }
  Contour out;
  out.z = c.z;
  int e = 0;
  for (int k = 0; k < n; ++k) {
    const double s = acc[m] * k / n;
    while (acc[e + 1] < s) ++e;
    const double t = (s - acc[e]) / std::max(1e-300, acc[e + 1] - acc[e]);
    const Point2 &a = c.points[e], &b = c.points[(e + 1) % m];
    out.points.push_back({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t});
  }
  return out;
}

// A fine outline with indentations, as slice z of a slowly changing object.
Contour gyri(unsigned seed, double z) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> amp(40), phase(40), drift(40);
  for (int k = 0; k < 40; ++k) {
    amp[k] = 0.35 * u(rng) / (1 + 0.35 * k);
    phase[k] = 3 * u(rng);
    drift[k] = 0.8 * u(rng);
  }
  Contour c;
  c.z = z;
  const int n = 4096;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    double r = 1;
    for (int k = 2; k < 40; ++k) r += amp[k] * std::sin(k * t + phase[k] + drift[k] * z);
    c.points.push_back({100 * r * std::cos(t) * 1.2, 100 * r * std::sin(t)});
  }
  return c;
}

std::vector<std::pair<Contour, Contour>> shape_pairs(const std::string& head_dir) {
  std::vector<std::pair<Contour, Contour>> pairs;
  const auto source = open_slices({head_dir});
  const SliceInfo& info = source->info();
  std::vector<std::vector<float>> slices;
  for (int s = 0; s < source->count(); ++s) slices.push_back(read_slice_channel(*source, s, 0));
  for (double level : {1500.0, 2500.0})
    for (int s = 2; s + 4 < source->count() - 2; s += 6)  // 4 slices apart: shapes that differ
      pairs.push_back({largest_iso_contour(slices[s].data(), info.width, info.height, level, 0),
                       largest_iso_contour(slices[s + 4].data(), info.width, info.height, level, 4)});
  for (unsigned k = 0; k < 6; ++k) pairs.push_back({gyri(100 + k, 0), gyri(100 + k, 1)});
  for (auto& [p, q] : pairs) q.z = p.z + 0.04 * std::sqrt(std::fabs(signed_area(p.points)));  // slice gap ~ 4% of size
  return pairs;
}

double seconds_of(const std::function<void()>& f, int repeat) {
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: tiling_figures HEAD_PHANTOM_DIR OUT_DIR [MAX_N (default 65536)]\n");
    return 2;
  }
  const int max_n = argc == 4 ? std::atoi(argv[3]) : 65536;
  const std::string out = argv[2];
  const auto pairs = shape_pairs(argv[1]);
  std::fprintf(stderr, "%zu contour pairs\n", pairs.size());
  const int kFkuMax = 4096;  // FKU needs O(n^2) memory and time; beyond this it is hours and gigabytes

  // Figure 8: time against n (base 64, the paper's default).
  std::ofstream f8(out + "/fig8_time.csv");
  f8 << "method,n,pair,seconds,cost\n";
  for (int n = 16; n <= max_n; n *= 2) {
    std::vector<double> t_fku, t_fb, t_sw, ratio_fb, ratio_sw;
    for (size_t i = 0; i < pairs.size(); ++i) {
      const Contour p = by_arc_length(pairs[i].first, n), q = by_arc_length(pairs[i].second, n);
      const int repeat = n <= 1024 ? 3 : 1;
      MultiresOptions o;
      MultiresResult fb, sw;
      const double s_fb = seconds_of([&] { fb = filter_bank_tiling(p, q, o); }, repeat);
      const double s_sw = seconds_of([&] { sw = single_wavelet_tiling(p, q, o); }, repeat);
      f8 << "filterbank," << n << "," << i << "," << s_fb << "," << fb.band.cost << "\n";
      f8 << "wavelet," << n << "," << i << "," << s_sw << "," << sw.band.cost << "\n";
      t_fb.push_back(s_fb);
      t_sw.push_back(s_sw);
      if (n <= kFkuMax && (n <= 1024 || i % 3 == 0)) {
        Band best;
        const double s_fku = seconds_of([&] { best = optimal_tiling(fb.p, fb.q); }, n <= 256 ? 3 : 1);
        f8 << "fku," << n << "," << i << "," << s_fku << "," << best.cost << "\n";
        t_fku.push_back(s_fku);
        ratio_fb.push_back(best.cost / fb.band.cost);
        ratio_sw.push_back(optimal_tiling(sw.p, sw.q).cost / sw.band.cost);
      }
    }
    std::printf("n=%6d  median s: fku %-10.4g filterbank %-10.4g wavelet %-10.4g", n, median(t_fku), median(t_fb),
                median(t_sw));
    if (!t_fku.empty())
      std::printf("  speedup fb %.0fx sw %.0fx  cost ratio fb %.5f sw %.5f", median(t_fku) / median(t_fb),
                  median(t_fku) / median(t_sw), median(ratio_fb), median(ratio_sw));
    std::printf("\n");
    std::fflush(stdout);
  }

  // Figure 9: cost ratio (optimal / multiresolution) against the base size, n = 1024.
  std::ofstream f9(out + "/fig9_base.csv");
  f9 << "method,base,n,pair,cost_ratio\n";
  const int n9 = 1024;
  for (int base = 4; base <= 512; base *= 2) {
    std::vector<double> r_fb, r_sw;
    for (size_t i = 0; i < pairs.size(); ++i) {
      const Contour p = by_arc_length(pairs[i].first, n9), q = by_arc_length(pairs[i].second, n9);
      MultiresOptions o;
      o.base = base;
      const MultiresResult fb = filter_bank_tiling(p, q, o), sw = single_wavelet_tiling(p, q, o);
      const double best = optimal_tiling(fb.p, fb.q).cost;
      r_fb.push_back(best / fb.band.cost);
      r_sw.push_back(best / sw.band.cost);
      f9 << "filterbank," << base << "," << n9 << "," << i << "," << r_fb.back() << "\n";
      f9 << "wavelet," << base << "," << n9 << "," << i << "," << r_sw.back() << "\n";
    }
    std::printf("base=%4d n=%d  median cost ratio: filterbank %.5f wavelet %.5f\n", base, n9, median(r_fb), median(r_sw));
  }

  // Figure 10: edges examined per added vertex, base 8 as in the paper.
  std::ofstream f10(out + "/fig10_edges.csv");
  f10 << "method,n,pair,edges_per_vertex\n";
  for (int n = 16; n <= max_n; n *= 2) {
    std::vector<double> e_fb, e_sw;
    for (size_t i = 0; i < pairs.size(); ++i) {
      const Contour p = by_arc_length(pairs[i].first, n), q = by_arc_length(pairs[i].second, n);
      MultiresOptions o;
      o.base = 8;
      const MultiresResult fb = filter_bank_tiling(p, q, o), sw = single_wavelet_tiling(p, q, o);
      const double added = 2.0 * n - fb.base_p - fb.base_q;
      e_fb.push_back(fb.edges_examined / added);
      e_sw.push_back(sw.edges_examined / added);
      f10 << "filterbank," << n << "," << i << "," << e_fb.back() << "\n";
      f10 << "wavelet," << n << "," << i << "," << e_sw.back() << "\n";
    }
    std::printf("n=%6d  median edges examined per added vertex: filterbank %.2f wavelet %.2f\n", n, median(e_fb),
                median(e_sw));
  }
  return 0;
}
