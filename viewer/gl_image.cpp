#include "viewer/gl_image.h"

#include <stdexcept>
#include <vector>

#include "viewer_shaders.h"  // generated from shaders/ by CMake

namespace lw::viewer {
namespace {

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader does not compile: ") + log);
  }
  return s;
}

bool same(const DisplaySettings& a, const DisplaySettings& b) {
  return a.low == b.low && a.high == b.high && a.gamma == b.gamma && a.colormap == b.colormap;
}

}  // namespace

DisplayPass::DisplayPass() {
  const GLuint vs = compile(GL_VERTEX_SHADER, kDisplayVert), fs = compile(GL_FRAGMENT_SHADER, kDisplayFrag);
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("display shader does not link");
  glGenVertexArrays(1, &vao_);
  glGenTextures(1, &lut_);
}

DisplayPass::~DisplayPass() {
  glDeleteProgram(program_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteTextures(1, &lut_);
}

void DisplayPass::run(GLuint samples, int channels, int width, int height, const DisplaySettings& d, GLuint fbo) {
  if (d.colormap != lut_name_) {
    std::vector<unsigned char> rgba(256 * 4);
    const auto table = colormap_table(d.colormap);
    for (int i = 0; i < 256; ++i) {
      for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = static_cast<unsigned char>(table[i][c] * 255.f + 0.5f);
      rgba[i * 4 + 3] = 255;
    }
    glBindTexture(GL_TEXTURE_2D, lut_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    lut_name_ = d.colormap;
  }
  GLint prev_fbo, viewport[4];
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
  glGetIntegerv(GL_VIEWPORT, viewport);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, width, height);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glUseProgram(program_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, samples);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, lut_);
  glUniform1i(glGetUniformLocation(program_, "samples"), 0);
  glUniform1i(glGetUniformLocation(program_, "lut"), 1);
  glUniform1i(glGetUniformLocation(program_, "channels"), channels);
  glUniform1f(glGetUniformLocation(program_, "low"), d.low);
  glUniform1f(glGetUniformLocation(program_, "high"), d.high);
  glUniform1f(glGetUniformLocation(program_, "gamma"), d.gamma);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glActiveTexture(GL_TEXTURE0);
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(prev_fbo));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
}

GlImage::~GlImage() {
  if (samples_) glDeleteTextures(1, &samples_);
  if (display_) glDeleteTextures(1, &display_);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
}

void GlImage::update(const std::shared_ptr<const ViewImage>& image, const DisplaySettings& d, DisplayPass& pass) {
  const bool new_data = image && image != source_;
  if (!new_data && (!source_ || same(d, shown_))) return;
  if (new_data) {
    source_ = image;
    if (!samples_) {
      glGenTextures(1, &samples_);
      glGenTextures(1, &display_);
      glGenFramebuffers(1, &fbo_);
    }
    glBindTexture(GL_TEXTURE_2D, samples_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const bool rgb = image->channels >= 3;
    glTexImage2D(GL_TEXTURE_2D, 0, rgb ? GL_RGB32F : GL_R32F, image->width, image->height, 0, rgb ? GL_RGB : GL_RED,
                 GL_FLOAT, image->data.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    if (image->width != w_ || image->height != h_) {
      w_ = image->width;
      h_ = image->height;
      glBindTexture(GL_TEXTURE_2D, display_);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w_, h_, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, display_, 0);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
  }
  pass.run(samples_, source_->channels >= 3 ? 3 : 1, w_, h_, d, fbo_);
  shown_ = d;
}

}  // namespace lw::viewer
