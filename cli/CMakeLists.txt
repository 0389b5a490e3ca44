# The lenswave command-line program: thin glue over io/ and wavelet/.
add_executable(lenswave
  main.cpp
  address_space_limit.cpp
  huge_page_heap.cpp
  arguments.cpp
  cmd_bench.cpp
  cmd_build.cpp
  cmd_build_task.cpp
  cmd_compress.cpp
  cmd_contours.cpp
  cmd_curve.cpp
  cmd_export.cpp
  cmd_filters.cpp
  cmd_info.cpp
  cmd_merge.cpp
  cmd_plan.cpp
  cmd_reconstruct.cpp
  cmd_roi.cpp
  cmd_verify.cpp
  cmd_tile.cpp
  cmd_view.cpp
  progress.cpp
  request_flags.cpp)
target_link_libraries(lenswave PRIVATE lenswave_pipeline lenswave_store_remote lenswave_tiling_files lenswave_curve_files CLI11::CLI11)
install(TARGETS lenswave RUNTIME DESTINATION bin)
