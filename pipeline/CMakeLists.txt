# Pipelines: slice sources (io/) through the transform (wavelet/) into stores
# (store/) and back: build, reconstruct, compress, merge; exports other tools
# read (export_cog: Cloud Optimized GeoTIFF through io/gdal_io.h).
add_library(lenswave_pipeline STATIC
  build_plan.cpp
  build_task.cpp
  slice_build.cpp
  store_build.cpp
  store_compress.cpp
  store_merge.cpp
  store_verify.cpp
  transform_file.cpp
  reconstruct.cpp
  reconstruct_bands.cpp
  context_tiles.cpp
  transform_build.cpp
  export_cog.cpp)
target_include_directories(lenswave_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(lenswave_pipeline PUBLIC lenswave_store lenswave_io lenswave_wavelet PRIVATE nlohmann_json::nlohmann_json)
# OME-Zarr export (pipeline/export_zarr.h) where its implementation is in the
# tree (the zarrpy branch); `lenswave export x.zarr` says so where it is not.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/export_zarr.cpp)
  target_sources(lenswave_pipeline PRIVATE export_zarr.cpp)
  target_compile_definitions(lenswave_pipeline PUBLIC LENSWAVE_ZARR_EXPORT=1)
endif()
