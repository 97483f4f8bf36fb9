// What the renderer derives from a triangle mesh on the CPU: its unique edges (the
// wireframe is a line list, so no fillModeNonSolid feature is needed) and smooth
// per-vertex normals of a deformed shape (for the textured mode's lighting).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace facsimile::render {

// Every edge of the triangles once, as index pairs (lower index first), sorted.
std::vector<uint32_t> uniqueEdges(std::span<const uint32_t> triangles);

// Area-weighted vertex normals: the sum of the (unnormalised) cross products of the
// triangles around each vertex, normalised; a vertex on no triangle (or only on
// degenerate ones) gets +z, towards the viewer. `normals` must have one per position.
void vertexNormals(std::span<const glm::vec3> positions, std::span<const uint32_t> triangles,
                   std::span<glm::vec3> normals);

}  // namespace facsimile::render
