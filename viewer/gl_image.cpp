#include "viewer/gl_image.h"

namespace lw::viewer {

GlImage::~GlImage() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void GlImage::update(const std::shared_ptr<const ViewImage>& image, const DisplaySettings& d) {
  const bool new_data = image && image != source_;
  if (new_data) source_ = image;
  if (!source_) return;
  shown_ = d;
  const ViewImage& s = *source_;
  std::vector<int> channels = shown_channels(d, s.channels);
  if (!new_data && channels == channels_ && d.linear == linear_) return;
  if (!texture_) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  if (new_data || channels != channels_) {
    // The samples as they are when the texture holds every channel in order
    // (one-channel or RGB data), else the shown channels gathered.
    const size_t px = static_cast<size_t>(s.width) * s.height;
    const bool as_is = static_cast<int>(channels.size()) == s.channels &&
                       (channels.size() == 1 ? channels[0] == 0 : channels == std::vector<int>{0, 1, 2});
    const float* data = s.data.data();
    if (!as_is) {
      gathered_.resize(px * channels.size());
      for (size_t k = 0; k < px; ++k)
        for (size_t c = 0; c < channels.size(); ++c) gathered_[k * channels.size() + c] = s.data[k * s.channels + channels[c]];
      data = gathered_.data();
    }
    const int n = static_cast<int>(channels.size());
    const GLenum format = n == 1 ? GL_RED : GL_RGB;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    if (s.width == w_ && s.height == h_ && n == texture_channels_) {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w_, h_, format, GL_FLOAT, data);
    } else {
      w_ = s.width;
      h_ = s.height;
      texture_channels_ = n;
      glTexImage2D(GL_TEXTURE_2D, 0, n == 1 ? GL_R32F : GL_RGB32F, w_, h_, 0, format, GL_FLOAT, data);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    channels_ = std::move(channels);
  }
  // Minified (a close-up in a small cell): always linear. Magnified: the
  // chosen display interpolation, on the raw values.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, d.linear ? GL_LINEAR : GL_NEAREST);
  linear_ = d.linear;
}

}  // namespace lw::viewer
