# Multiresolution curves (the primer, part 2): pure compute.
add_library(lenswave_curves STATIC bspline_wavelets.cpp closed_curve.cpp multires_curve.cpp)
target_include_directories(lenswave_curves PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_curves PUBLIC lenswave_tiling)

# Curve files (SVG, point text): the curves module's formats, apart from its compute core.
add_library(lenswave_curve_files STATIC curve_io.cpp)
target_link_libraries(lenswave_curve_files PUBLIC lenswave_curves lenswave_common)
