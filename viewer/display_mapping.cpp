#include "viewer/display_mapping.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lw::viewer {
namespace {

// matplotlib's perceptually uniform maps, ten evenly spaced stops.
const unsigned kViridis[10] = {0x440154, 0x482878, 0x3E4A89, 0x31688E, 0x26828E,
                               0x1F9E89, 0x35B779, 0x6DCD59, 0xB4DE2C, 0xFDE725};
const unsigned kMagma[10] = {0x000004, 0x1C1040, 0x4F127B, 0x812581, 0xB5367A,
                             0xE55064, 0xFB8761, 0xFEC287, 0xFCFDBF, 0xFCFDBF};
const unsigned kInferno[10] = {0x000004, 0x1B0C41, 0x4A0C6B, 0x781C6D, 0xA52C60,
                               0xCF4446, 0xED6925, 0xFB9B06, 0xF7D13D, 0xFCFFA4};

std::vector<std::array<float, 3>> from_stops(const unsigned* stops, int n) {
  std::vector<std::array<float, 3>> t(256);
  for (int i = 0; i < 256; ++i) {
    const float f = i / 255.f * (n - 1);
    const int a = std::min(n - 2, static_cast<int>(f));
    const float w = f - a;
    for (int c = 0; c < 3; ++c) {
      const float x = ((stops[a] >> (16 - 8 * c)) & 255) / 255.f, y = ((stops[a + 1] >> (16 - 8 * c)) & 255) / 255.f;
      t[i][c] = x + (y - x) * w;
    }
  }
  return t;
}

}  // namespace

const std::vector<std::string>& colormap_names() {
  static const std::vector<std::string> names = {"gray", "viridis", "magma", "inferno"};
  return names;
}

std::vector<std::array<float, 3>> colormap_table(const std::string& name) {
  if (name == "gray") {
    std::vector<std::array<float, 3>> t(256);
    for (int i = 0; i < 256; ++i) t[i] = {i / 255.f, i / 255.f, i / 255.f};
    return t;
  }
  if (name == "viridis") return from_stops(kViridis, 10);
  if (name == "magma") return from_stops(kMagma, 9);
  if (name == "inferno") return from_stops(kInferno, 10);
  throw std::invalid_argument("unknown colormap '" + name + "' (gray, viridis, magma, inferno)");
}

float normalized(float v, const DisplaySettings& d) {
  const float span = d.high - d.low;
  float t = span != 0 ? (v - d.low) / span : 0.f;
  t = std::clamp(std::isfinite(t) ? t : 0.f, 0.f, 1.f);
  return d.gamma == 1 ? t : std::pow(t, 1.f / d.gamma);
}

std::array<unsigned char, 3> display_rgb(const float* v, int channels, const DisplaySettings& d) {
  // Rounded as x * 255 + 0.5 truncated (map_to_rgba does the same).
  const auto byte = [](float x) { return static_cast<unsigned char>(static_cast<int>(std::clamp(x, 0.f, 1.f) * 255.f + 0.5f)); };
  if (channels >= 3) return {byte(normalized(v[0], d)), byte(normalized(v[1], d)), byte(normalized(v[2], d))};
  static thread_local std::string cached_name;
  static thread_local std::vector<std::array<float, 3>> cached;
  if (cached_name != d.colormap || cached.empty()) {
    cached = colormap_table(d.colormap);
    cached_name = d.colormap;
  }
  // Same lookup as the shader: nearest of 256 entries.
  const int i = std::clamp(static_cast<int>(normalized(v[0], d) * 255.f + 0.5f), 0, 255);
  return {byte(cached[i][0]), byte(cached[i][1]), byte(cached[i][2])};
}

namespace {

// normalized() for `n` values `stride` apart, written so the compiler
// vectorizes it: the same operations in the same order, so the same bits.
void normalize_run(const float* v, size_t stride, size_t n, const DisplaySettings& d, float* t) {
  const float span = d.high - d.low;
  if (span == 0) {
    std::fill_n(t, n, 0.f);
  } else {
    for (size_t i = 0; i < n; ++i) {
      const float x = (v[i * stride] - d.low) / span;
      const float finite = (x - x == 0.f) ? x : 0.f;  // NaN and +-inf: 0, as std::isfinite
      t[i] = std::min(std::max(finite, 0.f), 1.f);
    }
  }
  if (d.gamma != 1)
    for (size_t i = 0; i < n; ++i) t[i] = std::pow(t[i], 1.f / d.gamma);
}

unsigned char to_byte(float x) { return static_cast<unsigned char>(static_cast<int>(std::clamp(x, 0.f, 1.f) * 255.f + 0.5f)); }

}  // namespace

void map_to_rgba(const float* v, int channels, size_t count, const DisplaySettings& d, unsigned char* rgba) {
  constexpr size_t kRun = 512;
  float t[kRun];
  if (channels >= 3) {
    for (size_t base = 0; base < count; base += kRun) {
      const size_t n = std::min(kRun, count - base);
      for (int c = 0; c < 3; ++c) {
        normalize_run(v + base * channels + c, channels, n, d, t);
        for (size_t i = 0; i < n; ++i) rgba[(base + i) * 4 + c] = to_byte(t[i]);
      }
      for (size_t i = 0; i < n; ++i) rgba[(base + i) * 4 + 3] = 255;
    }
    return;
  }
  const auto table = colormap_table(d.colormap);
  unsigned char lut[256][3];
  for (int i = 0; i < 256; ++i)
    for (int c = 0; c < 3; ++c) lut[i][c] = to_byte(table[i][c]);
  for (size_t base = 0; base < count; base += kRun) {
    const size_t n = std::min(kRun, count - base);
    normalize_run(v + base * channels, channels, n, d, t);
    for (size_t i = 0; i < n; ++i) {
      const int k = std::clamp(static_cast<int>(t[i] * 255.f + 0.5f), 0, 255);
      unsigned char* o = rgba + (base + i) * 4;
      o[0] = lut[k][0];
      o[1] = lut[k][1];
      o[2] = lut[k][2];
      o[3] = 255;
    }
  }
}

std::vector<float> histogram(const std::vector<float>& values, float lo, float hi, int bins) {
  std::vector<float> h(bins, 0.f);
  if (!(hi > lo)) return h;
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    const int b = static_cast<int>((v - lo) / (hi - lo) * bins);
    h[std::clamp(b, 0, bins - 1)] += 1;
  }
  return h;
}

float percentile(std::vector<float> values, float p) {
  values.erase(std::remove_if(values.begin(), values.end(), [](float v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return 0.f;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(p / 100.0 * (values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace lw::viewer
