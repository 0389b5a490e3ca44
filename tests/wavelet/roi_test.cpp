#include "wavelet/roi.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <type_traits>

#include "tests/test_util.h"
#include "wavelet/balanced_transform.h"
#include "wavelet/error.h"

namespace lw {
namespace {

// Records every rectangle a reconstruction reads.
template <class T>
class CountingSource : public PlaneSource<T> {
 public:
  using PlaneSource<T>::PlaneSource;
  void read(const Rect& r, T* dst, std::ptrdiff_t stride) const override {
    reads.push_back(r);
    PlaneSource<T>::read(r, dst, stride);
  }
  mutable std::vector<Rect> reads;
};

// A window's result equals the crop of the full reconstruction at level
// d - r, for random windows (a third of them on the borders), every filter
// set, from the coarsest level and from a given context image; for both
// engines (float filter bank, integer lifting) as one typed test. The same
// kernels on the same samples: bit-identical (EXPECT_EQ), as the README says.
template <class T>
class RoiOf : public ::testing::Test {};
using SampleTypes = ::testing::Types<float, int32_t>;
TYPED_TEST_SUITE(RoiOf, SampleTypes);

TYPED_TEST(RoiOf, EqualsCropOfFullReconstruction) {
  using T = TypeParam;
  std::mt19937 rng(17);
  for (const FilterSet& f : filter_sets()) {
    const BalancedScheme& s = BalancedScheme::of(f);
    SCOPED_TRACE(f.name);
    for (int t = 0; t < 3; ++t) {
      const int L = 2 + static_cast<int>(rng() % 4);
      const int W = (s.level(L).min_coarse + 3 + static_cast<int>(rng() % 12)) << L;
      const int H = (s.level(L).min_coarse + 3 + static_cast<int>(rng() % 12)) << L;
      std::vector<T> tr = test::engine_samples<T>(W, H, rng);
      BalancedTransform2D<T> engine(s);
      engine.decompose(test::view(tr, W, H), L);
      PlaneSource<T> src(PlaneView<const T>{tr.data(), W, W, H});
      RoiReconstructor<T> roi(s, W, H, L);
      for (int q = 0; q < 8; ++q) {
        const int d = static_cast<int>(rng() % (L + 1)), r = static_cast<int>(rng() % (d + 1));
        const int wd = W >> d, hd = H >> d;
        const int ww = 1 + static_cast<int>(rng() % std::min(wd, 32)), wh = 1 + static_cast<int>(rng() % std::min(hd, 32));
        const auto place = [&](int extent, int size) {
          const int k = static_cast<int>(rng() % 3);
          return k == 0 ? 0 : k == 1 ? extent - size : static_cast<int>(rng() % (extent - size + 1));
        };
        const RoiRequest req{d, place(wd, ww), place(hd, wh), ww, wh, r};
        std::vector<T> full = tr, ctx = tr;
        engine.reconstruct(test::view(full, W, H), L, d - r);
        engine.reconstruct(test::view(ctx, W, H), L, d);
        const int ow = ww << r, oh = wh << r;
        std::vector<T> out(static_cast<size_t>(ow) * oh), out2(out.size()), want(out.size());
        roi.reconstruct(src, req, test::view(out, ow, oh));
        roi.reconstruct(src, req, PlaneView<const T>{ctx.data(), W, W >> d, H >> d}, test::view(out2, ow, oh));
        for (int y = 0; y < oh; ++y)
          for (int x = 0; x < ow; ++x)
            want[static_cast<size_t>(y) * ow + x] = full[static_cast<size_t>((req.y << r) + y) * W + (req.x << r) + x];
        ASSERT_EQ(out, want) << "window " << req.x << "," << req.y << " level " << d << " up " << r;
        ASSERT_EQ(out2, want) << "from the context";
      }
    }
  }
}

// Touches only what it depends on: the reads stay within the footprint, are
// a small multiple of the output, and changing any coefficient outside the
// footprint leaves the result unchanged.
TEST(Roi, ReadsOnlyItsFootprint) {
  std::mt19937 rng(23);
  const BalancedScheme& s = BalancedScheme::of("short-quadratic");
  const int W = 1024, H = 768, L = 5;
  std::vector<double> tr = test::random_plane<double>(W, H, rng);
  CountingSource<double> src(PlaneView<const double>{tr.data(), W, W, H});
  RoiReconstructor<double> roi(s, W, H, L);
  const RoiRequest req{4, 20, 9, 16, 16, 3};  // 16x16 at level 4 -> 128x128 at level 1
  std::vector<double> out(128 * 128);
  roi.reconstruct(src, req, test::view(out, 128, 128));
  const std::vector<Rect> fp = roi.footprint(req, false);
  ASSERT_EQ(src.reads.size(), fp.size());
  long long area = 0;
  for (size_t i = 0; i < fp.size(); ++i) {
    EXPECT_EQ(src.reads[i], fp[i]);
    area += static_cast<long long>(fp[i].width) * fp[i].height;
  }
  EXPECT_LT(area, 2 * 128 * 128);  // ~ the output size, not the image
  // Perturb everything outside the footprint: same result.
  std::vector<char> inside(static_cast<size_t>(W) * H, 0);
  for (const Rect& r : fp)
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) inside[static_cast<size_t>(y) * W + x] = 1;
  std::vector<double> other = tr;
  for (size_t i = 0; i < other.size(); ++i)
    if (!inside[i]) other[i] += 1000.0;
  PlaneSource<double> src2(PlaneView<const double>{other.data(), W, W, H});
  std::vector<double> out2(out.size());
  roi.reconstruct(src2, req, test::view(out2, 128, 128));
  EXPECT_EQ(out, out2);
}

TEST(Roi, RejectsBadRequests) {
  const BalancedScheme& s = BalancedScheme::of("short-quadratic");
  RoiReconstructor<float> roi(s, 256, 256, 3);
  EXPECT_THROW(roi.check({3, 0, 0, 32, 32, 4}), WaveletError);  // r > d
  EXPECT_THROW(roi.check({4, 0, 0, 8, 8, 1}), WaveletError);    // d > L
  EXPECT_THROW(roi.check({3, 1, 0, 32, 32, 1}), WaveletError);  // off the 32x32 image
  EXPECT_NO_THROW(roi.check({3, 0, 0, 32, 32, 3}));
}

}  // namespace
}  // namespace lw
