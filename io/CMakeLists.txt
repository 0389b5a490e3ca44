# Files to arrays and back: OpenImageIO for images, OpenEXR for transforms.
add_library(lenswave_io STATIC
  atomic_file.cpp
  compact_store.cpp
  container.cpp
  contour_io.cpp
  curve_io.cpp
  image.cpp
  image_io.cpp
  point_text.cpp
  slice_source.cpp
  store_build.cpp
  store_compress.cpp
  exr_header_check.cpp
  store_format.cpp
  store_merge.cpp
  store_reader.cpp
  store_writer.cpp
  tile_cache.cpp
  transform_file.cpp
  transform_jobs.cpp)
target_include_directories(lenswave_io PUBLIC ${PROJECT_SOURCE_DIR})
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(lenswave_io PUBLIC lenswave_wavelet lenswave_codec lenswave_tiling lenswave_curves PkgConfig::OIIO PkgConfig::OPENEXR ${NIFTI_LIBRARIES}
                      PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(lenswave_io PRIVATE ZLIB::ZLIB)
