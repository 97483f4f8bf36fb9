#version 450
// Stage 2 of Singh's method, propagation (paper eq. 16-21; DESIGN §1), one Jacobi step:
//   Un = Σ w·U(q) / Σ w,  Sn = Σ w·(U(q)-Un)(U(q)-Un)ᵀ / Σ w         (16, 17)
//   U' = [Scc⁻¹ + Sn⁻¹]⁻¹ [Scc⁻¹·Ucc + Sn⁻¹·Un]                      (21)
// evaluated as U' = Ucc + Scc (Scc + Sn)⁻¹ (Un - Ucc), with ε·I on both covariances.
// Also writes the combined covariance (Scc⁻¹ + Sn⁻¹)⁻¹. Mirrors flow::cpu::propagate.
//
// Speed: on lavapipe each storage-buffer access is a per-lane gather or scatter, so an
// invocation walks down a strip of kStripRows pixels keeping the 3×3 neighbourhood of
// U in registers (each step reads one new row of three neighbours instead of nine),
// and covariances move as one vec4 each.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flow_shared.h"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(std430, binding = 0) readonly buffer Ucc { vec2 ucc[]; };
layout(std430, binding = 1) readonly buffer Scc { vec4 scc[]; };  // (sxx, sxy, syy, 0)
layout(std430, binding = 2) readonly buffer Current { vec2 current[]; };
layout(std430, binding = 3) writeonly buffer Next { vec2 next[]; };
layout(std430, binding = 4) writeonly buffer Covariance { vec4 covariance[]; };
layout(push_constant) uniform Push { PropagatePush p; };

void main() {
  const int w = p.width, h = p.height;
  const int x = int(gl_GlobalInvocationID.x);
  const int y0 = int(gl_GlobalInvocationID.y) * kStripRows;
  if (x >= w || y0 >= h) return;
  const float eps = p.eps;
  const int xl = max(x - 1, 0), xr = min(x + 1, w - 1);

  precise float maskSum = 0.0;
  [[unroll]] for (int m = 0; m < 9; ++m) maskSum += p.mask[m];

  // Rows y-1, y, y+1 of the neighbourhood (replicate borders), columns x-1, x, x+1.
  vec2 hood[9];
  [[unroll]] for (int j = 0; j < 2; ++j) {
    const int row = clamp(y0 - 1 + j, 0, h - 1) * w;
    hood[3 * (j + 1) + 0] = current[row + xl];
    hood[3 * (j + 1) + 1] = current[row + x];
    hood[3 * (j + 1) + 2] = current[row + xr];
  }

  for (int s = 0; s < kStripRows; ++s) {
    const int y = y0 + s;
    if (y >= h) return;
    // Slide the neighbourhood down one row.
    [[unroll]] for (int t = 0; t < 6; ++t) hood[t] = hood[t + 3];
    const int below = min(y + 1, h - 1) * w;
    hood[6] = current[below + xl];
    hood[7] = current[below + x];
    hood[8] = current[below + xr];

    const int index = y * w + x;
    const vec4 measured = scc[index];
    precise float cxx = measured.x + eps;
    const float cxy = measured.y;
    precise float cyy = measured.z + eps;
    if (p.passthrough != 0) {
      next[index] = ucc[index];
      covariance[index] = vec4(cxx, cxy, cyy, 0.0);
      continue;
    }

    precise float nu = 0.0, nv = 0.0;
    [[unroll]] for (int q = 0; q < 9; ++q) {
      nu += p.mask[q] * hood[q].x;
      nv += p.mask[q] * hood[q].y;
    }
    nu /= maskSum;
    nv /= maskSum;
    precise float nxx = 0.0, nxy = 0.0, nyy = 0.0;
    [[unroll]] for (int q = 0; q < 9; ++q) {
      const float m = p.mask[q];
      precise float du = hood[q].x - nu, dv = hood[q].y - nv;
      nxx += (m * du) * du;
      nxy += (m * du) * dv;
      nyy += (m * dv) * dv;
    }
    nxx = nxx / maskSum + eps;
    nxy = nxy / maskSum;
    nyy = nyy / maskSum + eps;

    precise float sxx = cxx + nxx, sxy = cxy + nxy, syy = cyy + nyy;
    precise float det = sxx * syy - sxy * sxy;
    precise float ixx = syy / det, ixy = -sxy / det, iyy = sxx / det;
    precise float g00 = cxx * ixx + cxy * ixy, g01 = cxx * ixy + cxy * iyy;
    precise float g10 = cxy * ixx + cyy * ixy, g11 = cxy * ixy + cyy * iyy;
    const vec2 prior = ucc[index];
    precise float du = nu - prior.x, dv = nv - prior.y;
    precise float outU = prior.x + (g00 * du + g01 * dv);
    precise float outV = prior.y + (g10 * du + g11 * dv);
    next[index] = vec2(outU, outV);

    precise float pxx = cxx - (g00 * cxx + g01 * cxy);
    precise float pxy = cxy - (g00 * cxy + g01 * cyy);
    precise float pyx = cxy - (g10 * cxx + g11 * cxy);
    precise float pyy = cyy - (g10 * cxy + g11 * cyy);
    precise float pxyS = 0.5 * (pxy + pyx);
    covariance[index] = vec4(pxx, pxyS, pyy, 0.0);
  }
}
