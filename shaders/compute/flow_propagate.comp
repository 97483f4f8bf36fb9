#version 450
// Stage 2 of Singh's method, propagation (paper eq. 16-21; DESIGN §1): kFused Jacobi
// steps in one dispatch, each
//   Un = Σ w·U(q) / Σ w,  Sn = Σ w·(U(q)-Un)(U(q)-Un)ᵀ / Σ w         (16, 17)
//                             = Σ w·U(q)U(q)ᵀ / Σ w - Un Unᵀ
//   U' = [Scc⁻¹ + Sn⁻¹]⁻¹ [Scc⁻¹·Ucc + Sn⁻¹·Un]                      (21)
// evaluated as U' = Ucc + Scc (Scc + Sn)⁻¹ (Un - Ucc), with ε·I on both covariances.
// The last step can also write the combined covariance (Scc⁻¹ + Sn⁻¹)⁻¹. Mirrors
// flow::cpu::propagate: every step is exactly one of its iterations.
//
// Speed. lavapipe turns each read into a gather of the SIMD lanes and each write
// into a loop over them (gpu/kernel.h's Binding), while register arithmetic is one
// instruction for eight lanes, so the steps are fused:
// an invocation owns kPropagateBlock columns of a strip of rows and sweeps down
// them once. Step t is computed one row behind step t-1 (a wavefront), from the
// three rows of step t-1 it holds in registers, over a band of columns that
// narrows by one on each side per step. So kFused steps read the flow once and
// write it once, at the price of recomputing the narrowing halo (3 steps measured
// fastest: 2 read too much; 5 or 6, with rings to match, spilled too many registers;
// the rings here hold 3, which gpu_stages.cpp checks). The rows live in rings
// of three slots, and the sweep is unrolled by three so that every slot index is a
// constant (shifting the rows down each step instead measured ~12% slower).
//
// Borders replicate, as on the CPU: step 0 reads clamped rows and columns; a later
// step's values left of column 0 or right of column w-1 are overwritten by the edge
// column's, its row -1 is never read (row 0 stands in) and its rows below h-1 are
// copies of row h-1.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flow_shared.h"
#include "flow_strip.glsl"

layout(local_size_x = kStripGroup) in;
// The inputs as texel buffers (gpu/kernel.h's Binding says why): Ucc and the
// current flow R32G32, Scc R32G32B32A32 (sxx, sxy, syy, 0).
layout(binding = 0) uniform samplerBuffer ucc;
layout(binding = 1) uniform samplerBuffer scc;
layout(binding = 2) uniform samplerBuffer current;
layout(std430, binding = 3) writeonly buffer Next { vec2 next[]; };
layout(std430, binding = 4) writeonly buffer Covariance { vec4 covariance[]; };
layout(push_constant) uniform Push { PropagatePush p; };
// Jacobi steps in this dispatch; 0 passes Ucc through with covariance Scc + ε·I.
layout(constant_id = 0) const int kFused = 1;
// Table 1's centre weight in the mask (FlowParams::maskCentre).
layout(constant_id = 1) const bool kCentre = true;

const int kBlock = int(kPropagateBlock);
const int kSteps = kFused > 0 ? kFused : 1;  // array sizes must be positive
const int kWidth = kBlock + 2 * kSteps;  // step 0's columns
const int kRing = 3;
// hood: the last three rows of each step t < kFused, kWidth columns each, column c
// being image column x0 - kFused + t + c (step t's band is kWidth - 2t wide). All
// steps put the row they compute at sweep row r0 into the same slot, r0's phase.
vec2 hood[kSteps * kRing * kWidth];
// Ucc and Scc + ε·I for the columns of step 1's band (image x0 - kFused + 1 + c):
// loaded for step 1's row, then used by step t (t-1) sweep rows later.
vec2 prior[kRing * kWidth];
vec3 measured[kRing * kWidth];

int hoodAt(int step, int slot, int column) { return (step * kRing + slot) * kWidth + column; }
// The slot of the row `back` rows above the one in slot `phase`.
int slotAbove(int phase, int back) { return (phase - back + 2 * kRing) % kRing; }

// Eq. 16-17 by Table 1's weights (1 2 1)ᵀ(1 2 1) (centre zeroed unless kCentre),
// as flow::cpu::propagate sums them: a neighbour column a, m, b down as
// (a + b) + (m + m), for the flow (u, v) and its products (u², uv, v²), then three
// such columns across the same way. A column's sums serve the three pixels beside
// it, and the covariance follows from the raw second moments.
vec3 products(vec2 q) {
  precise vec3 s = vec3(q.x * q.x, q.x * q.y, q.y * q.y);
  return s;
}
vec2 binomial(vec2 a, vec2 m, vec2 b) {
  precise vec2 s = (a + b) + (m + m);
  return s;
}
vec3 binomial(vec3 a, vec3 m, vec3 b) {
  precise vec3 s = (a + b) + (m + m);
  return s;
}

// Eq. 16-21 at one pixel from its neighbourhood's weighted sums of the flow and
// its products, its Ucc `u` and Scc + ε·I `c`.
vec2 combine(vec2 flowSum, vec3 productSum, vec2 u, vec3 c, out vec3 combined) {
  const float eps = p.eps;
  precise float nu = flowSum.x * p.maskScale, nv = flowSum.y * p.maskScale;
  // Sn a covariance, its off-diagonal bounded by its diagonal (flow/cpu.cpp).
  precise float vxx = max(productSum.x * p.maskScale - nu * nu, 0.0);
  precise float vyy = max(productSum.z * p.maskScale - nv * nv, 0.0);
  precise float bound = sqrt(vxx * vyy);
  precise float nxx = vxx + eps, nyy = vyy + eps;
  precise float nxy = clamp(productSum.y * p.maskScale - nu * nv, -bound, bound);

  const float cxx = c.x, cxy = c.y, cyy = c.z;
  precise float sxx = cxx + nxx, sxy = cxy + nxy, syy = cyy + nyy;
  // det ≥ ε·(sxx + syy) exactly; the floor holds it there against rounding.
  precise float inverseDet = 1.0 / max(sxx * syy - sxy * sxy, eps * (sxx + syy));
  precise float ixx = syy * inverseDet, ixy = -sxy * inverseDet, iyy = sxx * inverseDet;
  precise float g00 = cxx * ixx + cxy * ixy, g01 = cxx * ixy + cxy * iyy;
  precise float g10 = cxy * ixx + cyy * ixy, g11 = cxy * ixy + cyy * iyy;
  precise float du = nu - u.x, dv = nv - u.y;
  precise float outU = u.x + (g00 * du + g01 * dv);
  precise float outV = u.y + (g10 * du + g11 * dv);

  precise float pxx = cxx - (g00 * cxx + g01 * cxy);
  precise float pxy = cxy - (g00 * cxy + g01 * cyy);
  precise float pyx = cxy - (g10 * cxx + g11 * cxy);
  precise float pyy = cyy - (g10 * cxy + g11 * cyy);
  precise float pxyS = 0.5 * (pxy + pyx);
  combined = vec3(pxx, pxyS, pyy);
  return vec2(outU, outV);
}

vec3 loadMeasured(int index) {
  const vec4 s = texelFetch(scc, index);
  precise float cxx = s.x + p.eps;
  precise float cyy = s.z + p.eps;
  return vec3(cxx, s.y, cyy);
}

// One row of the sweep: step 0 reads row r0, step t computes row r0 - t. `phase`
// is a constant at each call, so every slot index below is one.
void sweepRow(const int phase, const int r0, const int x0, const int y0) {
  const int w = p.width, h = p.height;
  // Step 0: row r0 of the current flow, clamped (beyond h-1 it repeats row h-1).
  {
    const int row = min(r0, h - 1) * w;
    [[unroll]] for (int c = 0; c < kWidth; ++c)
      hood[hoodAt(0, phase, c)] = texelFetch(current, row + clamp(x0 - kFused + c, 0, w - 1)).xy;
  }
  // Step 1's row r0 - 1: its Ucc and Scc + ε·I.
  if (r0 >= 1) {
    const int row = min(r0 - 1, h - 1) * w;
    [[unroll]] for (int c = 0; c < kWidth - 2; ++c) {
      const int index = row + clamp(x0 - kFused + 1 + c, 0, w - 1);
      prior[phase * kWidth + c] = texelFetch(ucc, index).xy;
      measured[phase * kWidth + c] = loadMeasured(index);
    }
  }

  // Every loop bound below is a constant, never one that depends on an outer
  // loop's counter, and no loop breaks: otherwise NIR keeps the loop, every index
  // into the arrays is computed at run time and the arrays leave registers.
  [[unroll]] for (int t = 1; t <= kFused; ++t) {
    const bool lastStep = t == kFused;
    const int r = r0 - t;  // the row step t computes now
    // Step t's first row: row 0 at the image's top, else the strip's top less the
    // rows the steps after it need; the last step writes the strip's rows only.
    const int first = lastStep ? y0 : y0 == 0 ? 0 : y0 - kFused + t;
    const int width = kWidth - 2 * t;  // step t's band
    const int below = phase, centre = slotAbove(phase, 1), above = slotAbove(phase, 2);
    if (r >= first) {
      if (!lastStep && r > h - 1) {
        // Below the image: a copy of row h-1.
        [[unroll]] for (int c = 0; c < kWidth; ++c) hood[hoodAt(t, phase, c)] = hood[hoodAt(t, centre, c)];
      } else {
        // Step t-1's rows r-1, r, r+1; row 0 stands in for row -1 (a select: a
        // computed array index would also move the array out of registers).
        const bool atTop = r == 0;
        const int constants = slotAbove(phase, t - 1) * kWidth + t - 1;  // step 1's column 0
        // Step t-1's columns (its band is two wider), each summed down.
        vec2 columnFlow[kWidth];
        vec3 columnProducts[kWidth];
        [[unroll]] for (int c = 0; c < kWidth; ++c) {
          if (c < width + 2) {
            const vec2 a = atTop ? hood[hoodAt(t - 1, centre, c)] : hood[hoodAt(t - 1, above, c)];
            const vec2 m = hood[hoodAt(t - 1, centre, c)];
            const vec2 b = hood[hoodAt(t - 1, below, c)];
            columnFlow[c] = binomial(a, m, b);
            columnProducts[c] = binomial(products(a), products(m), products(b));
          }
        }
        vec3 combined[kWidth];
        vec2 flow[kWidth];
        [[unroll]] for (int c = 0; c < kWidth - 2; ++c) {
          if (c < width) {
            precise vec2 flowSum = binomial(columnFlow[c], columnFlow[c + 1], columnFlow[c + 2]);
            precise vec3 productSum = binomial(columnProducts[c], columnProducts[c + 1], columnProducts[c + 2]);
            if (!kCentre) {
              // Less the centre's weight 4.
              const vec2 q = hood[hoodAt(t - 1, centre, c + 1)];
              precise vec2 twiceFlow = q + q;
              precise vec3 twiceProducts = products(q) + products(q);
              flowSum = flowSum - (twiceFlow + twiceFlow);
              productSum = productSum - (twiceProducts + twiceProducts);
            }
            vec3 cov;
            flow[c] = combine(flowSum, productSum, prior[constants + c], measured[constants + c], cov);
            if (lastStep) combined[c] = cov;
          }
        }
        if (lastStep) {
          [[unroll]] for (int b = 0; b < kBlock; ++b) {
            if (x0 + b < w) {
              const int index = r * w + x0 + b;
              next[index] = flow[b];
              if (p.writeCovariance != 0) covariance[index] = vec4(combined[b], 0.0);
            }
          }
        } else {
          // Replicate the edge columns over the band's columns outside the image.
          const int x = x0 - kFused + t;  // image column of the band's column 0
          [[unroll]] for (int c = 1; c < kWidth - 2; ++c)
            if (c < width && x + c > w - 1) flow[c] = flow[c - 1];
          [[unroll]] for (int c = kWidth - 4; c >= 0; --c)
            if (c <= width - 2 && x + c < 0) flow[c] = flow[c + 1];
          [[unroll]] for (int c = 0; c < kWidth - 2; ++c)
            if (c < width) hood[hoodAt(t, phase, c)] = flow[c];
        }
      }
    }
  }
}

void main() {
  const int w = p.width, h = p.height;
  int x0, y0, yEnd;
  if (!stripBlock(p.strips, kBlock, h, x0, y0, yEnd)) return;

  if (kFused == 0) {
    for (int y = y0; y < yEnd; ++y) {
      [[unroll]] for (int b = 0; b < kBlock; ++b) {
        if (x0 + b >= w) break;
        const int index = y * w + x0 + b;
        next[index] = texelFetch(ucc, index).xy;
        covariance[index] = vec4(loadMeasured(index), 0.0);
      }
    }
    return;
  }

  // Step 0 starts kFused rows above the strip (or at row 0); the sweep ends when
  // the last step reaches the strip's last row.
  const int top = max(y0 - kFused, 0);
  const int last = yEnd - 1 + kFused;
  for (int r0 = top; r0 <= last; r0 += kRing) {
    sweepRow(0, r0, x0, y0);
    if (r0 + 1 <= last) sweepRow(1, r0 + 1, x0, y0);
    if (r0 + 2 <= last) sweepRow(2, r0 + 2, x0, y0);
  }
}
