#version 450
// Pyramid step: 5×5 binomial low-pass sampled at even pixels. Mirrors flow::cpu::downsample.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { DownsamplePush p; };

const float kBinomial[5] = float[5](1.0 / 16.0, 4.0 / 16.0, 6.0 / 16.0, 4.0 / 16.0, 1.0 / 16.0);

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.dstWidth || xy.y >= p.dstHeight) return;
  precise float sum = 0.0;
  for (int j = -2; j <= 2; ++j) {
    const int sy = clamp(2 * xy.y + j, 0, p.srcHeight - 1);
    precise float row = 0.0;
    for (int i = -2; i <= 2; ++i)
      row += kBinomial[i + 2] * src[sy * p.srcWidth + clamp(2 * xy.x + i, 0, p.srcWidth - 1)];
    sum += kBinomial[j + 2] * row;
  }
  dst[xy.y * p.dstWidth + xy.x] = sum;
}
