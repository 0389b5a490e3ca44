# The pure-compute core: arrays in, arrays out. No GL, no image files.
add_library(lenswave_wavelet STATIC
  balanced_scheme.cpp
  balanced_transform.cpp
  band_norms.cpp
  color_transform.cpp
  compression.cpp
  dense_matrix.cpp
  dropped_energy_threshold.cpp
  extension.cpp
  filter_tables.cpp
  haar.cpp
  integer_exactness.cpp
  kth_largest.cpp
  laurent.cpp
  layout_rows.cpp
  layouts.cpp
  layout_streaming_decompose.cpp
  lifting_kernels.cpp
  lifting_scheme.cpp
  line_kernels.cpp
  parallel.cpp
  roi.cpp
  sizing.cpp
  streaming_decompose.cpp
  streaming_lifting.cpp
  depthwise_lifting.cpp)
target_include_directories(lenswave_wavelet PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_wavelet PUBLIC Threads::Threads)
