#include "curves/closed_curve.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace lw::curves {
namespace {

constexpr int kBaseLevelVertices = 4;

std::vector<Point> refine(const tiling::ContourFilters& f, const std::vector<Point>& c, const std::vector<Point>& d) {
  std::vector<double> fx, fy;
  tiling::contour_synthesize(f, xs(c), xs(d), &fx);
  tiling::contour_synthesize(f, ys(c), ys(d), &fy);
  return zip(fx, fy);
}

// Samples and vertices share their parameters: the error of vertex i is its
// distance to sample i.
double parametric_error(const std::vector<Point>& a, const std::vector<Point>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::hypot(a[i].x - b[i].x, a[i].y - b[i].y));
  return worst;
}

// Largest distance from the outline's vertices to the closed polygon `p`
// (O(n m): run once per candidate level and once for the report).
double outline_error(const std::vector<Point>& outline, const std::vector<Point>& p) {
  double worst = 0;
  for (const Point& q : outline) {
    double best = 1e300;
    for (size_t i = 0; i < p.size(); ++i) {
      const Point &a = p[i], &b = p[(i + 1) % p.size()];
      const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
      const double t = len2 > 0 ? std::clamp(((q.x - a.x) * ex + (q.y - a.y) * ey) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(a.x + t * ex - q.x, a.y + t * ey - q.y));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

std::vector<Point> closed_arc_length_samples(const std::vector<Point>& outline, int n) {
  const int m = static_cast<int>(outline.size());
  std::vector<double> acc(m + 1, 0.0);
  for (int i = 0; i < m; ++i) {
    const Point &a = outline[i], &b = outline[(i + 1) % m];
    acc[i + 1] = acc[i] + std::hypot(b.x - a.x, b.y - a.y);
  }
  if (m < 3 || !(acc[m] > 0)) throw std::invalid_argument("a closed curve needs at least 3 distinct points");
  std::vector<Point> out;
  int e = 0;
  for (int k = 0; k < n; ++k) {
    const double s = acc[m] * k / n;
    while (acc[e + 1] < s) ++e;
    const double t = (s - acc[e]) / std::max(1e-300, acc[e + 1] - acc[e]);
    const Point &a = outline[e], &b = outline[(e + 1) % m];
    out.push_back({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t});
  }
  return out;
}

ClosedMultiresCurve::ClosedMultiresCurve(const std::vector<Point>& outline, int finest)
    : finest_(finest), filters_(tiling::contour_filters(4)) {
  if (finest < 0 || finest > 20) throw std::invalid_argument("closed curve: level out of range");
  details_.resize(finest);
  analyse(finest, closed_arc_length_samples(outline, kBaseLevelVertices << finest));
}

void ClosedMultiresCurve::analyse(int level, std::vector<Point> c) {
  for (int j = level; j >= 1; --j) {
    std::vector<double> cx, cy, dx, dy;
    tiling::contour_analyze(filters_, xs(c), &cx, &dx);
    tiling::contour_analyze(filters_, ys(c), &cy, &dy);
    details_[j - 1] = zip(dx, dy);
    c = zip(cx, cy);
  }
  coarse_ = c;
}

std::vector<Point> ClosedMultiresCurve::at_level(int j) const {
  if (j < 0 || j > finest_) throw std::invalid_argument("level out of range");
  std::vector<Point> c = coarse_;
  for (int k = 0; k < j; ++k) c = refine(filters_, c, details_[k]);
  return c;
}

std::vector<Point> ClosedMultiresCurve::smoothed(double level) const {
  if (!(level >= 0 && level <= finest_)) throw std::invalid_argument("the smoothing level must be in [0, finest]");
  const int j = std::min(static_cast<int>(std::floor(level)), finest_);
  const double t = level - j;
  std::vector<Point> c = at_level(j);
  for (int k = j; k < finest_; ++k) {
    std::vector<Point> d = details_[k];
    const double keep = k == j ? t : 0.0;
    for (Point& p : d) p = {p.x * keep, p.y * keep};
    c = refine(filters_, c, d);
  }
  return c;
}

void ClosedMultiresCurve::move_vertex(int level, int k, Point delta) {
  std::vector<Point> c = at_level(level);
  if (k < 0 || k >= static_cast<int>(c.size()))
    throw std::invalid_argument("level " + std::to_string(level) + " has vertices 0-" + std::to_string(c.size() - 1));
  c[k].x += delta.x;
  c[k].y += delta.y;
  analyse(level, c);
}

ClosedCurveFit fit_closed_curve(const std::vector<Point>& outline, double tolerance) {
  if (!(tolerance > 0)) throw std::invalid_argument("the tolerance must be positive");
  // The finest level: the first whose arc-length samples follow the outline within tolerance / 2.
  std::optional<ClosedMultiresCurve> full;
  std::vector<Point> samples;
  for (int j = 0; !full; ++j) {
    if (j > 14) throw std::invalid_argument("cannot meet the tolerance even with 2^16 vertices; give a larger tolerance");
    samples = closed_arc_length_samples(outline, kBaseLevelVertices << j);
    if (outline_error(outline, samples) <= tolerance / 2) full.emplace(outline, j);
  }
  struct Ref {
    double magnitude;
    int level, index;
  };
  std::vector<Ref> refs;
  for (int l = 0; l < full->finest(); ++l)
    for (int k = 0; k < static_cast<int>(full->details(l).size()); ++k)
      refs.push_back({std::hypot(full->details(l)[k].x, full->details(l)[k].y), l, k});
  std::sort(refs.begin(), refs.end(), [](const Ref& a, const Ref& b) { return a.magnitude > b.magnitude; });
  const auto with = [&](size_t keep) {
    ClosedMultiresCurve c = *full;
    for (size_t i = keep; i < refs.size(); ++i) c.details(refs[i].level)[refs[i].index] = {0, 0};
    return c;
  };
  const double budget = tolerance / 2;  // the other half went to sampling the outline
  size_t lo = 0, hi = refs.size();
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (parametric_error(with(mid).vertices(), samples) <= budget) hi = mid;
    else lo = mid + 1;
  }
  ClosedCurveFit r{with(hi), 0, 0, 0};
  r.kept = 2 * (kBaseLevelVertices + static_cast<long long>(hi));
  r.total = 2LL * static_cast<long long>(samples.size());
  r.max_error = outline_error(outline, r.curve.vertices());
  return r;
}

}  // namespace lw::curves
