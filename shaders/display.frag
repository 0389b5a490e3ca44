#version 330 core
// Samples (in the input's units) to screen colours: window/level, gamma,
// then a colormap for one channel or the channels as RGB. The CPU twin is
// viewer/display_mapping.cpp; keep them the same.
uniform sampler2D samples;  // R32F or RGB32F, one texel per sample
uniform sampler2D lut;      // 256 x 1 RGBA8 colormap
uniform int channels;
uniform float low;
uniform float high;
uniform float gamma;
out vec4 color;

float normalized(float v) {
  float span = high - low;
  float t = span != 0.0 ? (v - low) / span : 0.0;
  t = clamp(t, 0.0, 1.0);
  return gamma == 1.0 ? t : pow(t, 1.0 / gamma);
}

void main() {
  vec4 s = texelFetch(samples, ivec2(gl_FragCoord.xy), 0);
  if (channels == 1) {
    int i = clamp(int(normalized(s.r) * 255.0 + 0.5), 0, 255);
    color = vec4(texelFetch(lut, ivec2(i, 0), 0).rgb, 1.0);
  } else {
    color = vec4(normalized(s.r), normalized(s.g), normalized(s.b), 1.0);
  }
}
