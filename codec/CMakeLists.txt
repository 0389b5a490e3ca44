# Lossless entropy coding of coefficient tiles. Pure compute: arrays in,
# bytes out; no files, no GL.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(lenswave_codec STATIC
  coefficient_codec.cpp
  float_codec.cpp
  plane_coder.cpp
  rans.cpp)
target_include_directories(lenswave_codec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_codec PRIVATE PkgConfig::ZSTD)
