# The lenswave command-line program: thin glue over io/ and wavelet/.
add_executable(lenswave
  main.cpp
  huge_page_heap.cpp
  arguments.cpp
  cmd_bench.cpp
  cmd_build.cpp
  cmd_compress.cpp
  cmd_contours.cpp
  cmd_curve.cpp
  cmd_export.cpp
  cmd_filters.cpp
  cmd_info.cpp
  cmd_merge.cpp
  cmd_reconstruct.cpp
  cmd_roi.cpp
  cmd_verify.cpp
  cmd_tile.cpp
  cmd_view.cpp
  progress.cpp)
target_link_libraries(lenswave PRIVATE lenswave_pipeline lenswave_tiling_files lenswave_curve_files CLI11::CLI11)
install(TARGETS lenswave RUNTIME DESTINATION bin)
