#version 450
// A pyramid level's first warp, with the flow it warps by: the coarse level's flow
// upsampled (flow_upsample.comp) and frame t+1 warped by it (flow_warp.comp) in one
// dispatch, each value as those two give it. The upsampled flow is also written: it is
// stage 1's prior. On lavapipe this saves a dispatch a level and the warp's read of
// the flow (every read a gather of the SIMD lanes: gpu/kernel.h's Binding).
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"
#include "flow_sample.glsl"
#include "flow_upsample.glsl"
#include "flow_warp.glsl"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(binding = 0) uniform samplerBuffer coarse;  // R32G32
layout(binding = 1) uniform samplerBuffer src;     // R32
layout(std430, binding = 2) writeonly buffer Fine { vec2 fine[]; };
layout(std430, binding = 3) writeonly buffer Warped { float warped[]; };
layout(push_constant) uniform Push { UpsamplePush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.dstWidth || xy.y >= p.dstHeight) return;
  const int index = xy.y * p.dstWidth + xy.x;
  const vec2 u = upsampledAt(coarse, p, xy);
  fine[index] = u;
  warped[index] = warpedAt(src, p.dstWidth, p.dstHeight, xy, u);
}
