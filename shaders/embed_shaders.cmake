# Writes the GLSL files given in SHADERS ('|'-separated) into one C++ header (OUT) as raw
# string literals, so lenswave-view carries its shaders and does not depend
# on the working directory. Run at build time (cmake -P) whenever a shader
# changes: see viewer/CMakeLists.txt.
set(text "// Generated from shaders/*.glsl by shaders/embed_shaders.cmake; do not edit.\n#pragma once\n\n")
string(REPLACE "|" ";" SHADERS "${SHADERS}")
foreach(path ${SHADERS})
  get_filename_component(name ${path} NAME)
  string(REGEX REPLACE "[^A-Za-z0-9]" "_" var ${name})
  file(READ ${path} body)
  string(APPEND text "inline constexpr const char* k_${var} = R\"glsl(${body})glsl\";\n\n")
endforeach()
file(WRITE ${OUT}.tmp "${text}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
