// GDAL datasets as slice sources: a VRT mosaic, a COG, a JPEG 2000 file, a
// NetCDF/HDF subdataset (NETCDF:"f.nc":var), any raster GDAL opens, read a
// band of rows at a time through RasterIO, so a mosaic of many files streams
// (GDAL opens only the tiles the rows touch). The GDAL module
// (io/gdal_io.h) is loaded when the first one is opened.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "io/slice_source.h"

namespace lw {

// Whether GDAL reads `input` rather than OpenImageIO: .vrt, JPEG 2000
// (.jp2, .j2k, .jpx), NetCDF (.nc) and HDF (.h5, .hdf, .he5, ...) files, and
// names only GDAL understands: a driver prefix (NETCDF:"f.nc":var, HDF5:...,
// GTIFF_DIR:2:f.tif) or a /vsi... virtual path. Plain TIFFs stay with
// OpenImageIO unless bands are chosen.
bool is_gdal_input(const std::string& input);

// --band's list, 1-based: "3,2,1". Throws std::invalid_argument.
std::vector<int> parse_band_list(const std::string& text);

// One slice per dataset name (in the order given), each with the first's
// size, bands and type; `bands` (1-based) picks and orders the bands, empty:
// all. Throws IoError naming the dataset: GDAL's reason, a container of
// subdatasets (their names listed), no such band, a sample type Lenswave
// does not read.
std::unique_ptr<SliceSource> open_gdal_slices(const std::vector<std::string>& names, const std::vector<int>& bands);

}  // namespace lw
