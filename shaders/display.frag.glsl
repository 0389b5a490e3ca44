// Display pass, fragment stage: raw sample values (a float texture of the
// shown channel, or of the three channels shown as RGB) through contrast
// limits, gamma and a colormap, per screen pixel. Nearest or linear is the
// sampler's filter on the raw values (linear blends values, then maps them).
// The same arithmetic as display_rgb() in viewer/display_mapping.cpp, so a
// test can compare screen bytes with it exactly.
//
// Compiled in variants by the defines put before this text (one program
// each, so llvmpipe runs no unused branch per fragment):
//   MODE_RGB       three channels as RGB (else one channel)
//   MODE_COLORMAP  one channel through the 256-entry colormap (else gray)
//   GAMMA          apply the gamma (else gamma 1)
uniform sampler2D Samples;
uniform sampler2D Colormap;  // 256x1 RGBA8, the bytes display_rgb uses
uniform float Low;
uniform float Scale;     // 255 / (high - low), 0 when equal: level_scale()
uniform float InvGamma;
in vec2 Frag_UV;
out vec4 Out_Color;

// As display_level(): (v - low) * Scale in 0..255, non-finite values 0.
float level(float v) {
  float x = (v - Low) * Scale;
  x = (isnan(x) || isinf(x)) ? 0.0 : clamp(x, 0.0, 255.0);
#ifdef GAMMA
  x = pow(x * (1.0 / 255.0), InvGamma) * 255.0;
#endif
  return x;
}

// The level's byte, + 0.5 truncated as the CPU rounds, back in 0..1 so the
// framebuffer's conversion to 8 bits gives that byte exactly.
float byte_of(float x) { return floor(x + 0.5) / 255.0; }

void main() {
  vec4 v = texture(Samples, Frag_UV);
#ifdef MODE_RGB
  Out_Color = vec4(byte_of(level(v.r)), byte_of(level(v.g)), byte_of(level(v.b)), 1.0);
#else
  float x = level(v.r);
#ifdef MODE_COLORMAP
  Out_Color = vec4(texelFetch(Colormap, ivec2(int(floor(x + 0.5)), 0), 0).rgb, 1.0);
#else
  float g = byte_of(x);
  Out_Color = vec4(g, g, g, 1.0);
#endif
#endif
}
