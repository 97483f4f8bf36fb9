// Linear least squares in at most kMaxParameters unknowns, as the normal equations
// H θ = g accumulated one weighted residual at a time, and solved by conjugate
// gradient from a starting point (paper eq. 26-27: E is quadratic in the model's
// parameters, so CG on the normal equations is exact in ≤ dim steps).
#pragma once

#include <array>

#include "motion/model.h"

namespace facsimile::motion {

class NormalEquations {
 public:
  // Any linear model in `unknowns` parameters, or one of the region models, whose
  // rows' zeros (u does not depend on a3..a5, v not on a0..a2) are skipped.
  explicit NormalEquations(int unknowns);
  explicit NormalEquations(ModelKind kind);

  // One pixel's residual (uRow·θ - bu, vRow·θ - bv) weighted by the symmetric 2×2
  // W = [[wuu, wuv], [wuv, wvv]]: adds Aᵀ W A to H and Aᵀ W b to g.
  void add(const double* uRow, const double* vRow, double bu, double bv, double wuu, double wuv, double wvv);

  [[nodiscard]] int unknowns() const { return n_; }
  [[nodiscard]] double h(int row, int column) const {
    return row <= column ? h_[row * kMaxParameters + column] : h_[column * kMaxParameters + row];
  }
  [[nodiscard]] double g(int row) const { return g_[row]; }

 private:
  // add() for one region model, its index lists constants (the same sums).
  template <ModelKind Kind>
  void addRows(const double* uRow, const double* vRow, double bu, double bv, double wuu, double wuv, double wvv);

  int n_;
  // The region model, whose add() runs with constant index lists; none: any model.
  bool haveKind_ = false;
  ModelKind kind_ = ModelKind::Affine;
  // Indices where the u and v rows may be non-zero (all of them when unknown).
  std::array<int, kMaxParameters> uIndex_{}, vIndex_{};
  int uCount_ = 0, vCount_ = 0;
  std::array<double, kMaxParameters * kMaxParameters> h_{};  // upper triangle
  std::array<double, kMaxParameters> g_{};
};

struct CgSolution {
  std::array<double, kMaxParameters> theta{};
  int iterations = 0;
  bool converged = false;
};

// Conjugate gradient with a Jacobi preconditioner on H θ = g from θ0, until the
// residual is below `tolerance` relative to |g| or after `maxIterations` (the
// default, 4·dim, leaves room for rounding beyond the exact dim steps).
CgSolution conjugateGradient(const NormalEquations& equations, const double* theta0, double tolerance = 1e-13,
                             int maxIterations = 0);

}  // namespace facsimile::motion
