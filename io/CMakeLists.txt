# Plain image files to arrays and back: OpenEXR directly for .exr outputs,
# every other format through OpenImageIO in the module liblenswave_oiio.so,
# loaded on first use (io/image_backend.h), so that store commands never load
# OIIO; slice sources over images, stacks, NIfTI and raw volumes. io/ never
# includes store/: what a store is, is store/'s business.
add_library(lenswave_io STATIC
  image_backend.cpp
  image_band_writer.cpp
  image_io.cpp
  slice_source.cpp)
target_include_directories(lenswave_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_io PUBLIC lenswave_common PkgConfig::OPENEXR ${NIFTI_LIBRARIES} PRIVATE ${CMAKE_DL_LIBS})

# The OpenImageIO backend (and libtiff for GeoTIFF tags). Built beside the
# lenswave program (cli/) so that it is found next to the executable; the
# build-tree path is the fallback for tests and the viewer.
find_package(TIFF REQUIRED)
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
