#version 450
// Warps frame t+1 by the current flow: dst(x) = src(x + U(x)), bilinear, replicate
// borders, so that stage 1 measures only the residual motion. Mirrors flow::cpu::warp.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"
#include "flow_sample.glsl"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) readonly buffer Flow { float flow[]; };
layout(std430, binding = 2) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { WarpPush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  const int index = xy.y * p.width + xy.x;
  precise float sx = float(xy.x) + flow[2 * index];
  precise float sy = float(xy.y) + flow[2 * index + 1];
  precise float value;
  FLOW_BILINEAR(src, p.width, p.height, 1, 0, sx, sy, value);
  dst[index] = value;
}
