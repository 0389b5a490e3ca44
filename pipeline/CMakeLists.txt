# Pipelines: slice sources (io/) through the transform (wavelet/) into stores
# (store/) and back: build, reconstruct, compress, merge; exports other tools
# read (export_cog: Cloud Optimized GeoTIFF through io/gdal_io.h; export_zarr:
# OME-Zarr).
add_library(lenswave_pipeline STATIC
  build_plan.cpp
  build_task.cpp
  depthwise_build.cpp
  slice_build.cpp
  store_build.cpp
  store_compress.cpp
  store_merge.cpp
  streaming_tile_order.cpp
  store_verify.cpp
  transform_file.cpp
  reconstruct.cpp
  reconstruct_bands.cpp
  roi_keep_bands.cpp
  context_tiles.cpp
  transform_build.cpp
  export_cog.cpp
  export_zarr.cpp)
target_include_directories(lenswave_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(lenswave_pipeline PUBLIC lenswave_store lenswave_io lenswave_wavelet
                      PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
