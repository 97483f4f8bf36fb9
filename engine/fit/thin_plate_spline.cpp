// Bookstein 1989, "Principal warps: thin-plate splines and the decomposition of
// deformations", IEEE PAMI 11(6), eq. 1-4.
#include "fit/thin_plate_spline.h"

#include <Eigen/Dense>
#include <cmath>

#include "core/error.h"

namespace facsimile::fit {

namespace {

// U(r) = r² log r², written on r² so no square root is taken; U(0) = 0.
double kernel(double r2) { return r2 > 0.0 ? r2 * std::log(r2) : 0.0; }

double distance2(glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 d = a - b;
  return d.x * d.x + d.y * d.y;
}

}  // namespace

ThinPlateSpline::ThinPlateSpline(const std::vector<glm::dvec2>& centres, const std::vector<glm::dvec2>& values)
    : centres_(centres) {
  const int n = static_cast<int>(centres.size());
  if (n < 3 || values.size() != centres.size())
    throw Error("thin-plate spline: needs three or more centres, one value each");
  // The extent of the centres sets what "coincide" means.
  double extent2 = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j) extent2 = std::max(extent2, distance2(centres[i], centres[j]));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j)
      if (distance2(centres[i], centres[j]) <= 1e-12 * extent2)
        throw Error("thin-plate spline: centres " + std::to_string(j) + " and " + std::to_string(i) + " coincide");

  // [K P; Pᵀ 0] [w; a] = [v; 0]
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + 3, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) system(i, j) = kernel(distance2(centres[i], centres[j]));
    system(i, n) = system(n, i) = 1.0;
    system(i, n + 1) = system(n + 1, i) = centres[i].x;
    system(i, n + 2) = system(n + 2, i) = centres[i].y;
    rhs(i, 0) = values[i].x;
    rhs(i, 1) = values[i].y;
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (lu.rank() < n + 3) throw Error("thin-plate spline: the centres lie on one line");
  const Eigen::MatrixXd solution = lu.solve(rhs);
  weights_.resize(n);
  for (int i = 0; i < n; ++i) weights_[i] = {solution(i, 0), solution(i, 1)};
  for (int k = 0; k < 3; ++k) affine_[k] = {solution(n + k, 0), solution(n + k, 1)};
}

glm::dvec2 ThinPlateSpline::operator()(glm::dvec2 x) const {
  glm::dvec2 value = affine_[0] + affine_[1] * x.x + affine_[2] * x.y;
  for (size_t i = 0; i < centres_.size(); ++i) value += weights_[i] * kernel(distance2(x, centres_[i]));
  return value;
}

}  // namespace facsimile::fit
