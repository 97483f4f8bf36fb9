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

}  // namespace facsimile::render
