# The store: the only code that knows a file is a store (store/README.md).
add_library(lenswave_store STATIC
  byte_source.cpp
  part_header.cpp
  store.cpp
  store_reader.cpp
  tile_cache.cpp
  tile_part.cpp
  exr/exr_header.cpp
  exr/exr_header_check.cpp
  exr/exr_store_reader.cpp
  exr/exr_store_writer.cpp
  exr/exr_stream.cpp
  exr/exr_tile_part.cpp
  lws/container.cpp
  lws/tile_order.cpp
  lws/lws_header.cpp
  lws/lws_store.cpp
  lws/depthwise_tiles.cpp)
target_include_directories(lenswave_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lenswave_store PUBLIC lenswave_common lenswave_wavelet lenswave_codec PkgConfig::OPENEXR
                      PRIVATE ZLIB::ZLIB lenswave_store_remote)
add_subdirectory(remote)
# HttpByteSource derives from ByteSource (byte_source.cpp): the two static
# libraries need each other.
target_link_libraries(lenswave_store_remote PUBLIC lenswave_store)
