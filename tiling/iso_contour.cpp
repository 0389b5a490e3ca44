#include "tiling/iso_contour.h"

#include <cmath>
#include <cstdint>
#include <deque>
#include <algorithm>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace lw::tiling {
namespace {

// Cell boundary order TL -> TR -> BR -> BL -> TL; edge e joins corner e and
// corner e+1 (0 top, 1 right, 2 bottom, 3 left).
constexpr int kCornerDx[4] = {0, 1, 1, 0}, kCornerDy[4] = {0, 0, 1, 1};

}  // namespace

struct IsoContourTracer::Crossings {
  // kAll: start edge -> (end edge, start point)
  std::unordered_map<long long, std::pair<long long, Point2>> next;
  // kLargest: open chains of segments, each from the start edge of its
  // first to the end edge of its last; a chain's points are its segments'
  // start points in order.
  struct Chain {
    long long head = 0, tail = 0;
    std::deque<Point2> points;
  };
  std::vector<Chain> chains;
  std::vector<int> free_chains;
  std::unordered_map<long long, int> by_head, by_tail;
  Contour best;
  double best_area = 0;
  bool found = false;
};

IsoContourTracer::IsoContourTracer(int width, int height, double level, Keep keep)
    : width_(width), height_(height), keep_(keep), level_(level), crossings_(new Crossings) {}

void IsoContourTracer::segment(long long from, long long to, const Point2& start) {
  Crossings& x = *crossings_;
  if (keep_ == Keep::kAll) {
    x.next[from] = {to, start};
    return;
  }
  // A loop as it closes: the largest so far is kept, normalized.
  const auto closed = [&](int id) {
    Contour c;
    c.points.assign(x.chains[id].points.begin(), x.chains[id].points.end());
    std::deque<Point2>().swap(x.chains[id].points);
    x.free_chains.push_back(id);
    if (c.points.size() < 3) return;
    try {
      normalize_contour(&c);
    } catch (const std::invalid_argument&) {
      return;  // a degenerate sliver
    }
    const double a = signed_area(c.points);
    if (a > x.best_area) {
      x.best_area = a;
      x.best = std::move(c);
      x.found = true;
    }
  };
  const auto before = x.by_tail.find(from);  // a chain this segment continues
  const auto after = x.by_head.find(to);     // a chain that continues this segment
  if (before != x.by_tail.end()) {
    const int a = before->second;
    x.by_tail.erase(before);
    x.chains[a].points.push_back(start);
    if (after != x.by_head.end()) {
      const int b = after->second;
      x.by_head.erase(after);
      if (b == a) return closed(a);
      // a's points, then b's: the smaller one moves.
      auto& pa = x.chains[a].points;
      auto& pb = x.chains[b].points;
      if (pa.size() >= pb.size()) {
        pa.insert(pa.end(), pb.begin(), pb.end());
        x.chains[a].tail = x.chains[b].tail;
        x.by_tail[x.chains[a].tail] = a;
        std::deque<Point2>().swap(pb);
        x.free_chains.push_back(b);
      } else {
        pb.insert(pb.begin(), pa.begin(), pa.end());
        x.chains[b].head = x.chains[a].head;
        x.by_head[x.chains[b].head] = b;
        std::deque<Point2>().swap(pa);
        x.free_chains.push_back(a);
      }
      return;
    }
    x.chains[a].tail = to;
    x.by_tail[to] = a;
    return;
  }
  if (after != x.by_head.end()) {
    const int b = after->second;
    x.by_head.erase(after);
    x.chains[b].points.push_front(start);
    x.chains[b].head = from;
    x.by_head[from] = b;
    return;
  }
  int id;
  if (!x.free_chains.empty()) {
    id = x.free_chains.back();
    x.free_chains.pop_back();
  } else {
    id = static_cast<int>(x.chains.size());
    x.chains.emplace_back();
  }
  x.chains[id].head = from;
  x.chains[id].tail = to;
  x.chains[id].points.assign(1, start);
  x.by_head[from] = id;
  x.by_tail[to] = id;
}

IsoContourTracer::~IsoContourTracer() { delete crossings_; }

void IsoContourTracer::add_row(const float* row) {
  if (rows_ >= height_) throw std::logic_error("iso contour: more rows than the height");
  above_.swap(below_);
  below_.assign(row, row + width_);
  cell_row(rows_ - 1);
  ++rows_;
}

void IsoContourTracer::cell_row(int cy) {
  const int w = width_, h = height_;
  const double level = level_;
  // Padded grid: one sample of "outside" around the image.
  const float* above = cy >= 0 ? above_.data() : nullptr;
  const float* below = cy + 1 < h ? below_.data() : nullptr;
  const auto value = [&](int x, int y) -> double {
    const float* row = y == cy ? above : below;
    if (x < 0 || x >= w || !row) return -INFINITY;
    const float f = row[x];
    return std::isnan(f) ? -INFINITY : f;
  };
  const auto inside = [&](int x, int y) { return value(x, y) >= level; };
  // An edge crossing is named by the lower-left-most sample of its edge and
  // its direction (horizontal / vertical): id = 2 * (y' * W' + x') + dir.
  const long long gw = w + 2;
  const auto edge_id = [&](int cx, int e) -> long long {
    int x = cx + kCornerDx[e], y = cy + kCornerDy[e];
    const int x2 = cx + kCornerDx[(e + 1) % 4], y2 = cy + kCornerDy[(e + 1) % 4];
    x = std::min(x, x2);
    y = std::min(y, y2);
    return 2 * ((y + 1) * gw + (x + 1)) + (e % 2);  // top/bottom horizontal, right/left vertical
  };
  const auto edge_point = [&](int cx, int e) {
    const int x0 = cx + kCornerDx[e], y0 = cy + kCornerDy[e];
    const int x1 = cx + kCornerDx[(e + 1) % 4], y1 = cy + kCornerDy[(e + 1) % 4];
    const double a = value(x0, y0), b = value(x1, y1);
    double t;
    if (std::isinf(a)) t = 1;  // the crossing sits on the grid's border sample
    else if (std::isinf(b)) t = 0;
    else t = (level - a) / (b - a);
    t = std::min(1.0, std::max(0.0, t));
    return Point2{x0 + (x1 - x0) * t, y0 + (y1 - y0) * t};
  };
  // Segments run from a "leaving" edge (inside -> outside along the cell
  // boundary) to the "entering" edge of the next inside run, so the chains
  // of neighbouring cells join head to tail.
  for (int cx = -1; cx < w; ++cx) {
    bool in[4];
    int count = 0;
    for (int k = 0; k < 4; ++k) count += in[k] = inside(cx + kCornerDx[k], cy + kCornerDy[k]);
    if (count == 0 || count == 4) continue;
    int leaving[2], entering[2], nl = 0, ne = 0;
    for (int e = 0; e < 4; ++e) {
      if (in[e] && !in[(e + 1) % 4]) leaving[nl++] = e;
      if (!in[e] && in[(e + 1) % 4]) entering[ne++] = e;
    }
    const int runs = nl;
    int pair_with[2] = {0, 1};  // leaving[i] joins entering[pair_with[i]]
    if (runs == 2) {
      // Saddle: two inside runs. Kept apart (mean below the level) each
      // leaving edge joins its own run's entering edge, the nearest one
      // before it; joined through the centre it takes the other run's.
      double mean = 0;
      for (int k = 0; k < 4; ++k) mean += value(cx + kCornerDx[k], cy + kCornerDy[k]);
      const bool connected = mean / 4 >= level;
      for (int i = 0; i < 2; ++i) {
        const int own = ((leaving[i] - entering[0] + 4) % 4) < ((leaving[i] - entering[1] + 4) % 4) ? 0 : 1;
        pair_with[i] = connected ? 1 - own : own;
      }
    }
    for (int i = 0; i < runs; ++i) {
      const long long from = edge_id(cx, leaving[i]), to = edge_id(cx, entering[pair_with[i]]);
      segment(from, to, edge_point(cx, leaving[i]));
    }
  }
}

std::vector<Contour> IsoContourTracer::finish() {
  if (rows_ != height_) throw std::logic_error("iso contour: finished before the last row");
  if (width_ <= 0 || height_ <= 0) return {};
  above_.swap(below_);  // the last row, outside below it
  cell_row(height_ - 1);
  rows_ = height_ + 1;  // finished
  if (keep_ == Keep::kLargest) {
    // Every loop closes (outside counts as below the level).
    if (!crossings_->found) return {};
    return {std::move(crossings_->best)};
  }
  auto& next = crossings_->next;
  std::vector<Contour> out;
  while (!next.empty()) {
    Contour c;
    long long e = next.begin()->first;
    for (;;) {
      const auto it = next.find(e);
      if (it == next.end()) break;
      c.points.push_back(it->second.second);
      e = it->second.first;
      next.erase(it);
    }
    if (c.points.size() >= 3) out.push_back(std::move(c));
  }
  return out;
}

std::vector<Contour> iso_contours(const float* v, int w, int h, double level) {
  if (w <= 0 || h <= 0) return {};
  IsoContourTracer tracer(w, h, level);
  for (int y = 0; y < h; ++y) tracer.add_row(v + static_cast<size_t>(y) * w);
  return tracer.finish();
}

Contour largest_iso_contour(const float* v, int w, int h, double level, double z) {
  return largest_contour(iso_contours(v, w, h, level), z);
}

Contour largest_contour(std::vector<Contour> all, double z) {
  int best = -1;
  double best_area = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    // Repeated points (samples exactly at the level) dropped, counter-clockwise.
    try {
      normalize_contour(&all[i]);
    } catch (const std::invalid_argument&) {
      continue;  // a degenerate sliver
    }
    const double a = signed_area(all[i].points);
    if (a > best_area) {
      best_area = a;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) throw std::invalid_argument("no closed iso-contour at this level (all samples on one side)");
  Contour c = std::move(all[best]);
  c.z = z;
  return c;
}

}  // namespace lw::tiling
