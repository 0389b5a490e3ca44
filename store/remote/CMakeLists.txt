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

# libcurl's module (store/remote/curl_module.h).
lenswave_loadable_module(curl LOADER lenswave_store_remote SOURCES curl_http_client.cpp url.cpp
  LIBS CURL::libcurl Threads::Threads)
