# Contour tiling (Meyers, Multiresolution Tiling): pure compute.
add_library(lenswave_tiling STATIC contour.cpp contour_wavelets.cpp greedy_tiling.cpp contour_pyramid.cpp multires_tiling.cpp iso_contour.cpp optimal_tiling.cpp polygon_cap.cpp resample.cpp single_wavelet_tiling.cpp)
target_include_directories(lenswave_tiling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_tiling PUBLIC lenswave_wavelet)

# Contour and mesh files (text, JSON; OBJ, PLY, STL): the tiling module's
# formats, apart from its compute core.
find_package(nlohmann_json CONFIG REQUIRED)
add_library(lenswave_tiling_files STATIC contour_io.cpp)
target_link_libraries(lenswave_tiling_files PUBLIC lenswave_tiling lenswave_common PRIVATE nlohmann_json::nlohmann_json)
