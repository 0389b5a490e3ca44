// Writes a large 8-bit gray TIFF scanline by scanline (never whole in
// memory): a smooth terrain-like field plus fine noise.
//   usage: make_big_image OUT.tif SIDE
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_big_image OUT.tif SIDE\n");
    return 2;
  }
  const int n = std::atoi(argv[2]);
  auto out = OIIO::ImageOutput::create(argv[1]);
  OIIO::ImageSpec spec(n, n, 1, OIIO::TypeDesc::UINT8);
  spec.attribute("compression", "lzw");
  if (!out || !out->open(argv[1], spec)) {
    std::fprintf(stderr, "make_big_image: %s: %s\n", argv[1], OIIO::geterror().c_str());
    return 1;
  }
  std::vector<unsigned char> row(n);
  unsigned h = 12345;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      h = h * 1664525u + 1013904223u;
      const double v = 128 + 60 * std::sin(x * 0.0031) * std::cos(y * 0.0027) + 30 * std::sin((x + y) * 0.021) +
                       static_cast<int>(h >> 28) - 8;
      row[x] = static_cast<unsigned char>(std::fmin(255, std::fmax(0, v)));
    }
    out->write_scanline(y, 0, OIIO::TypeDesc::UINT8, row.data());
  }
  out->close();
  return 0;
}
