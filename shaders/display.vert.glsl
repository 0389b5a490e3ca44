// Display pass, vertex stage: ImGui's own vertex layout (position, uv,
// colour; the colour is unused), so the image is drawn from ImGui's vertex
// buffer like any other ImGui quad (viewer/display_pass.h).
uniform mat4 ProjMtx;
in vec2 Position;
in vec2 UV;
in vec4 Color;
out vec2 Frag_UV;
void main() {
  Frag_UV = UV;
  gl_Position = ProjMtx * vec4(Position.xy, 0.0, 1.0);
}
