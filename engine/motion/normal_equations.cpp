#include "motion/normal_equations.h"

#include <cmath>

namespace facsimile::motion {

NormalEquations::NormalEquations(int unknowns) : n_(unknowns) {
  for (int i = 0; i < n_; ++i) uIndex_[uCount_++] = vIndex_[vCount_++] = i;
}

NormalEquations::NormalEquations(ModelKind kind) : n_(parameterCount(kind)) {
  for (int i : {0, 1, 2}) uIndex_[uCount_++] = i;
  for (int i : {3, 4, 5}) vIndex_[vCount_++] = i;
  for (int i = 6; i < n_; ++i) {
    if (kind == ModelKind::Planar) uIndex_[uCount_++] = i;
    vIndex_[vCount_++] = i;
  }
}

void NormalEquations::add(const double* uRow, const double* vRow, double bu, double bv, double wuu, double wuv,
                          double wvv) {
  // H += Aᵀ W A and g += Aᵀ W b over the upper triangle, with A's two rows u and v:
  // wuu·u uᵀ + wvv·v vᵀ + wuv·(u vᵀ + v uᵀ). Index lists are ascending, so a row's
  // own product covers the upper triangle from q = p on.
  auto square = [&](const std::array<int, kMaxParameters>& index, int count, const double* a, double weight) {
    for (int p = 0; p < count; ++p) {
      const int i = index[p];
      const double wa = weight * a[i];
      double* row = &h_[i * kMaxParameters];
      for (int q = p; q < count; ++q) row[index[q]] += wa * a[index[q]];
    }
  };
  auto cross = [&](const std::array<int, kMaxParameters>& ia, int na, const double* a,
                   const std::array<int, kMaxParameters>& ib, int nb, const double* b, double weight) {
    for (int p = 0; p < na; ++p) {
      const int i = ia[p];
      const double wa = weight * a[i];
      for (int q = 0; q < nb; ++q) {
        const int j = ib[q];
        if (j >= i) h_[i * kMaxParameters + j] += wa * b[j];
      }
    }
  };
  square(uIndex_, uCount_, uRow, wuu);
  square(vIndex_, vCount_, vRow, wvv);
  if (wuv != 0.0) {
    cross(uIndex_, uCount_, uRow, vIndex_, vCount_, vRow, wuv);
    cross(vIndex_, vCount_, vRow, uIndex_, uCount_, uRow, wuv);
  }
  for (int p = 0; p < uCount_; ++p) g_[uIndex_[p]] += (wuu * bu + wuv * bv) * uRow[uIndex_[p]];
  for (int p = 0; p < vCount_; ++p) g_[vIndex_[p]] += (wuv * bu + wvv * bv) * vRow[vIndex_[p]];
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
