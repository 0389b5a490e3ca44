// How sample values become screen colours: window/level (contrast limits),
// gamma and a colormap for one shown channel; three shown channels as RGB
// (with the same window/level). The viewer does it per screen pixel in
// shaders/display.frag.glsl; display_rgb is the same arithmetic for one
// pixel on the CPU (the reference the tests compare screen bytes with).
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
  // Channels shown: one (through the colormap) or three (as R, G, B), by
  // index; empty: channel 0 of one- or two-channel data, 0,1,2 of more.
  std::vector<int> channels;
};

// The channels `d` shows of an image with `available` channels (1 or 3
// indices; out-of-range picks fall back to the default).
std::vector<int> shown_channels(const DisplaySettings& d, int available);
// "3" or "4,2,1" (0-based channel indices) to a pick; throws std::invalid_argument.
std::vector<int> parse_channels(const std::string& text);
std::string format_channels(const std::vector<int>& channels);

const std::vector<std::string>& colormap_names();
// 256 RGB entries of a colormap, 0..1 (viridis, magma and inferno are
// interpolated from the matplotlib palettes' ten-step hex tables).
std::vector<std::array<float, 3>> colormap_table(const std::string& name);

// 255 / (high - low), or 0 when they are equal (everything shows as low).
float level_scale(const DisplaySettings& d);
// One value (or one channel of RGB) through window/level and gamma, as a
// display level 0..255 before rounding: (v - low) * level_scale, clamped,
// non-finite values 0, then to the 1/gamma. Its byte is level + 0.5
// truncated (a colormap's entry, or the grey or RGB level).
float display_level(float v, const DisplaySettings& d);
float normalized(float v, const DisplaySettings& d);  // display_level / 255
// 256 RGB bytes of a colormap, as the display shader looks them up.
std::vector<std::array<unsigned char, 3>> colormap_bytes(const std::string& name);
// 8-bit RGB of a pixel of `channels` values: the shown channels
// (shown_channels) through the mapping, one through the colormap, three as RGB.
std::array<unsigned char, 3> display_rgb(const float* v, int channels, const DisplaySettings& d);

// Histogram of finite values over [lo, hi] in `bins` bins.
std::vector<float> histogram(const std::vector<float>& values, float lo, float hi, int bins);
// The p-th percentile (0..100) of the finite values (sorted copy).
float percentile(std::vector<float> values, float p);

}  // namespace lw::viewer
