# What every layer shares: the Image model and pixel types, georeferencing,
# atomic files, the IoError type, point text, OpenEXR's thread pool.
# Uses nothing of the project but wavelet/ (its thread count).
add_library(lenswave_common STATIC
  atomic_file.cpp
  exr_threads.cpp
  georef.cpp
  image.cpp
  point_text.cpp)
target_include_directories(lenswave_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_common PUBLIC PkgConfig::OPENEXR Threads::Threads lenswave_wavelet)
