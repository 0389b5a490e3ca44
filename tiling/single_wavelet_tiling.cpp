// The single-wavelet method of Meyers section 3.2.2 (declared in
// multires_tiling.h).
//
// A contour is kept as the set of knots present on its finest parameter grid
// (t = 0 .. N-1, N = 2^k after resampling), linked in order; between knots
// it is linear. A wavelet of level l (l = 1 finest) at index j is, after the
// synthesis filters p (linear interpolation) carry it to the finest grid, the
// piecewise-linear function with the values q_k d at t = (2j + k) 2^(l-1) and
// zero at the two knots just outside q's support. Adding it is therefore:
// insert its knots the contour lacks (values interpolated on the contour),
// interpolate the wavelet at the contour's knots it lacks, and add. Adding
// every wavelet gives the filter-bank reconstruction exactly.
//
// The band is a circular linked list of triangles, each naming the span it
// starts from and the contour it advances on; a vertex inserted into an
// edge splits that edge's triangle in two, so nothing is renumbered.
#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <vector>

#include "tiling/contour_pyramid.h"
#include "tiling/multires_tiling.h"

namespace lw::tiling {
namespace {

struct BandNode {
  int p = 0, q = 0;  // the span before this triangle (knot positions)
  bool advance_p = false;
  int prev = -1, next = -1;
};

// One contour's knots on its finest grid.
struct KnotContour {
  int n = 0;  // finest grid size
  double z = 0;
  std::vector<uint64_t> bits;  // present knots
  std::vector<int> next, prev;
  std::vector<double> x, y;
  std::vector<int> edge_node;  // the band triangle that advances along the edge starting at this knot

  bool present(int t) const { return (bits[t >> 6] >> (t & 63)) & 1; }
  int gap(int a, int b) const { return b > a ? b - a : b - a + n; }  // parameter distance a -> b, forward

  // The present knot before t (t itself excluded), going backwards around the contour.
  int before(int t) const {
    int w = t >> 6;
    uint64_t m = bits[w] & ((uint64_t{1} << (t & 63)) - 1);
    for (int steps = 0; steps <= static_cast<int>(bits.size()); ++steps) {
      if (m) return w * 64 + 63 - __builtin_clzll(m);
      w = w == 0 ? static_cast<int>(bits.size()) - 1 : w - 1;
      m = bits[w];
    }
    throw std::logic_error("single-wavelet tiling: empty contour");
  }
};

class SingleWaveletTiler {
 public:
  SingleWaveletTiler(const ContourPyramid& pp, const ContourPyramid& pq, const Band& base, TileCost cost) : cost_(cost) {
    init(pp, &side_[0]);
    init(pq, &side_[1]);
    // The base band, in the finest grids' positions: base knot i sits at i 2^levels.
    const int sp = 1 << pp.dx.size(), sq = 1 << pq.dx.size();
    const int size = static_cast<int>(base.triangles.size());
    nodes_.resize(size);
    for (int i = 0; i < size; ++i) {
      const BandTriangle& t = base.triangles[i];
      nodes_[i] = {t.p * sp, t.q * sq, t.advance_p, (i + size - 1) % size, (i + 1) % size};
      (t.advance_p ? side_[0] : side_[1]).edge_node[nodes_[i].advance_p ? nodes_[i].p : nodes_[i].q] = i;
    }
    queued_.assign(size, 0);
  }

  // Adds one wavelet to side s: `values` at knots k0 .. k0+size-1 of the grid
  // with spacing `step` (the outer two are zero), then optimizes locally.
  long long add_wavelet(int s, int k0, const std::vector<double>& vx, const std::vector<double>& vy, int step) {
    KnotContour& c = side_[s];
    const int grid = c.n / step, count = static_cast<int>(vx.size());
    touched_.clear();
    if (count - 1 >= grid) {
      // The wavelet wraps onto itself (a tiny contour): fold it onto the whole circle.
      std::vector<double> fx(grid, 0.0), fy(grid, 0.0);
      for (int i = 0; i < count; ++i) {
        const int g = (((k0 + i) % grid) + grid) % grid;
        fx[g] += vx[i];
        fy[g] += vy[i];
      }
      for (int g = 0; g < grid; ++g) insert(s, g * step);
      int u = 0;
      do {
        const int g = u / step, g1 = (g + 1) % grid;
        const double f = static_cast<double>(u - g * step) / step;
        c.x[u] += fx[g] + (fx[g1] - fx[g]) * f;
        c.y[u] += fy[g] + (fy[g1] - fy[g]) * f;
        touched_.push_back(u);
        u = c.next[u];
      } while (u != 0);
    } else {
      const int t0 = ((k0 % grid + grid) % grid) * step;
      for (int i = 0; i < count; ++i) insert(s, (t0 + i * step) % c.n);
      const int span = (count - 1) * step;
      for (int u = t0, o = 0;; u = c.next[u], o = c.gap(t0, u)) {
        const int g = std::min(o / step, count - 2);
        const double f = static_cast<double>(o - g * step) / step;
        c.x[u] += vx[g] + (vx[g + 1] - vx[g]) * f;
        c.y[u] += vy[g] + (vy[g + 1] - vy[g]) * f;
        touched_.push_back(u);
        if (o == span) break;
      }
    }
    for (int u : touched_) suspect_spans_at(s, u);
    return optimize();
  }

  // The present knots of side s in order from t = 0 as a contour, and each knot's rank.
  Contour contour(int s, std::vector<int>* rank) const {
    const KnotContour& c = side_[s];
    Contour out;
    out.z = c.z;
    rank->assign(c.n, -1);
    int u = 0;
    do {
      (*rank)[u] = static_cast<int>(out.points.size());
      out.points.push_back({c.x[u], c.y[u]});
      u = c.next[u];
    } while (u != 0);
    return out;
  }

  Band band(const std::vector<int>& rank_p, const std::vector<int>& rank_q) const {
    Band b;
    const int start = side_[0].edge_node[0];
    int i = start;
    do {
      const BandNode& nd = nodes_[i];
      b.triangles.push_back({rank_p[nd.p], rank_q[nd.q], nd.advance_p});
      b.cost += triangle(nd);
      i = nd.next;
    } while (i != start);
    return b;
  }

 private:
  static void init(const ContourPyramid& py, KnotContour* c) {
    const int n = static_cast<int>(py.x.size()) << py.dx.size();  // the finest grid
    c->n = n;
    c->z = py.z;
    c->bits.assign((n + 63) / 64, 0);
    c->next.assign(n, -1);
    c->prev.assign(n, -1);
    c->x.assign(n, 0.0);
    c->y.assign(n, 0.0);
    c->edge_node.assign(n, -1);
    const int m = static_cast<int>(py.x.size()), step = n / m;
    for (int i = 0; i < m; ++i) {
      const int t = i * step;
      c->bits[t >> 6] |= uint64_t{1} << (t & 63);
      c->next[t] = ((i + 1) % m) * step;
      c->prev[t] = ((i + m - 1) % m) * step;
      c->x[t] = py.x[i];
      c->y[t] = py.y[i];
    }
  }

  // Knot merging: a missing knot takes the contour's interpolated value and
  // splits the band triangle of the edge it lands on.
  void insert(int s, int t) {
    KnotContour& c = side_[s];
    if (c.present(t)) return;
    const int a = c.before(t), b = c.next[a];
    const double f = static_cast<double>(c.gap(a, t)) / c.gap(a, b);
    c.x[t] = c.x[a] + (c.x[b] - c.x[a]) * f;
    c.y[t] = c.y[a] + (c.y[b] - c.y[a]) * f;
    c.bits[t >> 6] |= uint64_t{1} << (t & 63);
    c.next[a] = t;
    c.prev[t] = a;
    c.next[t] = b;
    c.prev[b] = t;
    const int e = c.edge_node[a];
    BandNode nd;
    nd.advance_p = s == 0;
    nd.p = s == 0 ? t : nodes_[e].p;
    nd.q = s == 0 ? nodes_[e].q : t;
    nd.prev = e;
    nd.next = nodes_[e].next;
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(nd);
    nodes_[nd.next].prev = id;
    nodes_[e].next = id;
    c.edge_node[t] = id;
    queued_.resize(nodes_.size(), 0);
  }

  // Every span with an end at knot u of side s: the spans before the
  // triangles that start at u, back to the triangle that arrives at u.
  void suspect_spans_at(int s, int u) {
    int i = side_[s].edge_node[u];
    for (size_t guard = 0; guard < nodes_.size(); ++guard) {
      push(i);
      const int pr = nodes_[i].prev;
      if (nodes_[pr].advance_p == (s == 0)) break;  // that triangle arrives at u along the contour
      i = pr;
    }
  }

  void push(int i) {
    if (queued_[i]) return;
    queued_[i] = 1;
    suspects_.push_back(i);
  }

  Point3 vertex(int s, int t) const { return {side_[s].x[t], side_[s].y[t], side_[s].z}; }

  double triangle(const BandNode& nd) const {
    const Point3 a = vertex(0, nd.p), b = vertex(1, nd.q);
    const Point3 c = nd.advance_p ? vertex(0, side_[0].next[nd.p]) : vertex(1, side_[1].next[nd.q]);
    return triangle_cost(a, b, c, nd.advance_p, cost_);
  }

  // Section 3.3: swap the span before node b while that lowers the cost.
  long long optimize() {
    long long examined = 0;
    while (!suspects_.empty()) {
      const int bi = suspects_.front();
      suspects_.pop_front();
      queued_[bi] = 0;
      ++examined;
      const int ai = nodes_[bi].prev;
      BandNode a = nodes_[ai], b = nodes_[bi];
      if (a.advance_p == b.advance_p) continue;
      BandNode na = a, nb = b;
      na.advance_p = b.advance_p;
      nb.p = na.advance_p ? side_[0].next[a.p] : a.p;
      nb.q = na.advance_p ? a.q : side_[1].next[a.q];
      nb.advance_p = a.advance_p;
      const double before = triangle(a) + triangle(b), after = triangle(na) + triangle(nb);
      if (after >= before - 1e-12 * (before + 1e-300)) continue;
      nodes_[ai] = na;
      nodes_[bi] = nb;
      for (int i : {ai, bi}) {
        const BandNode& nd = nodes_[i];
        if (nd.advance_p)
          side_[0].edge_node[nd.p] = i;
        else
          side_[1].edge_node[nd.q] = i;
      }
      push(ai);
      push(nodes_[bi].next);
    }
    return examined;
  }

  TileCost cost_;
  KnotContour side_[2];
  std::vector<BandNode> nodes_;
  std::vector<char> queued_;
  std::deque<int> suspects_;
  std::vector<int> touched_;
};

struct Wavelet {
  double magnitude;
  int level, index;  // level 1 = finest
};

std::vector<Wavelet> sorted_wavelets(const ContourPyramid& py) {
  std::vector<Wavelet> w;
  for (size_t l = 0; l < py.dx.size(); ++l)
    for (size_t j = 0; j < py.dx[l].size(); ++j)
      w.push_back({std::hypot(py.dx[l][j], py.dy[l][j]), static_cast<int>(l) + 1, static_cast<int>(j)});
  std::stable_sort(w.begin(), w.end(), [](const Wavelet& a, const Wavelet& b) { return a.magnitude > b.magnitude; });
  return w;
}

}  // namespace

MultiresResult single_wavelet_tiling(const Contour& p, const Contour& q, const MultiresOptions& o) {
  if (!(o.threshold >= 0 && o.threshold <= 1)) throw std::invalid_argument("the threshold factor must be in [0, 1]");
  const ContourFilters f = contour_filters(o.alpha_terms);
  const MultiresStart start = start_multires(p, q, f, o.base, o.cost);
  const ContourPyramid& pp = start.p;
  const ContourPyramid& pq = start.q;
  MultiresResult r;
  r.base_p = static_cast<int>(pp.x.size());
  r.base_q = static_cast<int>(pq.x.size());
  SingleWaveletTiler tiler(pp, pq, start.base, o.cost);

  const ContourPyramid* pyr[2] = {&pp, &pq};
  const std::vector<Wavelet> order[2] = {sorted_wavelets(pp), sorted_wavelets(pq)};
  // Each contour's own largest wavelet sets its cut-off, so the vertices a
  // contour keeps do not depend on its partner (a stack stays watertight).
  double smallest[2] = {0, 0};
  for (int s = 0; s < 2; ++s)
    if (!order[s].empty()) smallest[s] = o.threshold * order[s].front().magnitude;
  const int q0 = f.q.first - 1, count = static_cast<int>(f.q.values.size()) + 2;
  std::vector<double> vx(count), vy(count);
  size_t next[2] = {0, 0};
  for (int s = 0;; s ^= 1) {  // alternate contours; when one is done the other goes on
    const auto done = [&](int side) {
      return next[side] >= order[side].size() || order[side][next[side]].magnitude < smallest[side];
    };
    if (done(s)) {
      s ^= 1;
      if (done(s)) break;
    }
    const Wavelet& w = order[s][next[s]++];
    const double dx = pyr[s]->dx[w.level - 1][w.index], dy = pyr[s]->dy[w.level - 1][w.index];
    for (int i = 0; i < count; ++i) {
      const double qk = f.q.at(q0 + i);
      vx[i] = qk * dx;
      vy[i] = qk * dy;
    }
    r.edges_examined += tiler.add_wavelet(s, 2 * w.index + q0, vx, vy, 1 << (w.level - 1));
    ++r.wavelets_added;
  }
  std::vector<int> rank_p, rank_q;
  r.p = tiler.contour(0, &rank_p);
  r.q = tiler.contour(1, &rank_q);
  r.band = tiler.band(rank_p, rank_q);
  return r;
}

}  // namespace lw::tiling
