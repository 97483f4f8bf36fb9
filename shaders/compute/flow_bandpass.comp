#version 450
// Band-pass, one separable Gaussian pass (paper §4.2.1; DESIGN §1):
// out = G*src along one axis, or minuend - G*src for the final difference BP = L1 - L2.
// Mirrors flow::cpu::bandpassPass; `precise` keeps the CPU's rounding order.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std430, binding = 2) readonly buffer Minuend { float minuend[]; };
layout(push_constant) uniform Push { BandpassPush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  precise float sum = 0.0;
  for (int i = -p.radius; i <= p.radius; ++i) {
    const ivec2 s = p.direction == 0 ? ivec2(clamp(xy.x + i, 0, p.width - 1), xy.y)
                                     : ivec2(xy.x, clamp(xy.y + i, 0, p.height - 1));
    sum += p.weights[abs(i)] * src[s.y * p.width + s.x];
  }
  const int index = xy.y * p.width + xy.x;
  precise float result = p.subtract != 0 ? minuend[index] - sum : sum;
  dst[index] = result;
}
