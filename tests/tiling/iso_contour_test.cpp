// Marching squares: areas of known shapes, the largest component, saddles,
// borders, NaN.
#include "tiling/iso_contour.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace lw::tiling {
namespace {

std::vector<float> disc(int w, int h, double cx, double cy, double r) {
  std::vector<float> v(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) v[static_cast<size_t>(y) * w + x] = static_cast<float>(r - std::hypot(x - cx, y - cy));
  return v;
}

// A signed-distance disc contoured at 0 is the circle: area pi r^2 within a
// fraction of a percent, every point on the circle, for random sizes.
TEST(IsoContour, DiscIsACircle) {
  std::mt19937 rng(1);
  for (int t = 0; t < 20; ++t) {
    const int w = 20 + static_cast<int>(rng() % 100), h = 20 + static_cast<int>(rng() % 100);
    const double r = 3 + (std::min(w, h) / 2 - 5) * (rng() % 1000) / 1000.0;
    const double cx = w / 2.0 + (rng() % 100) / 100.0, cy = h / 2.0 - (rng() % 100) / 100.0;
    const std::vector<float> v = disc(w, h, cx, cy, r);
    const Contour c = largest_iso_contour(v.data(), w, h, 0.0, 7);
    EXPECT_EQ(c.z, 7);
    EXPECT_GT(signed_area(c.points), 0);  // counter-clockwise
    EXPECT_NEAR(signed_area(c.points), M_PI * r * r, 0.01 * M_PI * r * r + 1) << w << "x" << h << " r " << r;
    for (const Point2& p : c.points) EXPECT_NEAR(std::hypot(p.x - cx, p.y - cy), r, 0.05);
  }
}

// Two blobs: both found, the larger one returned; a hole is its own
// (inner) component and does not replace the outline.
TEST(IsoContour, LargestComponentAndHoles) {
  const int w = 60, h = 40;
  std::vector<float> v(w * h, 0.0f);
  for (int y = 5; y < 35; ++y)
    for (int x = 5; x < 30; ++x) v[y * w + x] = 1;  // 25 x 30 block...
  for (int y = 15; y < 20; ++y)
    for (int x = 12; x < 18; ++x) v[y * w + x] = 0;  // ...with a hole
  for (int y = 10; y < 15; ++y)
    for (int x = 40; x < 50; ++x) v[y * w + x] = 1;  // a smaller block
  EXPECT_EQ(iso_contours(v.data(), w, h, 0.5).size(), 3u);
  const Contour c = largest_iso_contour(v.data(), w, h, 0.5);
  // Crossings sit half-way between samples: the block's outline is 25 x 30 less the corner cuts.
  EXPECT_NEAR(signed_area(c.points), 25.0 * 30.0 - 4 * 0.125, 1e-9);
  for (const Point2& p : c.points) EXPECT_LT(p.x, 35);
}

// A region touching the border closes along the border samples; NaN is outside.
TEST(IsoContour, BordersAndNaN) {
  const int w = 10, h = 10;
  std::vector<float> v(w * h, 1.0f);
  v[0] = NAN;
  const Contour c = largest_iso_contour(v.data(), w, h, 0.5);
  EXPECT_NEAR(signed_area(c.points), 81 - 0.5, 1e-9);  // the 9 x 9 sample square less the NaN corner's triangle
  std::vector<float> none(w * h, 0.0f);
  EXPECT_THROW(largest_iso_contour(none.data(), w, h, 0.5), std::invalid_argument);
}

// Saddles: diagonal samples above the level join when the cell's mean is
// above it, and stay apart otherwise.
TEST(IsoContour, SaddlesFollowTheCellMean) {
  const int w = 2, h = 2;
  const float apart[4] = {1, 0, 0, 1}, joined[4] = {1, 0.4f, 0.4f, 1};
  EXPECT_EQ(iso_contours(apart, w, h, 0.6).size(), 2u);   // mean 0.5 < 0.6: two regions
  EXPECT_EQ(iso_contours(joined, w, h, 0.6).size(), 1u);  // mean 0.7 >= 0.6: one
}

// The tracer fed a row at a time from one reused buffer (as `lenswave
// contours` feeds it bands) gives the contours of the whole field: every
// contour closes (each crossing is used once) and the same ones come out,
// in the same order, over random fields, sizes and levels, 1-row and
// 1-column fields included.
TEST(IsoContour, RowByRowTracerGivesTheWholeFieldsContours) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 40), h = 1 + static_cast<int>(rng() % 40);
    std::vector<float> v(static_cast<size_t>(w) * h);
    const double fx = 0.1 + 0.05 * (rng() % 7), fy = 0.1 + 0.05 * (rng() % 7);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) v[static_cast<size_t>(y) * w + x] = static_cast<float>(std::sin(x * fx) * std::cos(y * fy) + (rng() % 5) * 0.1);
    const double level = (rng() % 11) * 0.1 - 0.3;
    const std::vector<Contour> whole = iso_contours(v.data(), w, h, level);
    IsoContourTracer tracer(w, h, level);
    std::vector<float> row(w);
    for (int y = 0; y < h; ++y) {
      std::copy_n(v.data() + static_cast<size_t>(y) * w, w, row.begin());
      tracer.add_row(row.data());
      std::fill(row.begin(), row.end(), NAN);  // the tracer keeps its own copy
    }
    const std::vector<Contour> rows = tracer.finish();
    ASSERT_EQ(rows.size(), whole.size()) << "trial " << trial;
    for (size_t i = 0; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].points.size(), whole[i].points.size()) << "trial " << trial;
      for (size_t k = 0; k < rows[i].points.size(); ++k) {
        EXPECT_EQ(rows[i].points[k].x, whole[i].points[k].x);
        EXPECT_EQ(rows[i].points[k].y, whole[i].points[k].y);
      }
    }
  }
  // kLargest: the loop largest_contour picks from all of them.
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 50), h = 1 + static_cast<int>(rng() % 50);
    std::vector<float> v(static_cast<size_t>(w) * h);
    const double fx = 0.1 + 0.07 * (rng() % 9), fy = 0.1 + 0.07 * (rng() % 9);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        v[static_cast<size_t>(y) * w + x] =
            static_cast<float>(std::sin(x * fx) * std::cos(y * fy) + (rng() % 5) * 0.15 + (trial % 3 == 0 ? (rng() % 2) * 0.5f : 0));
    const double level = (rng() % 11) * 0.1 - 0.3;
    IsoContourTracer tracer(w, h, level, IsoContourTracer::Keep::kLargest);
    for (int y = 0; y < h; ++y) tracer.add_row(v.data() + static_cast<size_t>(y) * w);
    std::vector<Contour> one = tracer.finish();
    bool any = true;
    Contour want;
    try {
      want = largest_iso_contour(v.data(), w, h, level);
    } catch (const std::invalid_argument&) {
      any = false;
    }
    ASSERT_EQ(one.size(), any ? 1u : 0u) << "trial " << trial;
    if (!any) continue;
    const Contour got = largest_contour(one);
    ASSERT_EQ(got.points.size(), want.points.size()) << "trial " << trial;
    for (size_t k = 0; k < got.points.size(); ++k) {
      ASSERT_EQ(got.points[k].x, want.points[k].x) << "trial " << trial << " point " << k;
      ASSERT_EQ(got.points[k].y, want.points[k].y) << "trial " << trial << " point " << k;
    }
  }
  IsoContourTracer t(3, 2, 0.5);
  const float r[3] = {1, 1, 1};
  EXPECT_THROW(t.finish(), std::logic_error);  // rows missing
  t.add_row(r);
  t.add_row(r);
  EXPECT_THROW(t.add_row(r), std::logic_error);  // past the height
  EXPECT_EQ(t.finish().size(), 1u);
}

}  // namespace
}  // namespace lw::tiling
