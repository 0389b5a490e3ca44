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
