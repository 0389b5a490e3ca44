find_package(benchmark REQUIRED)
add_executable(transform_bench transform_bench.cpp)
target_link_libraries(transform_bench PRIVATE lenswave_wavelet benchmark::benchmark)

add_executable(make_big_image make_big_image.cpp)
target_link_libraries(make_big_image PRIVATE PkgConfig::OIIO)

# Meyers' Figures 8-10 as data: bench/tiling_figures.sh runs it and plots.
add_executable(tiling_figures tiling_figures.cpp)
target_link_libraries(tiling_figures PRIVATE lenswave_io lenswave_tiling)

# Multiresolution curves: linear-time decomposition.
add_executable(curve_bench curve_bench.cpp)
target_link_libraries(curve_bench PRIVATE lenswave_curves benchmark::benchmark)

# The codec: decode and encode MPix/s on 5/3 coefficients of a photograph.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
add_executable(codec_bench codec_bench.cpp)
target_link_libraries(codec_bench PRIVATE lenswave_codec benchmark::benchmark PkgConfig::OIIO)
target_compile_definitions(codec_bench PRIVATE LENSWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# codec_candidates IMAGE...: bytes and speed of this coder against zstd and JPEG-LS.
add_executable(codec_candidates codec_candidates.cpp)
target_link_libraries(codec_candidates PRIVATE lenswave_codec PkgConfig::OIIO PkgConfig::ZSTD)
pkg_check_modules(CHARLS IMPORTED_TARGET charls)  # optional: Debian libcharls-dev
if(CHARLS_FOUND)
  target_link_libraries(codec_candidates PRIVATE PkgConfig::CHARLS)
  target_compile_definitions(codec_candidates PRIVATE LENSWAVE_HAVE_CHARLS)
endif()

# codec_train_priors IMAGE... > counts.txt; then codec/tools/make_token_priors.py counts.txt.
add_executable(codec_train_priors ${PROJECT_SOURCE_DIR}/codec/tools/train_priors.cpp)
target_link_libraries(codec_train_priors PRIVATE lenswave_codec PkgConfig::OIIO)

# codec_store_bench STORE.lws...: the codec re-coding the tiles a store holds.
add_executable(codec_store_bench codec_store_bench.cpp)
target_link_libraries(codec_store_bench PRIVATE lenswave_codec lenswave_store)

# exr_output_compressions MOSAIC.ppm THREADS: time and size of each OpenEXR
# compression for `reconstruct -o x.exr`'s level 0 (why PIZ stays).
add_executable(exr_output_compressions exr_output_compressions.cpp)
target_link_libraries(exr_output_compressions PRIVATE PkgConfig::OPENEXR)
