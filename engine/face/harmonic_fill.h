// Harmonic interpolation over the face mesh (paper §3.2: "the remaining vertices are
// interpolated" from the key points the Action Units move). Given displacements of
// the pinned (key) vertices, every free vertex gets the weighted mean of its
// neighbours' displacements: a discrete Laplace equation, solved exactly.
//
// Why harmonic and not RBF/Gaussian weights: the interpolation runs over the mesh's
// own edges, so it only travels through skin that is connected. The lips and the
// lids are separate vertex rows meeting only at their corners, and every lip and lid
// row is itself a key, so moving the upper lip cannot drag the lower one and moving
// an upper lid cannot move the lower one, while a Euclidean RBF would leak straight
// across the mouth gap and the eye opening. The weights are positive (inverse edge
// lengths), so each free displacement is a convex combination of the keys' (the
// maximum principle): no overshoot, and forehead skin between a raised brow and the
// fixed hairline ramps smoothly from one to the other.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

#include "face/face_mesh.h"

namespace facsimile::face {

class HarmonicFill {
 public:
  // `pinned[v]` marks the vertices whose displacement is given. Throws Error if some
  // free vertex is connected to no pinned one (its displacement would be undefined).
  HarmonicFill(const FaceMesh& mesh, const std::vector<bool>& pinned);

  // Displacements of all vertices: the pinned ones as given in `keys` (entries of
  // free vertices are ignored), the free ones solved for.
  [[nodiscard]] std::vector<glm::dvec3> fill(const std::vector<glm::dvec3>& keys) const;

 private:
  std::vector<uint32_t> free_;                               // free vertex of each unknown
  std::vector<int> unknown_;                                 // unknown of each vertex, -1 if pinned
  std::vector<std::vector<std::pair<uint32_t, double>>> edges_;  // weighted neighbours per vertex
  Eigen::LLT<Eigen::MatrixXd> factor_;                       // of the free-free block, A = L Lᵀ
};

}  // namespace facsimile::face
