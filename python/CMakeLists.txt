# The Python module `lenswave` (pybind11), thin glue over io/ and wavelet/
# like cli/. Built for Debian's /usr/bin/python3; tools/install_python.sh
# copies it into that interpreter's site directory.
set(LENSWAVE_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
set(Python_EXECUTABLE ${LENSWAVE_PYTHON_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# No LTO: the static libraries are not built for it, and it costs minutes of link.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(lenswave_python MODULE
  module.cpp
  array_slice_source.cpp
  numpy_image.cpp
  store_binding.cpp
  transform_binding.cpp)
set_target_properties(lenswave_python PROPERTIES OUTPUT_NAME lenswave LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(lenswave_python PRIVATE LENSWAVE_VERSION="${PROJECT_VERSION}")
target_link_libraries(lenswave_python PRIVATE lenswave_pipeline lenswave_store_remote ${CMAKE_DL_LIBS})
# lenswave.Coefficients is written in Python (coefficients.py) and embedded
# as text, so the module stays one extension file for install_python.sh.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/coefficients.py LENSWAVE_COEFFICIENTS_PY)
configure_file(coefficients_source.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/python/coefficients_source.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS coefficients.py)
target_include_directories(lenswave_python PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# Where `import lenswave` finds it: the interpreter's own site directory for
# local installs (Debian: /usr/local/lib/python3.X/dist-packages, not dpkg's).
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE LENSWAVE_PYTHON_SITE_DEFAULT OUTPUT_STRIP_TRAILING_WHITESPACE)
set(LENSWAVE_PYTHON_SITE ${LENSWAVE_PYTHON_SITE_DEFAULT} CACHE PATH "Where the module is installed")
install(TARGETS lenswave_python LIBRARY DESTINATION ${LENSWAVE_PYTHON_SITE} COMPONENT python)
# The OpenImageIO, GDAL, libpng and libcurl modules beside it: io/module_loader.cpp looks for
# them in the folder of the library holding io/'s code, here the extension's own.
install(TARGETS lenswave_oiio lenswave_gdal lenswave_png lenswave_curl LIBRARY DESTINATION ${LENSWAVE_PYTHON_SITE} COMPONENT python)

# The pure-Python submodules (lenswave.distributed): the folder lenswave/
# beside the extension, which module.cpp gives as the package's __path__.
set(LENSWAVE_PYTHON_SUBMODULES lenswave/distributed.py)
foreach(file ${LENSWAVE_PYTHON_SUBMODULES})
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
  install(FILES ${file} DESTINATION ${LENSWAVE_PYTHON_SITE}/lenswave COMPONENT python)
endforeach()

if(LENSWAVE_TESTS)
  # pytest against the module in this build folder (PYTHONPATH comes before
  # the installed copy) and this build's command line.
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
                   --ignore=${CMAKE_CURRENT_SOURCE_DIR}/tests/test_distributed.py)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:lenswave_python>;LENSWAVE_CLI=$<TARGET_FILE:lenswave>"
    TIMEOUT 1500)
  # lenswave.distributed on a Dask scheduler and two workers it starts on 127.0.0.1.
  add_test(NAME python_distributed
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_distributed.py)
  set_tests_properties(python_distributed PROPERTIES
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:lenswave_python>;LENSWAVE_CLI=$<TARGET_FILE:lenswave>"
    TIMEOUT 300)
endif()
