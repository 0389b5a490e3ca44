# Stores behind URLs (http, https, s3): libcurl, kept out of the pure core.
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
target_link_libraries(lenswave_store_remote PUBLIC lenswave_common PRIVATE CURL::libcurl Threads::Threads)
