# Measurement tools whose results are recorded in the sources.
add_executable(measure_integer_exactness measure_integer_exactness.cpp)
target_link_libraries(measure_integer_exactness PRIVATE lenswave_wavelet)
