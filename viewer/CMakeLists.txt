# lenswave-view: GLFW window, OpenGL 3.3 core, Dear ImGui panels. Displays
# and interacts only; reconstruction goes through io/ and wavelet/.
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(OpenGL REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

# Debian ships the ImGui core as a static library and the backends as sources.
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)

# The GLSL in shaders/ becomes string constants of a generated header.
set(SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/viewer_shaders.h)
file(READ ${PROJECT_SOURCE_DIR}/shaders/display.vert DISPLAY_VERT)
file(READ ${PROJECT_SOURCE_DIR}/shaders/display.frag DISPLAY_FRAG)
file(WRITE ${SHADER_HEADER}.tmp "// Generated from shaders/ by viewer/CMakeLists.txt\n#pragma once\n"
     "static const char* kDisplayVert = R\"GLSL(${DISPLAY_VERT})GLSL\";\n"
     "static const char* kDisplayFrag = R\"GLSL(${DISPLAY_FRAG})GLSL\";\n")
configure_file(${SHADER_HEADER}.tmp ${SHADER_HEADER} COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/shaders/display.vert ${PROJECT_SOURCE_DIR}/shaders/display.frag)

add_library(lenswave_viewer_core STATIC display_mapping.cpp reconstruction_service.cpp session.cpp)
target_link_libraries(lenswave_viewer_core PUBLIC lenswave_io nlohmann_json::nlohmann_json)

add_executable(lenswave-view
  main.cpp
  gl_image.cpp
  viewer_app.cpp
  ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(lenswave-view PRIVATE ${CMAKE_CURRENT_BINARY_DIR} /usr/include/imgui /usr/include/imgui/backends)
target_link_libraries(lenswave-view PRIVATE lenswave_viewer_core PkgConfig::IMGUI PkgConfig::GLFW OpenGL::GL CLI11::CLI11)
