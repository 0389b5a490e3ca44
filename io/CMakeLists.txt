# Plain image files to arrays and back: OpenEXR directly for .exr outputs,
# every other format through OpenImageIO in the module liblenswave_oiio.so,
# loaded on first use (io/image_backend.h), so that store commands never load
# OIIO; GDAL datasets and COG writing in liblenswave_gdal.so the same way
# (io/gdal_io.h); slice sources over images, stacks, NIfTI and raw volumes. io/ never
# includes store/: what a store is, is store/'s business.
add_library(lenswave_io STATIC
  gdal_io.cpp
  gdal_slice_source.cpp
  image_backend.cpp
  image_band_writer.cpp
  image_io.cpp
  module_loader.cpp
  png_reader.cpp
  pnm_reader.cpp
  slice_source.cpp
  tiff_reader.cpp
  tiff_row_sink.cpp
  geotiff_tags.cpp)
target_include_directories(lenswave_io PUBLIC ${PROJECT_SOURCE_DIR})
# libtiff directly for .tif band writes (io/tiff_row_sink.h) and grey/RGB TIFF
# reads (io/tiff_reader.h): no OIIO start-up.
# libnetpbm (Debian libnetpbm-dev) for PGM/PPM inputs (io/pnm_reader.h).
find_package(TIFF REQUIRED)
find_library(NETPBM_LIBRARY netpbm REQUIRED)
target_link_libraries(lenswave_io PUBLIC lenswave_common PkgConfig::OPENEXR ${NIFTI_LIBRARIES}
                      PRIVATE TIFF::TIFF ${NETPBM_LIBRARY} ${CMAKE_DL_LIBS})

# The OpenImageIO backend (and libtiff for GeoTIFF tags).
find_package(PNG REQUIRED)
lenswave_loadable_module(oiio LOADER lenswave_io
  SOURCES oiio_backend.cpp geotiff_tags.cpp quiet_png.cpp ${PROJECT_SOURCE_DIR}/common/image.cpp
  LIBS PkgConfig::OIIO TIFF::TIFF PNG::PNG ${CMAKE_DL_LIBS})

# The PNG reader's libpng (Debian libpng-dev) in a module of its own, loaded
# on the first PNG (io/png_reader.h says why it is not linked in).
lenswave_loadable_module(png LOADER lenswave_io SOURCES png_module.cpp LIBS PNG::PNG)

# The GDAL backend (Debian libgdal-dev), loaded on first use as the OIIO one.
find_package(GDAL CONFIG REQUIRED)
# libtiff (which libgdal links too) for the GeoTIFF keys (io/geotiff_tags.h).
lenswave_loadable_module(gdal LOADER lenswave_io SOURCES gdal_backend.cpp geotiff_tags.cpp LIBS GDAL::GDAL TIFF::TIFF)
