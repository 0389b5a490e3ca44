// The depthwise transform of a volume store: the balanced 1D transform
// along z, applied at every sample position of `count` planes of `size`
// samples (plane z at planes + z * stride), after each slice has had its own
// 2D transform. Position z of the group then holds [C^L | D^L | ... | D^1]
// along z (balanced_decompose_1d's layout). Because it is pointwise in
// (x, y), a tile of one slice comes back from the same tile of the planes
// its z-cone needs (depth_cone), so a store keeps its tiles and a slice
// read decodes only those. int32 runs the reversible lifting form (exact);
// float and double the filter bank.
#pragma once
#include <cstddef>
#include <vector>

#include "wavelet/balanced_scheme.h"

namespace lw {

// Groups of 2^levels consecutive slices from slice 0; the last group, of
// fewer slices, takes the most levels (<= levels) that fit its length
// (0: it stays per-slice).
struct DepthGroup {
  int first = 0, count = 1, levels = 0;
};
DepthGroup depth_group(int slice, int slices, int levels, const BalancedScheme& scheme);
std::vector<DepthGroup> depth_groups(int slices, int levels, const BalancedScheme& scheme);

// In place. Throws WaveletError where the levels do not fit `count`, or
// (int32) where a value would leave 32 bits.
template <class T>
void depth_decompose(T* planes, std::ptrdiff_t stride, std::ptrdiff_t size, int count, const BalancedScheme& scheme,
                     int levels, int threads = 0);
template <class T>
void depth_reconstruct(T* planes, std::ptrdiff_t stride, std::ptrdiff_t size, int count, const BalancedScheme& scheme,
                       int levels, int threads = 0);

// The positions of a `count`-plane group (levels deep) whose coefficients
// slice z of the group depends on, ascending: what a read of slice z
// decodes. Planes outside it may hold anything: depth_reconstruct_slices
// gives slice z right all the same.
std::vector<int> depth_cone(int z, int count, const BalancedScheme& scheme, int levels);

}  // namespace lw
