// What the renderer derives from a triangle mesh on the CPU: its unique edges (the
// wireframe is a line list, so no fillModeNonSolid feature is needed). Smooth
// normals for the textured mode come from face/mesh_normals.h.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace facsimile::render {

// Every edge of the triangles once, as index pairs (lower index first), sorted.
std::vector<uint32_t> uniqueEdges(std::span<const uint32_t> triangles);

}  // namespace facsimile::render
