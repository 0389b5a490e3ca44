#include "pipeline/transform_build.h"

#include <algorithm>
#include <cmath>

#include "io/image_backend.h"
#include "pipeline/source_errors.h"
#include "wavelet/error.h"
#include "wavelet/integer_exactness.h"
#include "wavelet/layouts.h"
#include "wavelet/padding.h"
#include "wavelet/sizing.h"

namespace lw {
namespace {

const FilterSet& filter_or_default(const std::string& name) {
  return find_filter_set(name.empty() ? default_filter_name() : name);
}


}  // namespace

int default_levels(int width, int height, const std::string& filter, PixelType type, bool integer_transform) {
  const FilterSet& f = filter_or_default(filter);
  const BalancedScheme& s = BalancedScheme::of(f);
  int levels = max_levels(width, height, s);
  while (levels > 1 && (std::min(width, height) >> levels) < 16) --levels;
  if (is_integer(type) && !integer_transform) {
    const int limit = exact_levels_limit(f, pixel_type_bits(type));
    if (limit >= 0) levels = std::min(levels, limit);
  }
  return levels;
}

void transform_size(int width, int height, int levels, Fit fit, const FilterSet& filters,
                    int* padded_width, int* padded_height) {
  if (fit == Fit::kPad) {
    *padded_width = padded_length(width, levels);
    *padded_height = padded_length(height, levels);
    return;
  }
  const int min_coarse = BalancedScheme::of(filters).level(levels).min_coarse;
  const auto nearest = [&](int n) {
    return std::max(min_coarse, static_cast<int>(std::lround(n / std::ldexp(1.0, levels)))) << levels;
  };
  *padded_width = nearest(width);
  *padded_height = nearest(height);
}

int resolve_levels(int width, int height, const FilterSet& f, PixelType type, int requested, bool integer_transform) {
  if (requested == 0 || requested < -1)
    throw WaveletError("build", "--levels must be at least 1 (got " + std::to_string(requested) + "); leave it out for the default");
  const int levels = requested < 0 ? default_levels(width, height, f.name, type, integer_transform) : requested;
  const int most = max_levels(width, height, BalancedScheme::of(f));
  if (levels > most)
    throw WaveletError("build", std::to_string(levels) + " levels are more than a " + std::to_string(width) + "x" +
                                    std::to_string(height) + " image allows with filter " + f.name + " (at most " +
                                    std::to_string(most) + ")");
  if (levels < 1) throw WaveletError("build", "the image is too small for even one level");
  if (is_integer(type) && !integer_transform) check_integer_exactness(f, pixel_type_bits(type), levels);
  return levels;
}

SampleCheck check_finite_and_range(const float* v, size_t n, double largest) {
  SampleCheck k;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) {
      if (k.nonfinite == SampleCheck::kNone) k.nonfinite = i;
      continue;
    }
    if (k.too_large == SampleCheck::kNone && std::fabs(v[i]) > largest) k.too_large = i;
    k.lo = std::min(k.lo, v[i]);
    k.hi = std::max(k.hi, v[i]);
  }
  return k;
}

TransformHeader transform_header(int width, int height, const std::vector<std::string>& channels, PixelType type,
                                 const FilterSet& filters, int levels, const BuildOptions& o) {
  TransformHeader h;
  h.filter = filters.name;
  h.levels = levels;
  h.layout = o.layout;
  h.original_width = width;
  h.original_height = height;
  h.fit = o.fit;
  h.pixel_type = type;
  h.channels = channels;
  h.tile_size = o.tile_size;
  transform_size(width, height, levels, o.fit, filters, &h.padded_width, &h.padded_height);
  return h;
}

TransformData build_transform(const Image& img, const BuildOptions& o, const std::string& source) {
  return with_source_wavelet_errors(source, [&] {
    const FilterSet& f = filter_or_default(o.filter);
    const BalancedScheme& s = BalancedScheme::of(f);
    const int levels = resolve_levels(img.width, img.height, f, img.pixel_type, o.levels);
    const double largest = largest_float_input(f, levels);
    for (int c = 0; c < img.channels(); ++c) {
      const float* p = img.plane(c);
      const SampleCheck k = check_finite_and_range(p, static_cast<size_t>(img.width) * img.height, largest);
      // The first offending pixel of the plane; NaN and infinities pass when allowed.
      const size_t i = o.allow_nonfinite ? k.too_large : std::min(k.nonfinite, k.too_large);
      if (i == SampleCheck::kNone) continue;
      const std::string where = "pixel " + std::to_string(i % img.width) + "," + std::to_string(i / img.width) +
                                " of channel " + img.channel_names[c];
      if (i == k.nonfinite) throw WaveletError("build", where + " is NaN or infinite");
      throw WaveletError("build", where + " is " + std::to_string(p[i]) + "; the float transform with " + f.name +
                                      " at " + std::to_string(levels) + " levels takes magnitudes up to " +
                                      std::to_string(largest) + " (scale the data, or use fewer levels)");
    }

    TransformData t;
    t.header = transform_header(img.width, img.height, img.channel_names, img.pixel_type, f, levels, o);
    TransformHeader& h = t.header;
    const Layout layout = h.layout;
    h.value_min = img.planes.empty() ? 0.f : *std::min_element(img.planes.begin(), img.planes.end());
    h.value_max = img.planes.empty() ? 0.f : *std::max_element(img.planes.begin(), img.planes.end());
    const int W = h.padded_width, H = h.padded_height;
    t.planes.resize(static_cast<size_t>(W) * H * img.channels());
    BalancedTransform2D<float> engine(s, {o.threads});
    for (int c = 0; c < img.channels(); ++c) {
      PlaneView<float> dst{t.plane(c), W, W, H};
      if (o.fit == Fit::kPad) {
        pad_replicate(PlaneView<const float>{img.plane(c), img.width, img.width, img.height}, dst);
      } else {
        const std::vector<float> r = image_backend().resize(img.plane(c), img.width, img.height, W, H);
        std::copy(r.begin(), r.end(), dst.data);
      }
      if (layout == Layout::kBalanced) engine.decompose(dst, levels);
      else decompose(dst, s, levels, layout, {o.threads});
    }
    return t;
  });
}


}  // namespace lw
