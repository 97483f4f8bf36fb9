#include "motion/affine_map.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace facsimile::motion {

AffineMap fitAffineMap(const std::vector<Point>& from, const std::vector<Point>& to) {
  // Least squares of [x y 1]·(m0 m1 m2) = x' (and the same for y'), by its normal
  // equations, 3×3, solved by OpenCV; the identity where the points are degenerate
  // (collinear, or fewer than three).
  const int n = static_cast<int>(std::min(from.size(), to.size()));
  cv::Mat rows(n, 3, CV_64F), targets(n, 2, CV_64F);
  for (int i = 0; i < n; ++i) {
    rows.at<double>(i, 0) = from[i].x, rows.at<double>(i, 1) = from[i].y, rows.at<double>(i, 2) = 1.0;
    targets.at<double>(i, 0) = to[i].x, targets.at<double>(i, 1) = to[i].y;
  }
  AffineMap out;
  if (n == 0) return out;
  const cv::Mat normal = rows.t() * rows;
  if (!(std::abs(cv::determinant(normal)) > 1e-12)) return out;
  cv::Mat solution;
  if (!cv::solve(normal, rows.t() * targets, solution, cv::DECOMP_LU)) return out;
  for (int c = 0; c < 3; ++c) {
    out.m[c] = solution.at<double>(c, 0);
    out.m[3 + c] = solution.at<double>(c, 1);
  }
  return out;
}

double heightOverWidth(const AffineMap& map) {
  const double wide = std::hypot(map.m[0], map.m[3]), tall = std::hypot(map.m[1], map.m[4]);
  return wide > 0.0 ? tall / wide : 1.0;
}

}  // namespace facsimile::motion
