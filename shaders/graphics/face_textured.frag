#version 450
// Textured (the paper's Fig. 3, right): the face's texture at the mesh's uvs, lit with
// smooth per-vertex normals (computed on the CPU from the deformed positions), the
// mouth's interior darkened (face_parts.glsl).
#extension GL_GOOGLE_include_directive : require
#include "face_shared.h"
#include "face_lighting.glsl"

layout(push_constant) uniform Push { FacePush p; };
layout(location = 0) in vec3 worldNormal;
layout(location = 1) in vec2 uv;
layout(location = 2) in float shade;
layout(set = 0, binding = 0) uniform sampler2D faceTexture;
layout(location = 0) out vec4 colour;

void main() {
  const vec3 albedo = texture(faceTexture, uv).rgb * shade;
  // Unit normals interpolated across a sharp crease can cancel out: lit fully there.
  const float length2 = dot(worldNormal, worldNormal);
  const vec3 normal = length2 > 1e-12 ? worldNormal * inversesqrt(length2) : p.light.xyz;
  colour = vec4(lit(albedo, normal, p.light), 1.0);
}
