find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per module, mirroring the source tree.
add_executable(wavelet_tests
  wavelet/balanced_scheme_test.cpp
  wavelet/balanced_transform_test.cpp
  wavelet/band_norm_rows_test.cpp
  wavelet/color_transform_test.cpp
  wavelet/compression_test.cpp
  wavelet/depthwise_lifting_test.cpp
  wavelet/dropped_energy_threshold_test.cpp
  wavelet/extension_test.cpp
  wavelet/filter_set_test.cpp
  wavelet/haar_test.cpp
  wavelet/integer_exactness_test.cpp
  wavelet/kth_largest_test.cpp
  wavelet/layout_rows_test.cpp
  wavelet/layouts_test.cpp
  wavelet/layout_streaming_decompose_test.cpp
  wavelet/lifting_test.cpp
  wavelet/parallel_test.cpp
  wavelet/roi_test.cpp
  wavelet/sizing_test.cpp
  wavelet/streaming_decompose_test.cpp)
target_link_libraries(wavelet_tests PRIVATE lenswave_wavelet GTest::gtest_main)
gtest_discover_tests(wavelet_tests DISCOVERY_TIMEOUT 60)

add_executable(codec_tests codec/coefficient_codec_test.cpp codec/plane_coder_test.cpp codec/reference_plane_decoder.cpp)
target_link_libraries(codec_tests PRIVATE lenswave_codec GTest::gtest_main)
target_compile_definitions(codec_tests PRIVATE LENSWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(codec_tests DISCOVERY_TIMEOUT 60)

add_executable(tiling_tests tiling/contour_io_test.cpp tiling/contour_wavelets_test.cpp tiling/iso_contour_test.cpp
  tiling/polygon_cap_test.cpp tiling/tiling_test.cpp)
target_link_libraries(tiling_tests PRIVATE lenswave_tiling_files GTest::gtest_main)
gtest_discover_tests(tiling_tests DISCOVERY_TIMEOUT 60)

add_executable(common_tests common/atomic_file_test.cpp common/georef_test.cpp)
target_link_libraries(common_tests PRIVATE lenswave_store GTest::gtest_main)
gtest_discover_tests(common_tests DISCOVERY_TIMEOUT 60)

find_package(TIFF REQUIRED)  # the TIFF tests read tags back with libtiff
add_executable(io_tests io/image_io_test.cpp io/slice_source_test.cpp io/image_band_writer_test.cpp
  io/gdal_slice_source_test.cpp io/png_reader_test.cpp io/pnm_reader_test.cpp io/tiff_reader_test.cpp io/tiff_row_sink_test.cpp)
find_package(ZLIB REQUIRED)  # png_reader_test writes PNG files byte by byte
target_link_libraries(io_tests PRIVATE lenswave_io TIFF::TIFF ZLIB::ZLIB GTest::gtest_main)
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60)

add_executable(store_tests store/byte_source_test.cpp store/store_test.cpp store/tile_cache_test.cpp store/lws/lws_store_test.cpp
  store/lws/container_test.cpp store/lws/tile_order_test.cpp store/lws/lws_header_test.cpp)
target_link_libraries(store_tests PRIVATE lenswave_pipeline GTest::gtest_main)
target_compile_definitions(store_tests PRIVATE LENSWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(store_tests DISCOVERY_TIMEOUT 60)

add_executable(pipeline_tests pipeline/store_build_test.cpp pipeline/transform_file_test.cpp
  pipeline/reconstruct_test.cpp pipeline/context_tiles_test.cpp pipeline/reconstruct_bands_test.cpp
  pipeline/export_zarr_test.cpp pipeline/store_compress_test.cpp pipeline/roi_keep_bands_test.cpp
  pipeline/depthwise_build_test.cpp pipeline/store_verify_test.cpp)
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(pipeline_tests PRIVATE lenswave_pipeline nlohmann_json::nlohmann_json GTest::gtest_main)
# export_zarr_test reads its exports back with tests/pipeline/read_ome_zarr.py.
target_compile_definitions(pipeline_tests PRIVATE LENSWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(pipeline_tests DISCOVERY_TIMEOUT 60)

add_executable(build_plan_tests pipeline/build_plan_test.cpp pipeline/streaming_tile_order_test.cpp)
target_link_libraries(build_plan_tests PRIVATE lenswave_pipeline GTest::gtest_main)
gtest_discover_tests(build_plan_tests DISCOVERY_TIMEOUT 60)

# The real command, run as a user would.
add_executable(cli_tests cli/lenswave_cli_test.cpp cli/lenswave_images_test.cpp cli/cmd_tile_test.cpp
  cli/bounded_memory_test.cpp cli/deterministic_store_test.cpp cli/cmd_plan_test.cpp cli/cmd_export_test.cpp
  cli/gdal_build_test.cpp)
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(cli_tests PRIVATE lenswave_pipeline lenswave_curve_files GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE LENSWAVE_BIN="$<TARGET_FILE:lenswave>" LENSWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests lenswave)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

if(LENSWAVE_VIEWER)
  # The viewer in a real window under xvfb-run (Mesa llvmpipe).
  add_executable(viewer_tests viewer/viewer_test.cpp viewer/session_test.cpp viewer/display_mapping_test.cpp
    viewer/layout_test.cpp viewer/lru_cache_test.cpp viewer/scale_bar_test.cpp viewer/view_mapping_test.cpp
    viewer/window_ops_test.cpp viewer/context_levels_test.cpp viewer/url_display_test.cpp
    viewer/reconstruction_service_test.cpp)
  target_link_libraries(viewer_tests PRIVATE lenswave_viewer_core GTest::gtest_main)
  target_compile_definitions(viewer_tests PRIVATE LENSWAVE_BIN="$<TARGET_FILE:lenswave>"
                             LENSWAVE_VIEW_BIN="$<TARGET_FILE:lenswave-view>" LENSWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(viewer_tests lenswave lenswave-view)
  gtest_discover_tests(viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
endif()

add_executable(curves_tests curves/bspline_wavelets_test.cpp curves/closed_curve_test.cpp curves/curve_io_test.cpp
  curves/multires_curve_test.cpp)
target_link_libraries(curves_tests PRIVATE lenswave_curve_files GTest::gtest_main)
gtest_discover_tests(curves_tests DISCOVERY_TIMEOUT 60)

# Fuzz targets: their corpora and found crashes replayed (tests/fuzz/).
add_subdirectory(fuzz)

# Stores over HTTP(S) and S3, against a real nginx on 127.0.0.1 (the test
# starts it: tests/store/remote/nginx_fixture.h). One ctest each, not one per
# test: a process makes its server, CA and stores once for all its tests.
find_package(OpenSSL REQUIRED)
add_executable(store_remote_tests store/remote/url_test.cpp store/remote/read_planner_test.cpp
  store/remote/http_byte_source_test.cpp store/remote/s3_sigv4_test.cpp store/remote/nginx_fixture.cpp)
target_link_libraries(store_remote_tests PRIVATE lenswave_pipeline lenswave_store_remote OpenSSL::Crypto GTest::gtest_main)
add_test(NAME store_remote_tests COMMAND store_remote_tests)
add_executable(store_remote_cli_tests store/remote/remote_cli_test.cpp store/remote/nginx_fixture.cpp)
target_link_libraries(store_remote_cli_tests PRIVATE lenswave_pipeline GTest::gtest_main)
target_compile_definitions(store_remote_cli_tests PRIVATE LENSWAVE_BIN="$<TARGET_FILE:lenswave>")
add_dependencies(store_remote_cli_tests lenswave)
add_test(NAME store_remote_cli_tests COMMAND store_remote_cli_tests)

# Slurm (and, in python/, Dask) engines with daemons of their own.
add_subdirectory(engines)
