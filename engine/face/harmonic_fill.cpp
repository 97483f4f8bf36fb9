// The discrete Laplace equation of harmonic_fill.h: for each free vertex i,
// Σ_j w_ij (x_i - x_j) = 0 with w_ij = 1/|p_i - p_j|, the pinned x_j given. The
// free-free block is symmetric positive definite when every free vertex reaches a
// pinned one, and small (~150 unknowns), so it is factored once by dense Cholesky
// and each Action Unit costs three triangular solves.
#include "face/harmonic_fill.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <set>
#include <string>

#include "core/error.h"

namespace facsimile::face {

HarmonicFill::HarmonicFill(const FaceMesh& mesh, const std::vector<bool>& pinned)
    : unknown_(mesh.vertexCount(), -1), edges_(mesh.vertexCount()) {
  if (pinned.size() != mesh.vertexCount()) throw Error("harmonic fill: one pinned flag per vertex needed");
  std::set<std::pair<uint32_t, uint32_t>> seen;
  for (size_t t = 0; t < mesh.triangleCount(); ++t)
    for (int e = 0; e < 3; ++e) {
      uint32_t a = mesh.indices[3 * t + e], b = mesh.indices[3 * t + (e + 1) % 3];
      if (a > b) std::swap(a, b);
      if (!seen.insert({a, b}).second) continue;
      const double w = 1.0 / glm::length(glm::dvec3(mesh.positions[a]) - glm::dvec3(mesh.positions[b]));
      edges_[a].push_back({b, w});
      edges_[b].push_back({a, w});
    }
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v)
    if (!pinned[v]) {
      unknown_[v] = static_cast<int>(free_.size());
      free_.push_back(v);
    }
  const size_t n = free_.size();
  std::vector<double> a(n * n, 0.0);
  for (size_t i = 0; i < n; ++i)
    for (const auto& [j, w] : edges_[free_[i]]) {
      a[i * n + i] += w;
      if (unknown_[j] >= 0) a[i * n + unknown_[j]] -= w;
    }
  // In-place Cholesky, A = L Lᵀ.
  for (size_t j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (size_t k = 0; k < j; ++k) d -= a[j * n + k] * a[j * n + k];
    if (d <= 1e-12)
      throw Error("harmonic fill: free vertex " + std::to_string(free_[j]) + " is not connected to any key vertex");
    a[j * n + j] = std::sqrt(d);
    for (size_t i = j + 1; i < n; ++i) {
      double s = a[i * n + j];
      for (size_t k = 0; k < j; ++k) s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / a[j * n + j];
    }
  }
  cholesky_ = std::move(a);
}

std::vector<glm::dvec3> HarmonicFill::fill(const std::vector<glm::dvec3>& keys) const {
  if (keys.size() != unknown_.size()) throw Error("harmonic fill: one key displacement per vertex needed");
  std::vector<glm::dvec3> out = keys;
  const size_t n = free_.size();
  std::vector<glm::dvec3> b(n, glm::dvec3(0.0));
  for (size_t i = 0; i < n; ++i)
    for (const auto& [j, w] : edges_[free_[i]])
      if (unknown_[j] < 0) b[i] += w * keys[j];
  // L y = b, then Lᵀ x = y.
  for (size_t i = 0; i < n; ++i) {
    glm::dvec3 s = b[i];
    for (size_t k = 0; k < i; ++k) s -= cholesky_[i * n + k] * b[k];
    b[i] = s / cholesky_[i * n + i];
  }
  for (size_t i = n; i-- > 0;) {
    glm::dvec3 s = b[i];
    for (size_t k = i + 1; k < n; ++k) s -= cholesky_[k * n + i] * b[k];
    b[i] = s / cholesky_[i * n + i];
  }
  for (size_t i = 0; i < n; ++i) out[free_[i]] = b[i];
  return out;
}

}  // namespace facsimile::face
