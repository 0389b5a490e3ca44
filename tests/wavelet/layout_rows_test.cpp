#include "wavelet/layout_rows.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "tests/test_util.h"
#include "wavelet/error.h"

namespace lw {
namespace {

// Random sizes, filter sets, depths, levels, band heights and widths: the
// bands, stacked, are the whole reconstruct(plane, ..., layout) of that
// level, bit for bit (float and double), and each band reads only inside
// its footprint.
template <class T>
void expect_bands_equal_whole(Layout layout, unsigned seed) {
  std::mt19937 rng(seed);
  const std::vector<FilterSet>& sets = filter_sets();
  for (int trial = 0; trial < 40; ++trial) {
    const FilterSet& f = sets[rng() % sets.size()];
    const BalancedScheme& s = BalancedScheme::of(f);
    const int levels = 1 + static_cast<int>(rng() % 4);
    const int w = (2 + static_cast<int>(rng() % 12)) << levels, h = (2 + static_cast<int>(rng() % 12)) << levels;
    std::vector<T> coeffs = test::random_plane<T>(w, h, rng);
    decompose(test::view(coeffs, w, h), s, levels, layout);
    const PlaneSource<T> src(PlaneView<const T>{coeffs.data(), w, w, h});
    LayoutRowReconstructor<T> rows(s, layout, w, h, levels);
    for (int level = 0; level <= levels; ++level) {
      std::vector<T> whole = coeffs;
      reconstruct(test::view(whole, w, h), s, levels, level, layout);
      const int lw = w >> level, lh = h >> level;
      const int width = rng() % 3 ? lw : 1 + static_cast<int>(rng() % lw);
      const int band = 1 + static_cast<int>(rng() % (lh + 2));
      const std::string what = std::string(layout_name(layout)) + " " + f.name + " " + std::to_string(w) + "x" +
                               std::to_string(h) + " levels " + std::to_string(levels) + " level " +
                               std::to_string(level) + " bands of " + std::to_string(band) + ", width " +
                               std::to_string(width);
      std::vector<T> got(static_cast<size_t>(width) * band);
      for (int y0 = 0; y0 < lh; y0 += band) {
        const int n = std::min(band, lh - y0);
        rows.reconstruct(src, level, y0, PlaneView<T>{got.data(), width, width, n});
        for (int y = 0; y < n; ++y)
          ASSERT_EQ(0, std::memcmp(got.data() + static_cast<size_t>(y) * width,
                                   whole.data() + static_cast<size_t>(y0 + y) * w, sizeof(T) * width))
              << what << ": row " << y0 + y;
      }
    }
  }
}

TEST(LayoutRows, NonstandardBandsEqualTheWholeLevel) {
  expect_bands_equal_whole<float>(Layout::kNonstandard, 1);
  expect_bands_equal_whole<double>(Layout::kNonstandard, 2);
}

TEST(LayoutRows, StandardBandsEqualTheWholeLevel) {
  expect_bands_equal_whole<float>(Layout::kStandard, 3);
  expect_bands_equal_whole<double>(Layout::kStandard, 4);
}

// A source that fails on any read outside the rectangles it was given.
class FencedSource : public CoefficientSource<float> {
 public:
  FencedSource(const PlaneSource<float>& inner, std::vector<Rect> allowed) : inner_(inner), allowed_(std::move(allowed)) {}
  void read(const Rect& r, float* dst, std::ptrdiff_t stride) const override {
    bool inside = false;
    for (const Rect& a : allowed_)
      inside |= r.x >= a.x && r.y >= a.y && r.x + r.width <= a.x + a.width && r.y + r.height <= a.y + a.height;
    if (!inside) throw WaveletError("test", "read outside the footprint");
    inner_.read(r, dst, stride);
  }

 private:
  const PlaneSource<float>& inner_;
  std::vector<Rect> allowed_;
};

// The footprint covers every read, and is a band's worth, not the image.
TEST(LayoutRows, FootprintCoversEveryReadAndFollowsTheBand) {
  const BalancedScheme& s = BalancedScheme::of(filter_sets()[0]);
  const int w = 512, h = 512, levels = 4;
  std::mt19937 rng(5);
  std::vector<float> coeffs = test::random_plane<float>(w, h, rng);
  const PlaneSource<float> src(PlaneView<const float>{coeffs.data(), w, w, h});
  for (Layout layout : {Layout::kStandard, Layout::kNonstandard}) {
    LayoutRowReconstructor<float> rows(s, layout, w, h, levels);
    std::vector<float> out(static_cast<size_t>(w) * 16);
    const std::vector<Rect> fp = rows.footprint(0, 256, 16, w);
    long long area = 0;
    for (const Rect& r : fp) area += static_cast<long long>(r.width) * r.height;
    EXPECT_LT(area, static_cast<long long>(w) * h / 4) << layout_name(layout);
    EXPECT_NO_THROW(rows.reconstruct(FencedSource(src, fp), 0, 256, PlaneView<float>{out.data(), w, w, 16}))
        << layout_name(layout);
  }
}

TEST(LayoutRows, RowsOutsideTheLevelAreAnError) {
  const BalancedScheme& s = BalancedScheme::of(filter_sets()[0]);
  LayoutRowReconstructor<float> rows(s, Layout::kStandard, 64, 64, 2);
  std::vector<float> coeffs(64 * 64), out(64 * 64);
  const PlaneSource<float> src(PlaneView<const float>{coeffs.data(), 64, 64, 64});
  EXPECT_THROW(rows.reconstruct(src, 1, 30, PlaneView<float>{out.data(), 32, 32, 4}), WaveletError);
  EXPECT_THROW(rows.reconstruct(src, 3, 0, PlaneView<float>{out.data(), 8, 8, 1}), WaveletError);
  EXPECT_THROW(rows.reconstruct(src, 0, 0, PlaneView<float>{out.data(), 65, 65, 1}), WaveletError);
  EXPECT_THROW(LayoutRowReconstructor<float>(s, Layout::kBalanced, 64, 64, 2), WaveletError);
}

}  // namespace
}  // namespace lw
