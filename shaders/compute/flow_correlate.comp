#version 450
// Stage 1 of Singh's method, correlation (paper eq. 12-15; DESIGN §1):
//   Ec(u,v) = Σ_window (I1(x+i,y+j) - I2(x+u+i,y+v+j))²            (12)
//   Rc = exp(-k·Ec)                                                (13)
//   Ucc = Σ Rc·(u,v) / Σ Rc                                        (14)
//   Scc = Σ Rc·((u,v)-Ucc)((u,v)-Ucc)ᵀ / Σ Rc                      (15)
// Mirrors flow::cpu::correlate operation by operation (same sums in the same order).
//
// Speed. lavapipe runs eight invocations per SIMD instruction, but it turns every
// read into a gather of eight lanes and every write of a buffer into a loop over
// them (gpu/kernel.h's Binding), while arithmetic on registers costs one
// instruction for all eight. So each invocation owns a block of kBlock pixels of a
// row and walks down a strip of rows two at a time, holding both frames'
// neighbourhoods in registers: a step reads two new rows of each frame (about four
// values per pixel) and everything else is arithmetic on what it already holds.
//  - Eq. 12 sums the window by columns first: the column sums of a displacement
//    serve the 2n+1 pixels of the block they overlap. Rows y (even) and y+1 share
//    2n of their windows' 2n+1 rows: that part of a column is summed once for both
//    (flow::cpu's pairedColumn), and so is the relative response's self-energy.
//  - All (2N+1)² energies of both rows stay in registers, so min Ec is known before
//    the first response: responses are exp(-k (Ec - min Ec)), the common factor that
//    eq. 14-15 divide out and that keeps exp from underflowing for a large k.
//  - Eq. 14-15 accumulate Σ Rc per search column and per search row; the moments
//    in u and in v follow from those at the end, and only Σ Rc·u·v needs a sum over
//    every displacement.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flow_shared.h"
#include "flow_strip.glsl"

layout(local_size_x = kStripGroup) in;
// Inputs as texel buffers (gpu/kernel.h's Binding says why): the band-passes R32,
// the prior flow R32G32.
layout(binding = 0) uniform samplerBuffer bp1;
layout(binding = 1) uniform samplerBuffer bp2;
layout(binding = 2) uniform samplerBuffer prior;
layout(std430, binding = 3) writeonly buffer Ucc { vec2 ucc[]; };
layout(std430, binding = 4) writeonly buffer Scc { vec4 scc[]; };  // (sxx, sxy, syy, 0)
layout(push_constant) uniform Push { CorrelatePush p; };
// Window and search half-sizes (FlowParams n, N) and the block width, as
// specialisation constants: every loop below has constant bounds and unrolls, so
// every array index is a constant and the arrays live in registers.
layout(constant_id = 0) const int kWindow = 1;
layout(constant_id = 1) const int kSearch = 4;
layout(constant_id = 2) const int kBlock = 4;

const int kSide = 2 * kWindow + 1;
const int kReach = kWindow + kSearch;
const int kSearchSide = 2 * kSearch + 1;
const int kShifts = kSearchSide * kSearchSide;
// A step computes rows y and y+1. Frame t: both windows' rows plus one (the
// self-energy's difference down the column) and their columns plus one (along the
// row); row r is image row y - n + r. Frame t+1: both windows plus the search range.
const int kRows1 = kSide + 2, kCols1 = kBlock + 2 * kWindow + 1;
const int kRows2 = 2 * kReach + 2, kCols2 = kBlock + 2 * kReach;
const int kColumnSums = kBlock + 2 * kWindow;

float frame1[kRows1 * kCols1];
float frame2[kRows2 * kCols2];
// Per row of the pair (0: y, 1: y+1): eq. 12 for every displacement (v outer, u
// inner) and block pixel, its least value, and eq. 13's k.
float energy[2 * kShifts * kBlock];
float eMin[2 * kBlock];
float k[2 * kBlock];

int energyAt(int row, int shift, int b) { return (row * kShifts + shift) * kBlock + b; }

// Window row r of each frame for the pair at image row y (replicate borders):
// frame1's window starts at row y - n, frame2's at y - n - N.
void loadRow1(int x0, int y, int r) {
  const int w = p.width;
  const int row = clamp(y - kWindow + r, 0, p.height - 1) * w;
  [[unroll]] for (int c = 0; c < kCols1; ++c) frame1[r * kCols1 + c] = texelFetch(bp1, row + clamp(x0 - kWindow + c, 0, w - 1)).x;
}
void loadRow2(int x0, int y, int r) {
  const int w = p.width;
  const int row = clamp(y - kReach + r, 0, p.height - 1) * w;
  [[unroll]] for (int c = 0; c < kCols2; ++c) frame2[r * kCols2 + c] = texelFetch(bp2, row + clamp(x0 - kReach + c, 0, w - 1)).x;
}

void shiftRows() {
  [[unroll]] for (int t = 0; t < (kRows1 - 2) * kCols1; ++t) frame1[t] = frame1[t + 2 * kCols1];
  [[unroll]] for (int t = 0; t < (kRows2 - 2) * kCols2; ++t) frame2[t] = frame2[t + 2 * kCols2];
}

// The self-energy's term at window row r, column c: squared differences to the next
// pixel along the row and down the column.
float rise(int r, int c) {
  const float centre = frame1[r * kCols1 + c];
  precise float dx = centre - frame1[r * kCols1 + c + 1];
  precise float dy = centre - frame1[(r + 1) * kCols1 + c];
  precise float sum = dx * dx + dy * dy;
  return sum;
}

// Eq. 13-15 for row `row` of the pair (image row y), from its energies; writes
// Ucc and Scc.
void respond(int row, int y, int x0) {
  const int w = p.width, N = kSearch;
  if (p.response == kResponseSingh) {
    [[unroll]] for (int b = 0; b < kBlock; ++b) {
      precise float singh = kSinghLogResponse / max(eMin[row * kBlock + b], kEnergyFloor);
      k[row * kBlock + b] = singh;
    }
  }
  // Σ Rc per search column (over v) and per search row (over u), and Σ Rc·u·v,
  // which has no such shortcut.
  float byColumn[kSearchSide * kBlock], byRow[kSearchSide * kBlock];
  precise float suv[kBlock];
  [[unroll]] for (int t = 0; t < kSearchSide * kBlock; ++t) {
    byColumn[t] = 0.0;
    byRow[t] = 0.0;
  }
  [[unroll]] for (int b = 0; b < kBlock; ++b) suv[b] = 0.0;
  // exp(-k·ΔE) = 2^(-k·log2(e)·ΔE): log2(e) folded into k once (flowExp2).
  float k2[kBlock];
  [[unroll]] for (int b = 0; b < kBlock; ++b) {
    precise float scaled = k[row * kBlock + b] * kLog2E;
    k2[b] = scaled;
  }
  [[unroll]] for (int v = 0; v < kSearchSide; ++v) {
    [[unroll]] for (int u = 0; u < kSearchSide; ++u) {
      const float uv = float((u - N) * (v - N));
      [[unroll]] for (int b = 0; b < kBlock; ++b) {
        precise float exponent = k2[b] * (energy[energyAt(row, v * kSearchSide + u, b)] - eMin[row * kBlock + b]);
        precise float r = flowExp2(-exponent);
        byColumn[u * kBlock + b] += r;
        byRow[v * kBlock + b] += r;
        if (u != N && v != N) suv[b] += r * uv;
      }
    }
  }

  [[unroll]] for (int b = 0; b < kBlock; ++b) {
    const int x = x0 + b;
    if (x >= w) break;
    precise float sr = 0.0, su = 0.0, suu = 0.0, sv = 0.0, svv = 0.0;
    [[unroll]] for (int t = 0; t < kSearchSide; ++t) {
      const float f = float(t - N);
      sr += byColumn[t * kBlock + b];
      su += f * byColumn[t * kBlock + b];
      suu += (f * f) * byColumn[t * kBlock + b];
      sv += f * byRow[t * kBlock + b];
      svv += (f * f) * byRow[t * kBlock + b];
    }
    precise float mu = su / sr, mv = sv / sr;
    const int index = y * w + x;
    precise vec2 flow = vec2(mu, mv);
    if (p.hasPrior != 0) flow = texelFetch(prior, index).xy + vec2(mu, mv);
    ucc[index] = flow;
    precise float sxx = max(suu / sr - mu * mu, 0.0);
    precise float syy = max(svv / sr - mv * mv, 0.0);
    // A covariance: |sxy| ≤ √(sxx·syy) (flow/cpu.cpp's correlate).
    precise float bound = sqrt(sxx * syy);
    precise float sxy = clamp(suv[b] / sr - mu * mv, -bound, bound);
    scc[index] = vec4(sxx, sxy, syy, 0.0);
  }
}

void main() {
  const int h = p.height, n = kWindow;
  int x0, y0, yEnd;
  // Strips start on even rows (gpu_stages.cpp asks planStrips for that): the pairs
  // are the image's rows 2i, 2i+1 whatever the strip.
  if (!stripBlock(p.strips, kBlock, h, x0, y0, yEnd)) return;

  // All but the last two rows of each window for row y0 (each step loads those).
  [[unroll]] for (int r = 0; r < kRows1 - 2; ++r) loadRow1(x0, y0, r);
  [[unroll]] for (int r = 0; r < kRows2 - 2; ++r) loadRow2(x0, y0, r);

  for (int y = y0; y < yEnd; y += 2) {
    [[unroll]] for (int r = kRows1 - 2; r < kRows1; ++r) loadRow1(x0, y, r);
    [[unroll]] for (int r = kRows2 - 2; r < kRows2; ++r) loadRow2(x0, y, r);

    // Eq. 13's k per pixel: fixed, or relative to the window's own SSD at a
    // one-pixel shift (mean of x and y), the rise a match one pixel off the peak
    // shows, summed by columns as eq. 12 below.
    [[unroll]] for (int b = 0; b < 2 * kBlock; ++b) k[b] = p.k;
    if (p.response == kResponseRelative) {
      float column[2 * kColumnSums];
      [[unroll]] for (int c = 0; c < kColumnSums; ++c) {
        precise float overlap = 0.0;
        [[unroll]] for (int r = 1; r <= 2 * n; ++r) overlap += rise(r, c);
        precise float first = rise(0, c) + overlap;
        precise float second = overlap + rise(2 * n + 1, c);
        column[c] = first;
        column[kColumnSums + c] = second;
      }
      [[unroll]] for (int row = 0; row < 2; ++row) {
        [[unroll]] for (int b = 0; b < kBlock; ++b) {
          precise float selfEnergy = 0.0;
          [[unroll]] for (int i = 0; i < kSide; ++i) selfEnergy += column[row * kColumnSums + b + i];
          precise float relative = p.kappa / max(0.5 * selfEnergy + p.noiseEnergy, kEnergyFloor);
          k[row * kBlock + b] = relative;
        }
      }
    }

    // Eq. 12 for every displacement, v outer and u inner, for both rows, and the
    // least energies.
    [[unroll]] for (int b = 0; b < 2 * kBlock; ++b) eMin[b] = kHugeEnergy;
    [[unroll]] for (int v = 0; v < kSearchSide; ++v) {
      [[unroll]] for (int u = 0; u < kSearchSide; ++u) {
        float column[2 * kColumnSums];
        [[unroll]] for (int c = 0; c < kColumnSums; ++c) {
          precise float d0 = frame1[c] - frame2[v * kCols2 + c + u];
          precise float overlap = 0.0;
          [[unroll]] for (int r = 1; r <= 2 * n; ++r) {
            precise float d = frame1[r * kCols1 + c] - frame2[(v + r) * kCols2 + c + u];
            overlap += d * d;
          }
          precise float d1 = frame1[(2 * n + 1) * kCols1 + c] - frame2[(v + 2 * n + 1) * kCols2 + c + u];
          precise float first = d0 * d0 + overlap;
          precise float second = overlap + d1 * d1;
          column[c] = first;
          column[kColumnSums + c] = second;
        }
        [[unroll]] for (int row = 0; row < 2; ++row) {
          [[unroll]] for (int b = 0; b < kBlock; ++b) {
            precise float e = 0.0;
            [[unroll]] for (int i = 0; i < kSide; ++i) e += column[row * kColumnSums + b + i];
            energy[energyAt(row, v * kSearchSide + u, b)] = e;
            eMin[row * kBlock + b] = min(eMin[row * kBlock + b], e);
          }
        }
      }
    }

    respond(0, y, x0);
    if (y + 1 < yEnd) respond(1, y + 1, x0);
    shiftRows();
  }
}
