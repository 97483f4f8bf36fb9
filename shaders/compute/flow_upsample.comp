#version 450
// Coarse-to-fine: the coarse level's flow at (x/2, y/2) plus the offset of a region
// of interest (0 for whole levels), bilinear, doubled. Mirrors flow::cpu::upsample.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"
#include "flow_sample.glsl"
#include "flow_upsample.glsl"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(binding = 0) uniform samplerBuffer src;  // R32G32
layout(std430, binding = 1) writeonly buffer Dst { vec2 dst[]; };
layout(push_constant) uniform Push { UpsamplePush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.dstWidth || xy.y >= p.dstHeight) return;
  dst[xy.y * p.dstWidth + xy.x] = upsampledAt(src, p, xy);
}
