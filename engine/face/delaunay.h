// Delaunay triangulation of a 2D point set: the generic face's skin between its
// structured parts (eyes, mouth) is filled by it.
//
// A thin wrapper over OpenCV's cv::Subdiv2D (imgproc; Guibas & Stolfi quad-edges,
// incremental insertion), so that no triangulation is hand-written here. What the
// wrapper adds is the contract the generator needs: triangles as index triples into
// the input (taken from the vertex ids insert() returns, never by comparing float
// coordinates), Subdiv2D's three outer virtual vertices dropped, every triangle
// counter-clockwise, and a check that the result covers the convex hull of the
// points. The insertion order is the input order, so the result is deterministic.
#pragma once

#include <glm/vec2.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace facsimile::face {

// Triangles as triples of indices into `points`, counter-clockwise. Throws Error if
// fewer than three points are given, two points coincide (at Subdiv2D's float
// precision), or the points are too degenerate for a triangulation of their hull.
std::vector<std::array<uint32_t, 3>> delaunayTriangulate(const std::vector<glm::dvec2>& points);

}  // namespace facsimile::face
