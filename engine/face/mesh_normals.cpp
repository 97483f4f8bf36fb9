#include "face/mesh_normals.h"

#include <algorithm>
#include <glm/geometric.hpp>

namespace facsimile::face {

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

std::vector<glm::vec3> vertexNormals(std::span<const glm::vec3> positions, std::span<const uint32_t> triangles) {
  std::vector<glm::vec3> normals(positions.size());
  vertexNormals(positions, triangles, normals);
  return normals;
}

}  // namespace facsimile::face
