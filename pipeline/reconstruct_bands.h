// A level's approximation from a store, band of rows after band of rows, in
// memory that does not grow with the image. The inverse transform is local
// (finite filters), so the rows [y0, y1) of level K need only a band of
// coefficients at each coarser level, plus the filters' margins: each band
// is a full-width query window (wavelet/roi.h) reconstructed by the same
// kernels as the whole image, so the bands, stacked, are bit-identical to
// reconstruct_level(store, part, level) (pipeline/reconstruct.h).
//
// Cost: the margins are recomputed per band, about 1 + 1.5 m / B of the
// whole-image work for B-row bands and filter margin m (a few rows).
// Memory: a few band-sized buffers per channel, plus the store's tile cache;
// open the store with band_cache_bytes() to keep that bounded too.
#pragma once
#include <cstddef>
#include <functional>
#include <string>

#include "common/image.h"
#include "store/store.h"
#include "wavelet/roi.h"

namespace lw {

// Receives band after band, top to bottom: rows [y0, y0 + band.height) of the
// result, every channel (band.width is the result's width). The band's
// storage is reused for the next one: copy what must outlive the call.
using BandSink = std::function<void(int y0, const Image& band)>;

// The size of reconstruct_level(store, part, level) (crop = true): the
// level's samples covering the original image (the original size for a
// resampled build's level 0).
LevelExtent reconstructed_extent(const PartHeader& h, int level);

// Rows per band that keep one band of every channel, as float, near
// `band_bytes` (a multiple of the tile size, at least one tile row).
int default_band_rows(const PartHeader& h, int level, size_t band_bytes = 2u << 20);

// A tile-cache budget for reading `part` band by band: about two bands'
// footprints, every channel, so that the tiles the next band shares stay
// decoded and no tile is decoded twice; at least 4 MiB. A standard-layout
// part's footprint holds a tile row of every coarser level, as wide as the
// level.
size_t band_cache_bytes(const PartHeader& h, int level, int band_rows);

// reconstruct_level(store, part, level), cropped to the original image, as
// bands of `band_rows` rows (the last one shorter); band_rows <= 0 picks
// default_band_rows. Values in the input's units; band.pixel_type is the
// part's input type. Every layout and fit goes by bands: the balanced one
// through query windows (wavelet/roi.h), the standard and nonstandard ones
// through their band reconstructor (wavelet/layout_rows.h), and a --fit
// resample build's level 0 as bands of the resize back to the original
// size, each from the transform rows its filter reaches
// (ImageBackend::resize_rows). Throws IoError / WaveletError as
// reconstruct_level does, and whatever `sink` throws (which stops the
// reconstruction).
void reconstruct_level_bands(const StoreReader& store, int part, int level, int band_rows, const BandSink& sink);

// reconstruct_roi(store, part, req) (keep = 1), as bands of the result's
// rows: sub-windows of `band_rows` level-d rows each (the last one
// shorter), so each band holds band_rows << req.levels_up rows of the
// result; band_rows <= 0 picks about 2 MiB of float samples a band. A
// window equals the crop of the whole level (wavelet/roi.h), so the bands
// are bit-identical to the whole window. y0 counts the result's rows;
// band.pixel_type is float, as reconstruct_roi's. Throws as it does.
void reconstruct_roi_bands(const StoreReader& store, int part, const RoiRequest& req, int band_rows,
                           const BandSink& sink);

// Bytes the whole-image path (reconstruct_level, crop or not) needs for
// this part and level, roughly: the whole padded level's working copies
// (reconstructor buffers, int32 result, float image, cropped copy; about 24
// bytes a sample, measured).
double whole_level_bytes(const PartHeader& h, int level);

// Bytes reconstruct_level_bands needs for this part and level, roughly:
// its band buffers (band_rows <= 0: the default), plus the band cache.
double band_reconstruction_bytes(const PartHeader& h, int level, int band_rows);

// The one-line reason a command gives when reconstructing this part and
// level ran out of memory: what it needs, and what to do instead.
std::string out_of_memory_reason(const PartHeader& h, int level, int band_rows);

}  // namespace lw
