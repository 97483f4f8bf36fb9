#version 450
// Warps frame t+1 by the current flow: dst(x) = src(x + U(x)), bilinear, replicate
// borders, so that stage 1 measures only the residual motion. Mirrors flow::cpu::warp.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"
#include "flow_sample.glsl"
#include "flow_warp.glsl"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(binding = 0) uniform samplerBuffer src;   // R32
layout(binding = 1) uniform samplerBuffer flow;  // R32G32
layout(std430, binding = 2) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { WarpPush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  const int index = xy.y * p.width + xy.x;
  dst[index] = warpedAt(src, p.width, p.height, xy, texelFetch(flow, index).xy);
}
