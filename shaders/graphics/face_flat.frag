#version 450
// Flat-shaded polygons (the paper's Fig. 3, middle): one normal per triangle, taken
// from the screen-space derivatives of the position (so no per-face vertex data), and
// a colour per Part (face_parts.glsl) — skin, brows, redder lips, white eyeballs, a
// dark mouth interior.
#extension GL_GOOGLE_include_directive : require
#include "face_shared.h"
#include "face_lighting.glsl"

layout(push_constant) uniform Push { FacePush p; };
layout(location = 0) in vec3 worldPosition;
layout(location = 1) in vec3 albedo;
layout(location = 0) out vec4 colour;

void main() {
  // Vulkan's framebuffer y runs down, so (dy × dx) points towards the viewer. A
  // triangle squashed to nothing (a lid closing onto its row) has no normal: lit fully.
  const vec3 n = cross(dFdy(worldPosition), dFdx(worldPosition));
  const float length2 = dot(n, n);
  const vec3 normal = length2 > 1e-30 ? n * inversesqrt(length2) : p.light.xyz;
  colour = vec4(lit(albedo, normal, p.light), 1.0);
}
