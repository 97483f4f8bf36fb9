#version 450
// Stage 2 of Singh's method, propagation (paper eq. 16-21; DESIGN §1), one Jacobi step:
//   Un = Σ w·U(q) / Σ w,  Sn = Σ w·(U(q)-Un)(U(q)-Un)ᵀ / Σ w         (16, 17)
//   U' = [Scc⁻¹ + Sn⁻¹]⁻¹ [Scc⁻¹·Ucc + Sn⁻¹·Un]                      (21)
// evaluated as U' = Ucc + Scc (Scc + Sn)⁻¹ (Un - Ucc), with ε·I on both covariances.
// Also writes the combined covariance (Scc⁻¹ + Sn⁻¹)⁻¹. Mirrors flow::cpu::propagate.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(std430, binding = 0) readonly buffer Ucc { float ucc[]; };
layout(std430, binding = 1) readonly buffer Scc { float scc[]; };
layout(std430, binding = 2) readonly buffer Current { float current[]; };
layout(std430, binding = 3) writeonly buffer Next { float next[]; };
layout(std430, binding = 4) writeonly buffer Covariance { float covariance[]; };
layout(push_constant) uniform Push { PropagatePush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  const int w = p.width, h = p.height;
  const int index = xy.y * w + xy.x;
  const float eps = p.eps;

  precise float cxx = scc[3 * index] + eps;
  const float cxy = scc[3 * index + 1];
  precise float cyy = scc[3 * index + 2] + eps;

  if (p.passthrough != 0) {
    next[2 * index] = ucc[2 * index];
    next[2 * index + 1] = ucc[2 * index + 1];
    covariance[3 * index] = cxx;
    covariance[3 * index + 1] = cxy;
    covariance[3 * index + 2] = cyy;
    return;
  }

  precise float maskSum = 0.0;
  for (int m = 0; m < 9; ++m) maskSum += p.mask[m];

  precise float nu = 0.0, nv = 0.0;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      const float m = p.mask[(j + 1) * 3 + (i + 1)];
      const int q = clamp(xy.y + j, 0, h - 1) * w + clamp(xy.x + i, 0, w - 1);
      nu += m * current[2 * q];
      nv += m * current[2 * q + 1];
    }
  nu /= maskSum;
  nv /= maskSum;
  precise float nxx = 0.0, nxy = 0.0, nyy = 0.0;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      const float m = p.mask[(j + 1) * 3 + (i + 1)];
      const int q = clamp(xy.y + j, 0, h - 1) * w + clamp(xy.x + i, 0, w - 1);
      precise float du = current[2 * q] - nu, dv = current[2 * q + 1] - nv;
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
  const float uu = ucc[2 * index], uv = ucc[2 * index + 1];
  precise float du = nu - uu, dv = nv - uv;
  precise float outU = uu + (g00 * du + g01 * dv);
  precise float outV = uv + (g10 * du + g11 * dv);
  next[2 * index] = outU;
  next[2 * index + 1] = outV;

  precise float pxx = cxx - (g00 * cxx + g01 * cxy);
  precise float pxy = cxy - (g00 * cxy + g01 * cyy);
  precise float pyx = cxy - (g10 * cxx + g11 * cxy);
  precise float pyy = cyy - (g10 * cxy + g11 * cyy);
  precise float pxyS = 0.5 * (pxy + pyx);
  covariance[3 * index] = pxx;
  covariance[3 * index + 1] = pxyS;
  covariance[3 * index + 2] = pyy;
}
