// Smooth per-vertex normals of a (deformed) face: what the renderer lights the
// textured mode with and what the glTF export writes, computed by one function so
// that the exported face is lit as the rendered one.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace facsimile::face {

// Area-weighted vertex normals: the sum of the (unnormalised) cross products of the
// triangles around each vertex, normalised; a vertex on no triangle (or only on
// degenerate ones) gets +z, towards the viewer. `normals` must have one per position.
void vertexNormals(std::span<const glm::vec3> positions, std::span<const uint32_t> triangles,
                   std::span<glm::vec3> normals);
std::vector<glm::vec3> vertexNormals(std::span<const glm::vec3> positions, std::span<const uint32_t> triangles);

}  // namespace facsimile::face
