// The discrete Laplace equation of harmonic_fill.h: for each free vertex i,
// Σ_j w_ij (x_i - x_j) = 0 with w_ij = 1/|p_i - p_j|, the pinned x_j given. The
// free-free block is symmetric positive definite when every free vertex reaches a
// pinned one, and small (~150 unknowns), so it is factored once by dense Cholesky
// (Eigen's LLT) and each Action Unit costs two triangular solves for its three axes.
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
  // Every free vertex must reach a pinned one through the mesh's edges, or the block
  // is singular and its displacement undefined: found by a walk from the pinned ones.
  std::vector<bool> reached = pinned;
  std::vector<uint32_t> frontier;
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v)
    if (pinned[v]) frontier.push_back(v);
  while (!frontier.empty()) {
    const uint32_t v = frontier.back();
    frontier.pop_back();
    for (const auto& [j, w] : edges_[v])
      if (!reached[j]) reached[j] = true, frontier.push_back(j);
  }
  for (uint32_t v : free_)
    if (!reached[v]) throw Error("harmonic fill: free vertex " + std::to_string(v) + " is not connected to any key vertex");
  const Eigen::Index n = static_cast<Eigen::Index>(free_.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (const auto& [j, w] : edges_[free_[i]]) {
      a(i, i) += w;
      if (unknown_[j] >= 0) a(i, unknown_[j]) -= w;
    }
  factor_.compute(a);
  if (factor_.info() != Eigen::Success) throw Error("harmonic fill: the free vertices' system is not positive definite");
}

std::vector<glm::dvec3> HarmonicFill::fill(const std::vector<glm::dvec3>& keys) const {
  if (keys.size() != unknown_.size()) throw Error("harmonic fill: one key displacement per vertex needed");
  std::vector<glm::dvec3> out = keys;
  const Eigen::Index n = static_cast<Eigen::Index>(free_.size());
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 3);  // x, y, z: one right-hand side each
  for (Eigen::Index i = 0; i < n; ++i)
    for (const auto& [j, w] : edges_[free_[i]])
      if (unknown_[j] < 0)
        for (int c = 0; c < 3; ++c) b(i, c) += w * keys[j][c];
  const Eigen::MatrixXd x = factor_.solve(b);
  for (Eigen::Index i = 0; i < n; ++i) out[free_[i]] = {x(i, 0), x(i, 1), x(i, 2)};
  return out;
}

}  // namespace facsimile::face
