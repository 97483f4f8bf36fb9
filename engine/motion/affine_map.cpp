#include "motion/affine_map.h"

#include <cmath>

namespace facsimile::motion {

AffineMap fitAffineMap(const std::vector<Point>& from, const std::vector<Point>& to) {
  // Normal equations of [x y 1]·(m0 m1 m2) = x' (and the same for y'), 3×3.
  double a[3][3] = {}, bx[3] = {}, by[3] = {};
  for (size_t i = 0; i < from.size() && i < to.size(); ++i) {
    const double r[3] = {from[i].x, from[i].y, 1.0};
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) a[j][k] += r[j] * r[k];
      bx[j] += r[j] * to[i].x;
      by[j] += r[j] * to[i].y;
    }
  }
  auto det3 = [](const double q[3][3]) {
    return q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) - q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
           q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
  };
  const double d = det3(a);
  AffineMap out;
  if (!(std::abs(d) > 1e-12)) return out;
  // Cramer's rule, column by column.
  auto solve = [&](const double* b, double* x) {
    for (int c = 0; c < 3; ++c) {
      double q[3][3];
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) q[j][k] = k == c ? b[j] : a[j][k];
      x[c] = det3(q) / d;
    }
  };
  solve(bx, out.m);
  solve(by, out.m + 3);
  return out;
}

double heightOverWidth(const AffineMap& map) {
  const double wide = std::hypot(map.m[0], map.m[3]), tall = std::hypot(map.m[1], map.m[4]);
  return wide > 0.0 ? tall / wide : 1.0;
}

}  // namespace facsimile::motion
