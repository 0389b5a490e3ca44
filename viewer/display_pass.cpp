#include "viewer/display_pass.h"

#include <stdexcept>
#include <string>

#include "viewer/shaders_embedded.h"

namespace lw::viewer {
namespace {

GLuint compile(GLenum type, const std::string& text) {
  const GLuint s = glCreateShader(type);
  const char* src = text.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string("display shader does not compile: ") + log);
  }
  return s;
}

}  // namespace

DisplayPass::~DisplayPass() {
  for (auto& [v, p] : programs_) glDeleteProgram(p.id);
  for (auto& [n, t] : colormaps_) glDeleteTextures(1, &t);
}

const DisplayPass::Program& DisplayPass::program(int variant) {
  auto it = programs_.find(variant);
  if (it != programs_.end()) return it->second;
  std::string defines = "#version 330 core\n";
  if (variant & 1) defines += "#define MODE_RGB\n";
  if (variant & 2) defines += "#define MODE_COLORMAP\n";
  if (variant & 4) defines += "#define GAMMA\n";
  const GLuint vs = compile(GL_VERTEX_SHADER, defines + k_display_vert_glsl);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, defines + k_display_frag_glsl);
  Program p;
  p.id = glCreateProgram();
  glAttachShader(p.id, vs);
  glAttachShader(p.id, fs);
  // ImGui's vertex array feeds these locations.
  glBindAttribLocation(p.id, attrib_position_, "Position");
  glBindAttribLocation(p.id, attrib_uv_, "UV");
  if (attrib_color_ >= 0) glBindAttribLocation(p.id, attrib_color_, "Color");
  glLinkProgram(p.id);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetProgramInfoLog(p.id, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("display shader does not link: ") + log);
  }
  p.proj = glGetUniformLocation(p.id, "ProjMtx");
  p.samples = glGetUniformLocation(p.id, "Samples");
  p.colormap = glGetUniformLocation(p.id, "Colormap");
  p.low = glGetUniformLocation(p.id, "Low");
  p.scale = glGetUniformLocation(p.id, "Scale");
  p.inv_gamma = glGetUniformLocation(p.id, "InvGamma");
  return programs_.emplace(variant, p).first->second;
}

GLuint DisplayPass::colormap_texture(const std::string& name) {
  auto it = colormaps_.find(name);
  if (it != colormaps_.end()) return it->second;
  const auto bytes = colormap_bytes(name);
  std::vector<unsigned char> rgba;
  for (const auto& c : bytes) rgba.insert(rgba.end(), {c[0], c[1], c[2], 255});
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, static_cast<GLsizei>(bytes.size()), 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return colormaps_.emplace(name, t).first->second;
}

void DisplayPass::draw(ImDrawList* dl, const GlImage& image, ImVec2 a, ImVec2 b, ImVec2 uv0, ImVec2 uv1) {
  if (!image.ready()) return;
  const DisplaySettings& d = image.settings();
  const bool rgb = image.shown_channel_count() == 3;
  const int variant = (rgb ? 1 : 0) | (!rgb && d.colormap != "gray" ? 2 : 0) | (d.gamma != 1 ? 4 : 0);
  draws_.push_back({this, variant, d.low, level_scale(d), 1.f / d.gamma, d.colormap});
  dl->AddCallback(on_draw, &draws_.back());
  dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(image.texture())), a, b, uv0, uv1);
  dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
}

void DisplayPass::on_draw(const ImDrawList*, const ImDrawCmd* cmd) {
  const Draw& d = *static_cast<const Draw*>(cmd->UserCallbackData);
  DisplayPass& pass = *d.pass;
  if (pass.attrib_position_ < 0) {
    // ImGui's program is current here (its render state is set up).
    GLint imgui = 0;
    glGetIntegerv(GL_CURRENT_PROGRAM, &imgui);
    pass.attrib_position_ = glGetAttribLocation(imgui, "Position");
    pass.attrib_uv_ = glGetAttribLocation(imgui, "UV");
    pass.attrib_color_ = glGetAttribLocation(imgui, "Color");
  }
  const Program& p = pass.program(d.variant);
  // ImGui's orthographic projection (imgui_impl_opengl3.cpp).
  const ImDrawData* dd = ImGui::GetDrawData();
  const float L = dd->DisplayPos.x, R = dd->DisplayPos.x + dd->DisplaySize.x;
  const float T = dd->DisplayPos.y, B = dd->DisplayPos.y + dd->DisplaySize.y;
  const float ortho[4][4] = {{2.f / (R - L), 0, 0, 0},
                             {0, 2.f / (T - B), 0, 0},
                             {0, 0, -1.f, 0},
                             {(R + L) / (L - R), (T + B) / (B - T), 0, 1.f}};
  glUseProgram(p.id);
  glUniformMatrix4fv(p.proj, 1, GL_FALSE, &ortho[0][0]);
  glUniform1i(p.samples, 0);
  glUniform1f(p.low, d.low);
  glUniform1f(p.scale, d.scale);
  glUniform1f(p.inv_gamma, d.inv_gamma);
  if (d.variant & 2) {
    glUniform1i(p.colormap, 1);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, pass.colormap_texture(d.colormap));
    glActiveTexture(GL_TEXTURE0);  // ImGui binds the image's texture to unit 0
  }
  glDisable(GL_BLEND);
}

}  // namespace lw::viewer
