#include "motion/model.h"

namespace facsimile::motion {

int parameterCount(ModelKind kind) {
  switch (kind) {
    case ModelKind::Affine: return 6;
    case ModelKind::Planar: return 8;
    case ModelKind::AffineCurvature: return 7;
  }
  return 6;
}

std::string_view modelName(ModelKind kind) {
  switch (kind) {
    case ModelKind::Affine: return "affine";
    case ModelKind::Planar: return "planar";
    case ModelKind::AffineCurvature: return "affine+curvature";
  }
  return "?";
}

Flow2 modelFlow(ModelKind kind, const MotionParams& p, double x, double y) {
  const auto& a = p.a;
  Flow2 f{a[0] + a[1] * x + a[2] * y, a[3] + a[4] * x + a[5] * y};
  if (kind == ModelKind::Planar) {
    f.u += p.p0 * x * x + p.p1 * x * y;  // eq. 3
    f.v += p.p0 * x * y + p.p1 * y * y;  // eq. 4
  } else if (kind == ModelKind::AffineCurvature) {
    f.v += p.c * x * x;  // eq. 6
  }
  return f;
}

void toVector(ModelKind kind, const MotionParams& p, double* theta) {
  for (int k = 0; k < 6; ++k) theta[k] = p.a[k];
  if (kind == ModelKind::Planar) {
    theta[6] = p.p0;
    theta[7] = p.p1;
  } else if (kind == ModelKind::AffineCurvature) {
    theta[6] = p.c;
  }
}

MotionParams fromVector(ModelKind kind, const double* theta) {
  MotionParams p;
  for (int k = 0; k < 6; ++k) p.a[k] = theta[k];
  if (kind == ModelKind::Planar) {
    p.p0 = theta[6];
    p.p1 = theta[7];
  } else if (kind == ModelKind::AffineCurvature) {
    p.c = theta[6];
  }
  return p;
}

MotionInfo motionInfo(const MotionParams& p) {
  const auto& a = p.a;
  return {a[0], a[3], a[1] + a[5], -a[2] + a[4], a[1] - a[5], p.c};
}

}  // namespace facsimile::motion
