// How sample values become screen colours: window/level (contrast limits),
// gamma and a colormap for single-channel data; RGB shown as is (with the
// same window/level). map_to_rgba does it for the viewer's textures (see
// viewer/gl_image.h for why on the CPU); display_rgb, one pixel, for tests.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace lw::viewer {

struct DisplaySettings {
  float low = 0, high = 255;  // contrast limits in the input's units
  float gamma = 1;
  std::string colormap = "gray";  // gray | viridis | magma | inferno
  bool linear = false;            // display interpolation: bilinear on the samples (false: nearest)
};

const std::vector<std::string>& colormap_names();
// 256 RGB entries of a colormap, 0..1 (viridis, magma and inferno are
// interpolated from the matplotlib palettes' ten-step hex tables).
std::vector<std::array<float, 3>> colormap_table(const std::string& name);

// One value (or one channel of RGB) through window/level and gamma, 0..1.
float normalized(float v, const DisplaySettings& d);
// 8-bit RGB of a pixel: `channels` values (1: through the colormap; 3/4: RGB).
std::array<unsigned char, 3> display_rgb(const float* v, int channels, const DisplaySettings& d);

// `count` pixels of `channels` interleaved values to RGBA8 (alpha 255), the
// same bytes as display_rgb for each; the viewer's display path.
void map_to_rgba(const float* v, int channels, size_t count, const DisplaySettings& d, unsigned char* rgba);

// Histogram of finite values over [lo, hi] in `bins` bins.
std::vector<float> histogram(const std::vector<float>& values, float lo, float hi, int bins);
// The p-th percentile (0..100) of the finite values (sorted copy).
float percentile(std::vector<float> values, float p);

}  // namespace lw::viewer
