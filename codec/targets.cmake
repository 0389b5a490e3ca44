# The codec's test and benchmark programs. Included from the top-level
# CMakeLists.txt after add_subdirectory(codec), so paths are from the project
# root. find_package results of tests/ and bench/ are scoped to those
# folders, hence the (cheap, repeatable) look-ups here.
if(NOT DEFINED LENSWAVE_TESTS OR LENSWAVE_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(codec_tests ${PROJECT_SOURCE_DIR}/tests/codec/coefficient_codec_test.cpp)
  target_link_libraries(codec_tests PRIVATE lenswave_codec GTest::gtest_main)
  gtest_discover_tests(codec_tests DISCOVERY_TIMEOUT 60)
endif()

if(NOT DEFINED LENSWAVE_BENCH OR LENSWAVE_BENCH)
  find_package(benchmark REQUIRED)
  if(NOT TARGET PkgConfig::OIIO)
    pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
  endif()
  if(NOT TARGET PkgConfig::ZSTD)
    pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
  endif()
  # Google Benchmark: decode and encode MPix/s on 5/3 coefficients of a photograph.
  add_executable(codec_bench ${PROJECT_SOURCE_DIR}/bench/codec_bench.cpp)
  target_link_libraries(codec_bench PRIVATE lenswave_codec benchmark::benchmark PkgConfig::OIIO)
  target_compile_definitions(codec_bench PRIVATE LENSWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # codec_candidates IMAGE...: bytes and speed of this coder against zstd and JPEG-LS.
  add_executable(codec_candidates ${PROJECT_SOURCE_DIR}/bench/codec_candidates.cpp)
  target_link_libraries(codec_candidates PRIVATE lenswave_codec PkgConfig::OIIO PkgConfig::ZSTD)
  pkg_check_modules(CHARLS IMPORTED_TARGET charls)  # optional: Debian libcharls-dev
  if(CHARLS_FOUND)
    target_link_libraries(codec_candidates PRIVATE PkgConfig::CHARLS)
    target_compile_definitions(codec_candidates PRIVATE LENSWAVE_HAVE_CHARLS)
  endif()
endif()

if(NOT DEFINED LENSWAVE_BENCH OR LENSWAVE_BENCH)
  # codec_train_priors IMAGE... > counts.txt; then codec/tools/make_token_priors.py counts.txt.
  add_executable(codec_train_priors ${PROJECT_SOURCE_DIR}/codec/tools/train_priors.cpp)
  target_link_libraries(codec_train_priors PRIVATE lenswave_codec PkgConfig::OIIO)
endif()
