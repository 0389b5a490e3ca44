# Pipelines: slice sources (io/) through the transform (wavelet/) into stores
# (store/) and back: build, reconstruct, compress, merge.
add_library(lenswave_pipeline STATIC
  slice_build.cpp
  store_build.cpp
  store_compress.cpp
  store_merge.cpp
  transform_file.cpp
  reconstruct.cpp
  reconstruct_bands.cpp
  transform_build.cpp
  export_zarr.cpp)
target_include_directories(lenswave_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(lenswave_pipeline PUBLIC lenswave_store lenswave_io lenswave_wavelet
                      PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
