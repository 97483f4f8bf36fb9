#version 450
// Flat mode: the position (its screen derivatives give the triangle's normal) and the
// Part's colour.
#include "face_vertex.glsl"
#include "face_parts.glsl"

layout(location = kPartLocation) in uint vertexPart;
layout(location = 0) out vec3 worldPosition;
layout(location = 1) out vec3 albedo;

void main() {
  worldPosition = position;
  albedo = partColour(vertexPart);
  gl_Position = clipPosition();
}
