// The parametric region models of paper §4.1 (Black & Yacoob), eq. 1-6, and the
// motion information of eq. 7-11 (DESIGN §2). Coordinates are relative to the
// region's centre, so a0 and a3 are the region's own translation.
#pragma once

#include <array>
#include <string_view>

namespace facsimile::motion {

enum class ModelKind {
  Affine,           // eyes, eq. 1-2:   u = a0 + a1x + a2y,  v = a3 + a4x + a5y
  Planar,           // face, eq. 3-4:   u += p0x² + p1xy,    v += p0xy + p1y²
  AffineCurvature,  // brows, mouth, eq. 5-6: v += c·x²
};

// Every model's parameters; the ones a model does not have stay 0.
struct MotionParams {
  std::array<double, 6> a{};  // a0 .. a5
  double p0 = 0.0, p1 = 0.0;  // planar
  double c = 0.0;             // curvature
};

struct Flow2 {
  double u = 0.0, v = 0.0;
};

// Horizontal = a0, vertical = a3, divergence = a1 + a5, curl = -a2 + a4,
// deformation = a1 - a5, curvature = c (eq. 7-11).
struct MotionInfo {
  double horizontal = 0.0, vertical = 0.0, divergence = 0.0, curl = 0.0, deformation = 0.0, curvature = 0.0;
};

constexpr int kMaxParameters = 8;

// 6, 8 or 7: the parameter vector is a0..a5, then p0, p1 (planar) or c.
int parameterCount(ModelKind kind);
std::string_view modelName(ModelKind kind);

// The model's flow at (x, y) relative to the region centre.
Flow2 modelFlow(ModelKind kind, const MotionParams& params, double x, double y);

// d(u, v)/dθ at (x, y): the model is linear in θ, so (u, v) = (uRow·θ, vRow·θ).
// Both rows have kMaxParameters entries (zero past the model's). Inline: a region
// fit calls it for every pixel of every solve.
inline void basis(ModelKind kind, double x, double y, double* uRow, double* vRow) {
  for (int k = 0; k < kMaxParameters; ++k) uRow[k] = vRow[k] = 0.0;
  uRow[0] = 1.0, uRow[1] = x, uRow[2] = y;
  vRow[3] = 1.0, vRow[4] = x, vRow[5] = y;
  if (kind == ModelKind::Planar) {
    uRow[6] = x * x, uRow[7] = x * y;
    vRow[6] = x * y, vRow[7] = y * y;
  } else if (kind == ModelKind::AffineCurvature) {
    vRow[6] = x * x;
  }
}

void toVector(ModelKind kind, const MotionParams& params, double* theta);
MotionParams fromVector(ModelKind kind, const double* theta);

MotionInfo motionInfo(const MotionParams& params);

}  // namespace facsimile::motion
