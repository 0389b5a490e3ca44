# The fuzz targets (fuzz_targets.h) as a library, linked into one libFuzzer
# program per target when LENSWAVE_FUZZ is on (clang; tools/fuzz.sh) and
# into the corpus/regression replay test of the ordinary builds.
add_library(lenswave_fuzz_targets STATIC fuzz_contours.cpp fuzz_codec.cpp fuzz_curve.cpp fuzz_image.cpp fuzz_input.cpp fuzz_store.cpp)
target_include_directories(lenswave_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_fuzz_targets PUBLIC lenswave_pipeline lenswave_codec lenswave_tiling_files lenswave_curve_files)

if(LENSWAVE_FUZZ)
  foreach(target store codec image contours curve)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE LENSWAVE_FUZZ_TARGET=fuzz_${target})
    target_link_libraries(fuzz_${target} PRIVATE lenswave_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(LENSWAVE_TESTS)
  add_executable(fuzz_regression_tests fuzz_regression_test.cpp)
  target_link_libraries(fuzz_regression_tests PRIVATE lenswave_fuzz_targets GTest::gtest_main)
  target_compile_definitions(fuzz_regression_tests PRIVATE LENSWAVE_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(fuzz_regression_tests DISCOVERY_TIMEOUT 60)
endif()
