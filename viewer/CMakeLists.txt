# lenswave-view: GLFW window, OpenGL 3.3 core, Dear ImGui panels. Displays
# and interacts only; stores are read through store/ and reconstructed
# through pipeline/.
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(OpenGL REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

# Debian ships the ImGui core as a static library and the backends as sources.
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)

# Everything without GL: tested on its own (tests/viewer).
add_library(lenswave_viewer_core STATIC context_levels.cpp display_mapping.cpp layout.cpp reconstruction_service.cpp scale_bar.cpp url_display.cpp
  session.cpp view_mapping.cpp window_ops.cpp)
target_link_libraries(lenswave_viewer_core PUBLIC lenswave_pipeline nlohmann_json::nlohmann_json)

# The display pass's GLSL (shaders/), embedded into a header at build time.
set(LENSWAVE_SHADERS ${PROJECT_SOURCE_DIR}/shaders/display.vert.glsl ${PROJECT_SOURCE_DIR}/shaders/display.frag.glsl)
set(LENSWAVE_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/viewer/shaders_embedded.h)
string(REPLACE ";" "|" LENSWAVE_SHADER_LIST "${LENSWAVE_SHADERS}")  # one shell word
add_custom_command(OUTPUT ${LENSWAVE_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} "-DSHADERS=${LENSWAVE_SHADER_LIST}" -DOUT=${LENSWAVE_SHADER_HEADER}
          -P ${PROJECT_SOURCE_DIR}/shaders/embed_shaders.cmake
  DEPENDS ${LENSWAVE_SHADERS} ${PROJECT_SOURCE_DIR}/shaders/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl" VERBATIM)

add_executable(lenswave-view
  main.cpp
  display_pass.cpp
  gl_image.cpp
  ${LENSWAVE_SHADER_HEADER}
  platform.cpp
  scripted_modes.cpp
  viewer_app.cpp
  closeups_panel.cpp
  context_panel.cpp
  controls_panel.cpp
  help_panel.cpp
  readout.cpp
  ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(lenswave-view PRIVATE ${CMAKE_CURRENT_BINARY_DIR} /usr/include/imgui /usr/include/imgui/backends)
target_link_libraries(lenswave-view PRIVATE lenswave_viewer_core PkgConfig::IMGUI PkgConfig::GLFW OpenGL::GL CLI11::CLI11)
