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

float level_scale(const DisplaySettings& d) {
  const float span = d.high - d.low;
  return span != 0 ? 255.f / span : 0.f;
}

float display_level(float v, const DisplaySettings& d) {
  // Times a scale made once, not divided per value: the shader gets the
  // same scale as a uniform, and with integer data and limits (0..255 of
  // 8-bit data: a scale of 1) the product is exact, so a fused or unfused
  // multiply-add rounds a value such as 1.5 the same way on both.
  float x = (v - d.low) * level_scale(d);
  x = std::clamp(std::isfinite(x) ? x : 0.f, 0.f, 255.f);
  return d.gamma == 1 ? x : std::pow(x * (1.f / 255.f), 1.f / d.gamma) * 255.f;
}

float normalized(float v, const DisplaySettings& d) { return display_level(v, d) / 255.f; }

namespace {

// 0..1 to a byte, x * 255 + 0.5 truncated (colormap entries).
unsigned char to_byte(float x) { return static_cast<unsigned char>(static_cast<int>(std::clamp(x, 0.f, 1.f) * 255.f + 0.5f)); }
// A display level (0..255) to its byte, + 0.5 truncated, as the shader rounds.
unsigned char level_byte(float level) { return static_cast<unsigned char>(std::clamp(static_cast<int>(level + 0.5f), 0, 255)); }

}  // namespace

std::vector<std::array<unsigned char, 3>> colormap_bytes(const std::string& name) {
  const auto table = colormap_table(name);
  std::vector<std::array<unsigned char, 3>> b(table.size());
  for (size_t i = 0; i < table.size(); ++i) b[i] = {to_byte(table[i][0]), to_byte(table[i][1]), to_byte(table[i][2])};
  return b;
}

std::vector<int> shown_channels(const DisplaySettings& d, int available) {
  const bool valid = (d.channels.size() == 1 || d.channels.size() == 3) &&
                     std::all_of(d.channels.begin(), d.channels.end(), [&](int c) { return c >= 0 && c < available; });
  if (valid) return d.channels;
  return available >= 3 ? std::vector<int>{0, 1, 2} : std::vector<int>{0};
}

std::vector<int> parse_channels(const std::string& text) {
  std::vector<int> out;
  size_t at = 0;
  while (at <= text.size()) {
    const size_t end = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, end - at);
    size_t used = 0;
    int c = -1;
    try {
      c = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || c < 0)
      throw std::invalid_argument("channels wants one index or three, 0-based (3 or 4,2,1), got '" + text + "'");
    out.push_back(c);
    at = end + 1;
  }
  if (out.size() != 1 && out.size() != 3)
    throw std::invalid_argument("channels wants one index or three, 0-based (3 or 4,2,1), got '" + text + "'");
  return out;
}

std::string format_channels(const std::vector<int>& channels) {
  std::string s;
  for (size_t i = 0; i < channels.size(); ++i) s += (i ? "," : "") + std::to_string(channels[i]);
  return s;
}

std::array<unsigned char, 3> display_rgb(const float* v, int channels, const DisplaySettings& d) {
  const std::vector<int> shown = shown_channels(d, channels);
  if (shown.size() == 3)
    return {level_byte(display_level(v[shown[0]], d)), level_byte(display_level(v[shown[1]], d)), level_byte(display_level(v[shown[2]], d))};
  static thread_local std::string cached_name;
  static thread_local std::vector<std::array<unsigned char, 3>> cached;
  if (cached_name != d.colormap || cached.empty()) {
    cached = colormap_bytes(d.colormap);
    cached_name = d.colormap;
  }
  // Same lookup as the shader: nearest of 256 entries.
  return cached[level_byte(display_level(v[shown[0]], d))];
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
