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
  tiff_row_sink.cpp
  geotiff_tags.cpp)
target_include_directories(lenswave_io PUBLIC ${PROJECT_SOURCE_DIR})
# libtiff directly for .tif band writes (io/tiff_row_sink.h): no OIIO start-up.
# libnetpbm (Debian libnetpbm-dev) for PGM/PPM inputs (io/pnm_reader.h).
find_package(TIFF REQUIRED)
find_library(NETPBM_LIBRARY netpbm REQUIRED)
target_link_libraries(lenswave_io PUBLIC lenswave_common PkgConfig::OPENEXR ${NIFTI_LIBRARIES}
                      PRIVATE TIFF::TIFF ${NETPBM_LIBRARY} ${CMAKE_DL_LIBS})

# The OpenImageIO backend (and libtiff for GeoTIFF tags). Built beside the
# lenswave program (cli/) so that it is found next to the executable; the
# build-tree path is the fallback for tests and the viewer.
add_library(lenswave_oiio MODULE oiio_backend.cpp geotiff_tags.cpp quiet_png.cpp ${PROJECT_SOURCE_DIR}/common/image.cpp)
target_include_directories(lenswave_oiio PRIVATE ${PROJECT_SOURCE_DIR})
find_package(PNG REQUIRED)
target_link_libraries(lenswave_oiio PRIVATE PkgConfig::OIIO TIFF::TIFF PNG::PNG ${CMAKE_DL_LIBS})
set_target_properties(lenswave_oiio PROPERTIES OUTPUT_NAME lenswave_oiio PREFIX "lib"
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cli CXX_VISIBILITY_PRESET hidden)
target_link_options(lenswave_oiio PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/oiio_module.map)
set_property(TARGET lenswave_oiio APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/oiio_module.map)
target_compile_definitions(lenswave_io PRIVATE LENSWAVE_OIIO_MODULE_BUILD_PATH="$<TARGET_FILE:lenswave_oiio>")
add_dependencies(lenswave_io lenswave_oiio)
install(TARGETS lenswave_oiio LIBRARY DESTINATION lib/lenswave)

# The PNG reader's libpng (Debian libpng-dev) in a module of its own, loaded
# on the first PNG (io/png_reader.h says why it is not linked in).
add_library(lenswave_png MODULE png_module.cpp)
target_include_directories(lenswave_png PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_png PRIVATE PNG::PNG)
set_target_properties(lenswave_png PROPERTIES OUTPUT_NAME lenswave_png PREFIX "lib"
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cli CXX_VISIBILITY_PRESET hidden)
target_link_options(lenswave_png PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/png_module.map)
set_property(TARGET lenswave_png APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/png_module.map)
target_compile_definitions(lenswave_io PRIVATE LENSWAVE_PNG_MODULE_BUILD_PATH="$<TARGET_FILE:lenswave_png>")
add_dependencies(lenswave_io lenswave_png)
install(TARGETS lenswave_png LIBRARY DESTINATION lib/lenswave)

# The GDAL backend (Debian libgdal-dev), loaded on first use as the OIIO one.
find_package(GDAL CONFIG REQUIRED)
# libtiff (which libgdal links too) for the GeoTIFF keys (io/geotiff_tags.h).
add_library(lenswave_gdal MODULE gdal_backend.cpp geotiff_tags.cpp)
target_include_directories(lenswave_gdal PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_gdal PRIVATE GDAL::GDAL TIFF::TIFF)
set_target_properties(lenswave_gdal PROPERTIES OUTPUT_NAME lenswave_gdal PREFIX "lib"
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cli CXX_VISIBILITY_PRESET hidden)
target_link_options(lenswave_gdal PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/gdal_module.map)
set_property(TARGET lenswave_gdal APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gdal_module.map)
target_compile_definitions(lenswave_io PRIVATE LENSWAVE_GDAL_MODULE_BUILD_PATH="$<TARGET_FILE:lenswave_gdal>")
add_dependencies(lenswave_io lenswave_gdal)
install(TARGETS lenswave_gdal LIBRARY DESTINATION lib/lenswave)
