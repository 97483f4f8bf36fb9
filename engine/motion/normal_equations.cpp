#include "motion/normal_equations.h"

#include <cmath>

namespace facsimile::motion {

NormalEquations::NormalEquations(int unknowns) : n_(unknowns) {
  for (int i = 0; i < n_; ++i) uIndex_[uCount_++] = vIndex_[vCount_++] = i;
}

NormalEquations::NormalEquations(ModelKind kind) : n_(parameterCount(kind)), haveKind_(true), kind_(kind) {
  for (int i : {0, 1, 2}) uIndex_[uCount_++] = i;
  for (int i : {3, 4, 5}) vIndex_[vCount_++] = i;
  for (int i = 6; i < n_; ++i) {
    if (kind == ModelKind::Planar) uIndex_[uCount_++] = i;
    vIndex_[vCount_++] = i;
  }
}

namespace {

// H += Aᵀ W A and g += Aᵀ W b over the upper triangle, with A's two rows u and v:
// wuu·u uᵀ + wvv·v vᵀ + wuv·(u vᵀ + v uᵀ). Index lists are ascending, so a row's
// own product covers the upper triangle from q = p on. Every entry gets its terms
// in the same order whatever the lists are (variables or constants).
template <typename Index>
void accumulate(double* h, double* g, const Index& uIndex, int uCount, const Index& vIndex, int vCount,
                const double* uRow, const double* vRow, double bu, double bv, double wuu, double wuv, double wvv) {
  constexpr int kStride = kMaxParameters;
  auto square = [&](const Index& index, int count, const double* a, double weight) {
    for (int p = 0; p < count; ++p) {
      const int i = index[p];
      const double wa = weight * a[i];
      double* row = &h[i * kStride];
      for (int q = p; q < count; ++q) row[index[q]] += wa * a[index[q]];
    }
  };
  auto cross = [&](const Index& ia, int na, const double* a, const Index& ib, int nb, const double* b, double weight) {
    for (int p = 0; p < na; ++p) {
      const int i = ia[p];
      const double wa = weight * a[i];
      for (int q = 0; q < nb; ++q) {
        const int j = ib[q];
        if (j >= i) h[i * kStride + j] += wa * b[j];
      }
    }
  };
  square(uIndex, uCount, uRow, wuu);
  square(vIndex, vCount, vRow, wvv);
  if (wuv != 0.0) {
    cross(uIndex, uCount, uRow, vIndex, vCount, vRow, wuv);
    cross(vIndex, vCount, vRow, uIndex, uCount, uRow, wuv);
  }
  for (int p = 0; p < uCount; ++p) g[uIndex[p]] += (wuu * bu + wuv * bv) * uRow[uIndex[p]];
  for (int p = 0; p < vCount; ++p) g[vIndex[p]] += (wuv * bu + wvv * bv) * vRow[vIndex[p]];
}

// The region models' index lists (the constructor's), as constants: the loops above
// unroll and a region fit's pixel costs a third of the time.
template <ModelKind Kind>
struct Rows;
template <>
struct Rows<ModelKind::Affine> {
  static constexpr std::array<int, 3> u{0, 1, 2}, v{3, 4, 5};
};
template <>
struct Rows<ModelKind::Planar> {
  static constexpr std::array<int, 5> u{0, 1, 2, 6, 7}, v{3, 4, 5, 6, 7};
};
template <>
struct Rows<ModelKind::AffineCurvature> {
  static constexpr std::array<int, 3> u{0, 1, 2};
  static constexpr std::array<int, 4> v{3, 4, 5, 6};
};

}  // namespace

template <ModelKind Kind>
void NormalEquations::addRows(const double* uRow, const double* vRow, double bu, double bv, double wuu, double wuv,
                              double wvv) {
  using R = Rows<Kind>;
  constexpr int uCount = static_cast<int>(R::u.size()), vCount = static_cast<int>(R::v.size());
  // One index type for both lists: the shorter padded (its padding never read).
  constexpr int longest = uCount > vCount ? uCount : vCount;
  static constexpr auto pad = [](const auto& list) {
    std::array<int, longest> out{};
    for (size_t k = 0; k < list.size(); ++k) out[k] = list[k];
    return out;
  };
  static constexpr std::array<int, longest> u = pad(R::u), v = pad(R::v);
  accumulate(h_.data(), g_.data(), u, uCount, v, vCount, uRow, vRow, bu, bv, wuu, wuv, wvv);
}

void NormalEquations::add(const double* uRow, const double* vRow, double bu, double bv, double wuu, double wuv,
                          double wvv) {
  if (haveKind_) {
    switch (kind_) {
      case ModelKind::Affine: return addRows<ModelKind::Affine>(uRow, vRow, bu, bv, wuu, wuv, wvv);
      case ModelKind::Planar: return addRows<ModelKind::Planar>(uRow, vRow, bu, bv, wuu, wuv, wvv);
      case ModelKind::AffineCurvature:
        return addRows<ModelKind::AffineCurvature>(uRow, vRow, bu, bv, wuu, wuv, wvv);
    }
  }
  accumulate(h_.data(), g_.data(), uIndex_, uCount_, vIndex_, vCount_, uRow, vRow, bu, bv, wuu, wuv, wvv);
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
