#include "motion/normal_equations.h"

#include <cmath>

namespace facsimile::motion {

NormalEquations::NormalEquations(int unknowns) : n_(unknowns) {}

void NormalEquations::add(const double* uRow, const double* vRow, double bu, double bv, double wuu, double wuv,
                          double wvv) {
  // W·A row by row: (W A)_k = [wuu·u_k + wuv·v_k, wuv·u_k + wvv·v_k].
  for (int i = 0; i < n_; ++i) {
    const double wu = wuu * uRow[i] + wuv * vRow[i];
    const double wv = wuv * uRow[i] + wvv * vRow[i];
    for (int j = i; j < n_; ++j) h_[i * kMaxParameters + j] += wu * uRow[j] + wv * vRow[j];
    g_[i] += wu * bu + wv * bv;
  }
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < i; ++j) h_[i * kMaxParameters + j] = h_[j * kMaxParameters + i];
}

CgSolution conjugateGradient(const NormalEquations& eq, const double* theta0, double tolerance, int maxIterations) {
  const int n = eq.unknowns();
  if (maxIterations <= 0) maxIterations = 4 * n;
  CgSolution s;
  std::array<double, kMaxParameters> r{}, z{}, d{}, hd{}, inverseDiagonal{};
  double gNorm = 0.0;
  for (int i = 0; i < n; ++i) {
    s.theta[i] = theta0[i];
    gNorm += eq.g(i) * eq.g(i);
    inverseDiagonal[i] = eq.h(i, i) > 0.0 ? 1.0 / eq.h(i, i) : 1.0;
  }
  gNorm = std::sqrt(gNorm);
  auto residual = [&] {
    double norm = 0.0;
    for (int i = 0; i < n; ++i) {
      double sum = eq.g(i);
      for (int j = 0; j < n; ++j) sum -= eq.h(i, j) * s.theta[j];
      r[i] = sum;
      norm += sum * sum;
    }
    return std::sqrt(norm);
  };
  const double goal = tolerance * (gNorm > 0.0 ? gNorm : 1.0);
  double rNorm = residual();
  double rz = 0.0;
  for (int i = 0; i < n; ++i) {
    z[i] = inverseDiagonal[i] * r[i];
    d[i] = z[i];
    rz += r[i] * z[i];
  }
  while (rNorm > goal && s.iterations < maxIterations) {
    double dHd = 0.0;
    for (int i = 0; i < n; ++i) {
      double sum = 0.0;
      for (int j = 0; j < n; ++j) sum += eq.h(i, j) * d[j];
      hd[i] = sum;
      dHd += d[i] * sum;
    }
    if (!(dHd > 0.0)) break;  // singular along d: nothing more to gain
    const double alpha = rz / dHd;
    for (int i = 0; i < n; ++i) s.theta[i] += alpha * d[i];
    ++s.iterations;
    // Every n steps the residual is recomputed from scratch, so that rounding in the
    // recurrence cannot stall the last digits.
    if (s.iterations % n == 0) {
      rNorm = residual();
    } else {
      rNorm = 0.0;
      for (int i = 0; i < n; ++i) {
        r[i] -= alpha * hd[i];
        rNorm += r[i] * r[i];
      }
      rNorm = std::sqrt(rNorm);
    }
    double rzNext = 0.0;
    for (int i = 0; i < n; ++i) {
      z[i] = inverseDiagonal[i] * r[i];
      rzNext += r[i] * z[i];
    }
    if (s.iterations % n == 0) {
      for (int i = 0; i < n; ++i) d[i] = z[i];  // restart
    } else {
      const double beta = rzNext / rz;
      for (int i = 0; i < n; ++i) d[i] = z[i] + beta * d[i];
    }
    rz = rzNext;
  }
  s.converged = rNorm <= goal;
  return s;
}

}  // namespace facsimile::motion
