cmake_minimum_required(VERSION 3.18)
project(lenswave VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(LENSWAVE_NATIVE "Optimise for the CPU of the build machine" ON)
option(LENSWAVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LENSWAVE_TESTS "Build the tests" ON)
option(LENSWAVE_BENCH "Build the Google Benchmark programs" ON)
# libFuzzer programs (clang only; tools/fuzz.sh): every library instrumented.
option(LENSWAVE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
# The Python module (python/). Not with the sanitizers: an ASan library
# loaded into a plain /usr/bin/python3 needs LD_PRELOAD games.
option(LENSWAVE_PYTHON "Build the Python module lenswave (pybind11)" ON)
if(LENSWAVE_SANITIZE)
  set(LENSWAVE_PYTHON OFF)
endif()
if(LENSWAVE_PYTHON)
  # The module links the same static libraries as the CLI into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # ...without the cost of PIC: our functions are never interposed.
  add_compile_options(-fno-semantic-interposition)
endif()

add_compile_options(-Wall -Wextra)
if(LENSWAVE_NATIVE)
  add_compile_options(-march=native)
endif()
if(LENSWAVE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LENSWAVE_SANITIZE)
  # Tests that bound a child with RLIMIT_AS skip under ASan (tests/test_util.h).
  add_compile_definitions(LENSWAVE_SANITIZED)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's OpenImageIO CMake config names /usr/include/opencv4 even without
# OpenCV installed; its pkg-config file does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
find_package(CLI11 CONFIG REQUIRED)
# NIfTI (Debian libnifti2-dev + libniftiio-dev): plain libraries, its CMake
# config names tools Debian does not ship.
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
find_package(ZLIB REQUIRED)
set(NIFTI_LIBRARIES ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY} ZLIB::ZLIB)
include_directories(SYSTEM ${NIFTI_INCLUDE_DIR})

# A library loaded on first use (io/module_loader.h), liblenswave_NAME.so:
# built beside the lenswave program (cli/) so that it is found next to the
# executable, exporting only what NAME_module.map lists; LOADER, the library
# that loads it, gets its build-tree path as the fallback for tests and
# Python (LENSWAVE_<NAME>_MODULE_BUILD_PATH) and is built after it.
function(lenswave_loadable_module name)
  cmake_parse_arguments(M "" "LOADER" "SOURCES;LIBS" ${ARGN})
  set(t lenswave_${name})
  set(map ${CMAKE_CURRENT_SOURCE_DIR}/${name}_module.map)
  add_library(${t} MODULE ${M_SOURCES})
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${t} PRIVATE ${M_LIBS})
  set_target_properties(${t} PROPERTIES OUTPUT_NAME ${t} PREFIX "lib"
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cli CXX_VISIBILITY_PRESET hidden)
  target_link_options(${t} PRIVATE -Wl,--version-script=${map})
  set_property(TARGET ${t} APPEND PROPERTY LINK_DEPENDS ${map})
  string(TOUPPER ${name} upper)
  target_compile_definitions(${M_LOADER} PRIVATE LENSWAVE_${upper}_MODULE_BUILD_PATH="$<TARGET_FILE:${t}>")
  add_dependencies(${M_LOADER} ${t})
  install(TARGETS ${t} LIBRARY DESTINATION lib/lenswave)
endfunction()

add_subdirectory(wavelet)
add_subdirectory(codec)
add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(store)
add_subdirectory(pipeline)
add_subdirectory(tiling)
add_subdirectory(curves)
# Deterministic stores: the float path (samples -> transform -> coded bytes)
# must round the same on every CPU, so no fused multiply-add where
# -march=native offers one (GCC contracts across expressions by default in
# C++, clang within them). Only these libraries do coefficient arithmetic.
foreach(float_path lenswave_wavelet lenswave_codec lenswave_io lenswave_pipeline)
  target_compile_options(${float_path} PRIVATE -ffp-contract=off)
endforeach()
add_subdirectory(cli)
add_subdirectory(tools)
option(LENSWAVE_VIEWER "Build the viewer (needs GLFW, ImGui, OpenGL)" ON)
if(LENSWAVE_VIEWER)
  add_subdirectory(viewer)
endif()
if(LENSWAVE_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(LENSWAVE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(LENSWAVE_BENCH)
  add_subdirectory(bench)
endif()
if(LENSWAVE_PYTHON)
  add_subdirectory(python)
endif()
