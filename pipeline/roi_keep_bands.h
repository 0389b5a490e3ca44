// `lenswave roi --keep F` (F < 1) of a large window in bounded memory: the
// window keeps, per channel, the largest fraction F of the coefficients its
// footprint reads (wavelet/compression.h, window_threshold). The threshold
// is found in passes over the footprint (wavelet/kth_largest.h: the exact
// value the whole-window selection picks), then the window is reconstructed
// as bands of rows from the thresholded coefficients (the zeroing is
// pointwise, so a band is the crop of the whole thresholded window): the
// bands, stacked, are reconstruct_roi(store, part, req, keep), bit for bit.
#pragma once
#include <cstddef>
#include <vector>

#include "pipeline/reconstruct_bands.h"
#include "store/store.h"
#include "wavelet/roi.h"

namespace lw {

// The per-channel thresholds reconstruct_roi(store, part, req, keep) uses
// (keep in (0, 1]): window_threshold over the window's whole footprint,
// streamed. collect_limit: values the last pass may hold (0: 4 Mi).
std::vector<double> roi_keep_thresholds(const StoreReader& store, int part, const RoiRequest& req, double keep,
                                        size_t collect_limit = 0);

// reconstruct_roi(store, part, req, keep) as bands of the result's rows, as
// reconstruct_roi_bands (keep = 1 is that function). band.pixel_type is
// float. A request outside the store, or a store that is not in the
// balanced layout, goes to reconstruct_roi whole, for its error. Throws as
// reconstruct_roi does.
void reconstruct_roi_keep_bands(const StoreReader& store, int part, const RoiRequest& req, double keep, int band_rows,
                                const BandSink& sink, size_t collect_limit = 0);

}  // namespace lw
