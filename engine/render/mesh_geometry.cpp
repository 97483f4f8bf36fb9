#include "render/mesh_geometry.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <utility>

namespace facsimile::render {

std::vector<uint32_t> uniqueEdges(std::span<const uint32_t> triangles) {
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  edges.reserve(triangles.size());
  for (size_t t = 0; t + 2 < triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = triangles[t + k], b = triangles[t + (k + 1) % 3];
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<uint32_t> pairs;
  pairs.reserve(2 * edges.size());
  for (const auto& [a, b] : edges) pairs.push_back(a), pairs.push_back(b);
  return pairs;
}

void vertexNormals(std::span<const glm::vec3> positions, std::span<const uint32_t> triangles,
                   std::span<glm::vec3> normals) {
  std::fill(normals.begin(), normals.end(), glm::vec3(0.0f));
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
    // |cross| is twice the area: larger triangles weigh more.
    const glm::vec3 n = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
    normals[a] += n, normals[b] += n, normals[c] += n;
  }
  for (glm::vec3& n : normals) {
    const float length = glm::length(n);
    n = length > 1e-20f ? n / length : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

}  // namespace facsimile::render
