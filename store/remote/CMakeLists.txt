# Stores behind URLs (http, https, s3). libcurl is kept out of the program:
# it lives in the module liblenswave_curl.so (curl_http_client.cpp), loaded
# on the first request (store/remote/curl_module.h), as io/ loads OpenImageIO
# and GDAL; the static library holds what needs no libcurl.
find_package(CURL REQUIRED)
add_library(lenswave_store_remote STATIC
  fetched_cache.cpp
  http_byte_source.cpp
  http_client.cpp
  read_planner.cpp
  remote_counters.cpp
  request_options.cpp
  s3_location.cpp
  url.cpp)
target_include_directories(lenswave_store_remote PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_store_remote PUBLIC lenswave_common PRIVATE lenswave_io Threads::Threads)

# Built beside the lenswave program (cli/) so that it is found next to the
# executable; the build-tree path is the fallback for tests and Python.
add_library(lenswave_curl MODULE curl_http_client.cpp url.cpp)
target_include_directories(lenswave_curl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_curl PRIVATE CURL::libcurl Threads::Threads)
set_target_properties(lenswave_curl PROPERTIES OUTPUT_NAME lenswave_curl PREFIX "lib"
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cli CXX_VISIBILITY_PRESET hidden)
target_link_options(lenswave_curl PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/curl_module.map)
set_property(TARGET lenswave_curl APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/curl_module.map)
target_compile_definitions(lenswave_store_remote PRIVATE LENSWAVE_CURL_MODULE_BUILD_PATH="$<TARGET_FILE:lenswave_curl>")
add_dependencies(lenswave_store_remote lenswave_curl)
install(TARGETS lenswave_curl LIBRARY DESTINATION lib/lenswave)
