// codec_train_priors IMAGE...: counts of (context class, token) over the
// detail bands of 5/3 transforms of the images, one line per class:
//   class count_0 ... count_15
// for codec/tools/make_token_priors.py, which turns them into the starting
// distributions of the coder (codec/token_priors.h).
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <vector>

#include "codec/plane_coder.h"
#include "codec/testing/lifting53.h"

int main(int argc, char** argv) {
  using namespace lw::codec;
  std::vector<std::vector<uint64_t>> total(kClasses, std::vector<uint64_t>(16, 0));
  for (int a = 1; a < argc; ++a) {
    auto in = OIIO::ImageInput::open(argv[a]);
    if (!in) {
      std::fprintf(stderr, "%s: cannot read\n", argv[a]);
      return 1;
    }
    const OIIO::ImageSpec& spec = in->spec();
    const int w = spec.width, h = spec.height, nc = spec.nchannels;
    const bool eight = spec.format.size() == 1;
    std::vector<uint16_t> px(static_cast<size_t>(w) * h * nc);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT16, px.data())) return 1;
    std::vector<testing::Plane> planes;
    if (nc >= 3) {
      std::vector<int32_t> rgb(static_cast<size_t>(w) * h * 3);
      for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = px[i * nc + c] >> (eight ? 8 : 0);
      planes = testing::rct(rgb, w, h);
    } else {
      testing::Plane p{w, h, std::vector<int32_t>(static_cast<size_t>(w) * h)};
      for (size_t i = 0; i < p.v.size(); ++i) p.v[i] = px[i * nc] >> (eight ? 8 : 0);
      planes.push_back(p);
    }
    for (testing::Plane& p : planes) {
      testing::forward53(p, 5);
      for (const testing::Tile& t : testing::band_tiles(p.w, p.h, 5)) {
        if (t.band == 0) continue;  // the low-low band is coded as MED residuals
        uint64_t counts[kClasses][16] = {};
        count_contexts(&p.at(t.x, t.y), t.w, t.h, p.w, counts);
        for (int k = 0; k < kClasses; ++k)
          for (int s = 0; s < 16; ++s) total[k][s] += counts[k][s];
      }
    }
  }
  for (int k = 0; k < kClasses; ++k) {
    std::printf("%d", k);
    for (int s = 0; s < 16; ++s) std::printf(" %llu", static_cast<unsigned long long>(total[k][s]));
    std::printf("\n");
  }
}
