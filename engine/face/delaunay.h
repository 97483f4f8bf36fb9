// Delaunay triangulation of a 2D point set (Bowyer 1981, Watson 1981): the generic
// face's skin between its structured parts (eyes, mouth) is filled by it.
//
// Points are inserted one by one into a super-triangle; every triangle whose
// circumcircle holds the new point is removed and the cavity re-fanned from it.
// O(n²) is nothing for the few hundred points of a face, and the insertion order is
// the input order, so the result is deterministic. Triangles come out
// counter-clockwise; those touching the super-triangle are dropped, so the result
// covers the convex hull of the points.
#pragma once

#include <glm/vec2.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace facsimile::face {

// Triangles as triples of indices into `points`, counter-clockwise. Throws Error if
// fewer than three points are given or two points coincide.
std::vector<std::array<uint32_t, 3>> delaunayTriangulate(const std::vector<glm::dvec2>& points);

}  // namespace facsimile::face
