#include "pipeline/streaming_tile_order.h"

#include <algorithm>
#include <numeric>

#include "wavelet/error.h"
#include "wavelet/sizing.h"
#include "wavelet/streaming_decompose.h"

namespace lw {

std::vector<std::pair<int, int>> streaming_tile_order(const BalancedScheme& scheme, int PW, int PH, int T, int levels) {
  check_levels(PW, PH, levels, scheme, "build");
  // The narrowest width (a multiple of 2^levels, so that every level's
  // columns scale to the full width exactly) the levels fit.
  int nw = PW;
  for (int w = 1 << levels; w < PW; w += 1 << levels) {
    try {
      check_levels(w, PH, levels, scheme, "build");
      nw = w;
      break;
    } catch (const WaveletError&) {
    }
  }
  const int gx = (PW + T - 1) / T, gy = (PH + T - 1) / T;
  std::vector<long long> last(static_cast<size_t>(gx) * gy, -1);  // the output that finishes each tile
  long long output = 0;
  std::vector<float> row(static_cast<size_t>(nw), 0.f);
  StreamingDecomposer d(scheme, nw, PH, levels, [&](int y, int x, int w, const float*) {
    const long long x0 = static_cast<long long>(x) * PW / nw, x1 = static_cast<long long>(x + w) * PW / nw;
    const int ty = y / T;
    for (long long tx = x0 / T; tx * T < x1; ++tx) last[static_cast<size_t>(ty) * gx + tx] = output;
    ++output;
  });
  for (int y = 0; y < PH; ++y) d.push_row(row.data());
  std::vector<int> index(last.size());
  std::iota(index.begin(), index.end(), 0);
  // Tiles one output finishes share its row: by index is left to right.
  std::stable_sort(index.begin(), index.end(), [&](int a, int b) { return last[a] < last[b]; });
  std::vector<std::pair<int, int>> order;
  order.reserve(index.size());
  for (int i : index) order.push_back({i % gx, i / gx});
  return order;
}

}  // namespace lw
