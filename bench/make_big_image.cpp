// Writes a large 8-bit gray TIFF scanline by scanline (never whole in
// memory): a smooth terrain-like field plus fine noise; with CHANNELS 3, an
// RGB image whose channels are the field shifted (BigTIFF past 4 GiB).
//   usage: make_big_image OUT.tif SIDE [HEIGHT [CHANNELS]]
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 3 || argc > 5) {
    std::fprintf(stderr, "usage: make_big_image OUT.tif SIDE [HEIGHT [CHANNELS]]\n");
    return 2;
  }
  const int n = std::atoi(argv[2]);
  const int height = argc > 3 ? std::atoi(argv[3]) : n;
  const int channels = argc > 4 ? std::atoi(argv[4]) : 1;
  auto out = OIIO::ImageOutput::create(argv[1]);
  OIIO::ImageSpec spec(n, height, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("compression", "lzw");
  if (static_cast<double>(n) * height * channels > 3.5e9) spec.attribute("tiff:bigtiff", 1);
  if (!out || !out->open(argv[1], spec)) {
    std::fprintf(stderr, "make_big_image: %s: %s\n", argv[1], OIIO::geterror().c_str());
    return 1;
  }
  std::vector<unsigned char> row(static_cast<size_t>(n) * channels);
  unsigned h = 12345;
  // The terms that depend on x or y alone, once (the same values).
  std::vector<double> wave_x(static_cast<size_t>(n) * channels);
  for (int x = 0; x < n; ++x)
    for (int c = 0; c < channels; ++c) wave_x[static_cast<size_t>(x) * channels + c] = std::sin(x * 0.0031 + c);
  for (int y = 0; y < height; ++y) {
    const double wave_y = std::cos(y * 0.0027);
    for (int x = 0; x < n; ++x) {
      const double ripple = 30 * std::sin((x + y) * 0.021);
      for (int c = 0; c < channels; ++c) {
        h = h * 1664525u + 1013904223u;
        const double v = 128 + 60 * wave_x[static_cast<size_t>(x) * channels + c] * wave_y + ripple +
                         static_cast<int>(h >> 28) - 8;
        row[static_cast<size_t>(x) * channels + c] = static_cast<unsigned char>(std::fmin(255, std::fmax(0, v)));
      }
    }
    out->write_scanline(y, 0, OIIO::TypeDesc::UINT8, row.data());
  }
  out->close();
  return 0;
}
