#include "viewer/gl_image.h"

namespace lw::viewer {
namespace {

bool same(const DisplaySettings& a, const DisplaySettings& b) {
  return a.low == b.low && a.high == b.high && a.gamma == b.gamma && a.colormap == b.colormap && a.linear == b.linear;
}

}  // namespace

GlImage::~GlImage() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void GlImage::update(const std::shared_ptr<const ViewImage>& image, const DisplaySettings& d) {
  const bool new_data = image && image != source_;
  if (!new_data && (!source_ || same(d, shown_))) return;
  if (new_data) source_ = image;
  const ViewImage& s = *source_;
  rgba_.resize(static_cast<size_t>(s.width) * s.height * 4);
  map_to_rgba(s.data.data(), s.channels, static_cast<size_t>(s.width) * s.height, d, rgba_.data());
  if (!texture_) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (s.width == w_ && s.height == h_) {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
  } else {
    w_ = s.width;
    h_ = s.height;
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w_, h_, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  // Minified (a close-up in a small cell): always linear. Magnified: the
  // chosen display interpolation.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, d.linear ? GL_LINEAR : GL_NEAREST);
  shown_ = d;
}

void GlImage::draw(ImDrawList* dl, ImVec2 a, ImVec2 b, ImVec2 uv0, ImVec2 uv1) const {
  if (!ready()) return;
  // Drawn without blending: the texture is opaque (alpha 255, white vertex
  // colour), so the pixels are the same, and llvmpipe shades opaque
  // fragments without reading the framebuffer back.
  dl->AddCallback([](const ImDrawList*, const ImDrawCmd*) { glDisable(GL_BLEND); }, nullptr);
  dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture_)), a, b, uv0, uv1);
  dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
}

}  // namespace lw::viewer
