#version 450
// Pyramid step: 5×5 binomial low-pass sampled at even pixels, summed along rows
// first, then down the columns. Mirrors flow::cpu::downsample.
//
// Speed (lavapipe: a read is a gather of the SIMD lanes, far dearer than
// arithmetic; gpu/kernel.h's Binding): an invocation owns
// kDownsampleBlock output columns of a strip of output rows and sweeps down
// them, keeping the row sums of the five source rows an output row needs; each
// output row reads two new source rows, about four values per output pixel, not 25.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flow_shared.h"
#include "flow_strip.glsl"

layout(local_size_x = kStripGroup) in;
layout(binding = 0) uniform samplerBuffer src;  // R32
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { DownsamplePush p; };

const float kBinomial[5] = float[5](1.0 / 16.0, 4.0 / 16.0, 6.0 / 16.0, 4.0 / 16.0, 1.0 / 16.0);
const int kBlock = int(kDownsampleBlock);
const int kSpan = 2 * kBlock + 3;  // source columns 2·x0 - 2 .. 2·(x0 + kBlock - 1) + 2

// Row sums of source rows 2y-2 .. 2y+2 for the block's output columns, in order.
float rowSums[5 * kBlock];

// Source row `sy` (clamped) summed along the row into slot `slot`.
void sumRow(int x0, int sy, int slot) {
  const int w = p.srcWidth;
  const int row = clamp(sy, 0, p.srcHeight - 1) * w;
  float taps[kSpan];
  [[unroll]] for (int c = 0; c < kSpan; ++c) taps[c] = texelFetch(src, row + clamp(2 * x0 - 2 + c, 0, w - 1)).x;
  [[unroll]] for (int b = 0; b < kBlock; ++b) {
    precise float sum = 0.0;
    [[unroll]] for (int i = 0; i < 5; ++i) sum += kBinomial[i] * taps[2 * b + i];
    rowSums[slot * kBlock + b] = sum;
  }
}

void main() {
  int x0, y0, yEnd;
  if (!stripBlock(p.strips, kBlock, p.dstHeight, x0, y0, yEnd)) return;

  [[unroll]] for (int j = 0; j < 3; ++j) sumRow(x0, 2 * y0 - 2 + j, j);
  for (int y = y0; y < yEnd; ++y) {
    sumRow(x0, 2 * y + 1, 3);
    sumRow(x0, 2 * y + 2, 4);
    [[unroll]] for (int b = 0; b < kBlock; ++b) {
      precise float sum = 0.0;
      [[unroll]] for (int j = 0; j < 5; ++j) sum += kBinomial[j] * rowSums[j * kBlock + b];
      if (x0 + b < p.dstWidth) dst[y * p.dstWidth + x0 + b] = sum;
    }
    // Rows 2y, 2y+1, 2y+2 are the next output row's first three.
    [[unroll]] for (int i = 0; i < 3 * kBlock; ++i) rowSums[i] = rowSums[i + 2 * kBlock];
  }
}
