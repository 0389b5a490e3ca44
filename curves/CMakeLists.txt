# Multiresolution curves (the primer, part 2): pure compute.
add_library(lenswave_curves STATIC bspline_wavelets.cpp closed_curve.cpp multires_curve.cpp)
target_include_directories(lenswave_curves PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_curves PUBLIC lenswave_tiling)
