#include "curves/multires_curve.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace lw::curves {
namespace {

std::vector<Point> refine(const LevelFilterBank& bank, const std::vector<Point>& c, const std::vector<Point>& d) {
  std::vector<double> fx, fy;
  bank.reconstruct(xs(c), xs(d), &fx);
  bank.reconstruct(ys(c), ys(d), &fy);
  return zip(fx, fy);
}

// Unit tangent and normal of the curve (control points c, level j) at u.
void frame(int degree, int j, const std::vector<Point>& c, double u, Point* t, Point* n) {
  const double h = 1e-4;
  const Point a = curve_point(degree, j, c, std::max(0.0, u - h)), b = curve_point(degree, j, c, std::min(1.0, u + h));
  double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  if (len > 0) {
    dx /= len;
    dy /= len;
  } else {
    dx = 1;
    dy = 0;
  }
  *t = {dx, dy};
  *n = {-dy, dx};
}

}  // namespace

std::vector<double> xs(const std::vector<Point>& p) {
  std::vector<double> v;
  for (const Point& q : p) v.push_back(q.x);
  return v;
}
std::vector<double> ys(const std::vector<Point>& p) {
  std::vector<double> v;
  for (const Point& q : p) v.push_back(q.y);
  return v;
}
std::vector<Point> zip(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<Point> p(x.size());
  for (size_t i = 0; i < x.size(); ++i) p[i] = {x[i], y[i]};
  return p;
}

MultiresCurve::MultiresCurve(int degree, int finest, const std::vector<Point>& control) : degree_(degree), finest_(finest) {
  if (static_cast<int>(control.size()) != function_count(degree, finest))
    throw std::invalid_argument("a degree-" + std::to_string(degree) + " curve at level " + std::to_string(finest) +
                                " has " + std::to_string(function_count(degree, finest)) + " control points, not " +
                                std::to_string(control.size()));
  for (int j = 1; j <= finest; ++j) banks_.emplace_back(degree, j);
  details_.resize(finest);
  analyse(finest, control);
}

void MultiresCurve::analyse(int level, std::vector<Point> c) {
  for (int j = level; j >= 1; --j) {
    std::vector<double> cx, cy, dx, dy;
    banks_[j - 1].decompose(xs(c), &cx, &dx);
    banks_[j - 1].decompose(ys(c), &cy, &dy);
    details_[j - 1] = zip(dx, dy);
    c = zip(cx, cy);
  }
  coarse_ = c;
}

std::vector<Point> MultiresCurve::at_level(int j) const {
  if (j < 0 || j > finest_) throw std::invalid_argument("level out of range");
  std::vector<Point> c = coarse_;
  for (int k = 1; k <= j; ++k) c = refine(banks_[k - 1], c, details_[k - 1]);
  return c;
}

std::vector<Point> MultiresCurve::smoothed(double level) const {
  if (!(level >= 0 && level <= finest_)) throw std::invalid_argument("the smoothing level must be in [0, finest]");
  const int j = std::min(static_cast<int>(std::floor(level)), finest_);
  const double t = level - j;
  std::vector<Point> c = at_level(j);
  for (int k = j + 1; k <= finest_; ++k) {
    std::vector<Point> d = details_[k - 1];
    const double keep = k == j + 1 ? t : 0.0;  // c^(j+t) = P c^j + t Q d^j
    for (Point& p : d) p = {p.x * keep, p.y * keep};
    c = refine(banks_[k - 1], c, d);
  }
  return c;
}

void MultiresCurve::move_control_point(int level, int k, Point delta) {
  if (level < 0 || level > finest_) throw std::invalid_argument("level out of range");
  std::vector<Point> c = at_level(level);
  if (k < 0 || k >= static_cast<int>(c.size()))
    throw std::invalid_argument("level " + std::to_string(level) + " has control points 0-" + std::to_string(c.size() - 1));
  c[k].x += delta.x;
  c[k].y += delta.y;
  analyse(level, c);  // the coarse part and the details below the edited level change; finer details stay
}

void MultiresCurve::replace_character(const MultiresCurve& other, int from_level) {
  if (other.degree_ != degree_ || other.finest_ != finest_)
    throw std::invalid_argument("the character curve must have the same degree and number of levels");
  if (from_level < 0 || from_level > finest_) throw std::invalid_argument("level out of range");
  const std::vector<Point> mine = at_level(from_level), theirs = other.at_level(from_level);
  for (int j = from_level; j < finest_; ++j) {
    const int n = static_cast<int>(details_[j].size());
    for (int k = 0; k < n; ++k) {
      const double u = (k + 0.5) / n;  // where wavelet k of level j sits
      Point t0, n0, t1, n1;
      frame(degree_, from_level, theirs, u, &t0, &n0);
      frame(degree_, from_level, mine, u, &t1, &n1);
      const Point d = other.details_[j][k];
      const double a = d.x * t0.x + d.y * t0.y, b = d.x * n0.x + d.y * n0.y;
      details_[j][k] = {a * t1.x + b * n1.x, a * t1.y + b * n1.y};
    }
  }
}

Point curve_point(int degree, int j, const std::vector<Point>& c, double u) {
  double b[4];
  const int first = basis_span(degree, j, u, b);
  Point p;
  for (int k = 0; k <= degree; ++k) {
    p.x += b[k] * c[first + k].x;
    p.y += b[k] * c[first + k].y;
  }
  return p;
}

std::vector<double> chord_parameters(const std::vector<Point>& s) {
  std::vector<double> u(s.size(), 0.0);
  for (size_t i = 1; i < s.size(); ++i) u[i] = u[i - 1] + std::hypot(s[i].x - s[i - 1].x, s[i].y - s[i - 1].y);
  const double total = u.back();
  for (size_t i = 0; i < s.size(); ++i) u[i] = total > 0 ? u[i] / total : static_cast<double>(i) / (s.size() - 1);
  return u;
}

std::vector<Point> least_squares_fit(int degree, int j, const std::vector<Point>& s) {
  if (s.size() < 2) throw std::invalid_argument("fitting needs at least 2 points");
  const int m = function_count(degree, j);
  const std::vector<double> u = chord_parameters(s);
  // Normal equations of the interior control points (the ends interpolate
  // the first and last sample), banded with half-width d; a small ridge
  // keeps intervals without samples determined.
  const int bw = degree, w = 2 * bw + 1, n = m - 2;
  std::vector<Point> c(m);
  c[0] = s.front();
  c[m - 1] = s.back();
  if (n <= 0) return c;
  std::vector<double> a(static_cast<size_t>(n) * w, 0.0), rx(n, 0.0), ry(n, 0.0);
  const auto at = [&](int i, int k) -> double& { return a[static_cast<size_t>(i) * w + (k - i + bw)]; };
  for (size_t i = 0; i < s.size(); ++i) {
    double local[4];
    const int first = basis_span(degree, j, u[i], local);
    const auto b = [&](int p) { return p >= first && p <= first + degree ? local[p - first] : 0.0; };
    double px = s[i].x - b(0) * c[0].x - b(m - 1) * c[m - 1].x, py = s[i].y - b(0) * c[0].y - b(m - 1) * c[m - 1].y;
    for (int p = std::max(1, first); p <= std::min(m - 2, first + degree); ++p) {
      rx[p - 1] += b(p) * px;
      ry[p - 1] += b(p) * py;
      for (int q = std::max(1, p - bw); q <= std::min(m - 2, p + bw); ++q) at(p - 1, q - 1) += b(p) * b(q);
    }
  }
  double diag = 0;
  for (int i = 0; i < n; ++i) diag = std::max(diag, at(i, i));
  for (int i = 0; i < n; ++i) at(i, i) += 1e-10 * diag;
  // Symmetric positive definite: elimination without pivoting stays in the band.
  for (int k = 0; k < n; ++k)
    for (int i = k + 1; i <= std::min(n - 1, k + bw); ++i) {
      const double f = at(i, k) / at(k, k);
      for (int q = k; q <= std::min(n - 1, k + bw); ++q) at(i, q) -= f * at(k, q);
      rx[i] -= f * rx[k];
      ry[i] -= f * ry[k];
    }
  for (int k = n - 1; k >= 0; --k) {
    double sx = rx[k], sy = ry[k];
    for (int q = k + 1; q <= std::min(n - 1, k + bw); ++q) {
      sx -= at(k, q) * c[q + 1].x;
      sy -= at(k, q) * c[q + 1].y;
    }
    c[k + 1] = {sx / at(k, k), sy / at(k, k)};
  }
  return c;
}

namespace {
double max_error(const MultiresCurve& curve, const std::vector<Point>& s, const std::vector<double>& u) {
  const std::vector<Point> c = curve.control();
  double worst = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const Point p = curve_point(curve.degree(), curve.finest(), c, u[i]);
    worst = std::max(worst, std::hypot(p.x - s[i].x, p.y - s[i].y));
  }
  return worst;
}
}  // namespace

CurveFit fit_curve(int degree, const std::vector<Point>& samples, double tolerance, int max_level) {
  if (samples.size() < 2) throw std::invalid_argument("fitting needs at least 2 points");
  if (!(tolerance > 0)) throw std::invalid_argument("the tolerance must be positive");
  const std::vector<double> u = chord_parameters(samples);
  // The finest level: the first whose least-squares fit meets the tolerance
  // (with at least two samples per control point, so the fit is determined).
  std::optional<MultiresCurve> fitted;
  for (int j = 0; !fitted || max_error(*fitted, samples, u) > tolerance; ++j) {
    if (j > max_level || function_count(degree, j) * 2 > static_cast<int>(samples.size()) + 2 * degree + 4)
      throw std::invalid_argument(
          "cannot meet the tolerance: even the finest fit the samples allow misses it; give a larger tolerance or "
          "denser points");
    fitted.emplace(degree, j, least_squares_fit(degree, j, samples));
  }
  const MultiresCurve& full = *fitted;
  const int j = full.finest();
  // Details by decreasing magnitude (unit-norm wavelets: magnitudes compare).
  struct Ref {
    double magnitude;
    int level, index;
  };
  std::vector<Ref> refs;
  for (int l = 0; l < j; ++l)
    for (int k = 0; k < static_cast<int>(full.details(l).size()); ++k)
      refs.push_back({std::hypot(full.details(l)[k].x, full.details(l)[k].y), l, k});
  std::sort(refs.begin(), refs.end(), [](const Ref& a, const Ref& b) { return a.magnitude > b.magnitude; });
  const auto with = [&](size_t keep) {
    MultiresCurve c = full;
    for (size_t i = keep; i < refs.size(); ++i) c.details(refs[i].level)[refs[i].index] = {0, 0};
    return c;
  };
  size_t lo = 0, hi = refs.size();  // hi always meets the tolerance
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (max_error(with(mid), samples, u) <= tolerance) hi = mid;
    else lo = mid + 1;
  }
  CurveFit r{with(hi), 0, 0, 0};
  r.kept = 2 * (function_count(degree, 0) + static_cast<long long>(hi));  // x and y of each kept coefficient
  r.total = 2LL * function_count(degree, j);
  r.max_error = max_error(r.curve, samples, u);
  return r;
}

}  // namespace lw::curves
