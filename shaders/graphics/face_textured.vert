#version 450
// Textured mode: the smooth normal, the texture coordinate and the Part's shade.
#include "face_vertex.glsl"
#include "face_parts.glsl"

layout(location = kNormalLocation) in vec3 normal;
layout(location = kUvLocation) in vec2 texcoord;
layout(location = kPartLocation) in uint vertexPart;
layout(location = 0) out vec3 worldNormal;
layout(location = 1) out vec2 uv;
layout(location = 2) out float shade;

void main() {
  worldNormal = normal;
  uv = texcoord;
  shade = textureShade(vertexPart);
  gl_Position = clipPosition();
}
