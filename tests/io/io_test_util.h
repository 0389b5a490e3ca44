// Helpers for the io tests: a private temporary folder and small images.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>

#include "common/image.h"
#include "io/image_io.h"
#include "tests/test_util.h"

namespace lw::test {

inline Image noise_image(int w, int h, std::vector<std::string> channels, PixelType t, unsigned seed) {
  std::mt19937 rng(seed);
  Image img;
  img.width = w;
  img.height = h;
  img.channel_names = std::move(channels);
  img.pixel_type = t;
  img.planes.resize(static_cast<size_t>(w) * h * img.channel_names.size());
  const double lo = is_integer(t) ? pixel_type_min(t) : -1.0, hi = is_integer(t) ? pixel_type_max(t) : 1.0;
  std::uniform_real_distribution<double> u(lo, hi);
  for (float& v : img.planes) v = is_integer(t) ? static_cast<float>(std::floor(u(rng))) : static_cast<float>(u(rng));
  return img;
}

inline bool has_temporaries(const std::string& dir) {
  for (auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

}  // namespace lw::test
