// FaceMesh — the generic face and every face made from it: a triangle mesh with
// texture coordinates, what each vertex belongs to, and named feature points.
//
// Coordinates ("face units"): x to the viewer's right (the subject's left), y up,
// z towards the viewer; the neutral face is centred on the origin and about 2 units
// tall (chin to hairline). Triangles are counter-clockwise seen from the front.
// Texture coordinates put (0,0) at the top-left of the texture, as images are stored.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace facsimile::face {

// What a vertex belongs to: the renderer colours the mouth's interior and the
// eyeballs, the property tests tell lips and lids apart.
enum class Part : uint8_t {
  Skin,
  Brow,
  UpperLid,
  LowerLid,
  Eyeball,
  UpperLip,
  LowerLip,
  MouthInterior,
  Nose,
};
std::string_view partName(Part part);

// Where on the face a vertex lies (subject's left = +x). Parts say what a vertex is,
// regions where it is; the sidecar of assets/face/ lists both.
enum class Region : uint8_t {
  Forehead,
  BrowLeft,
  BrowRight,
  EyeLeft,
  EyeRight,
  Nose,
  CheekLeft,
  CheekRight,
  UpperLip,
  LowerLip,
  MouthInterior,
  Chin,
  JawLeft,
  JawRight,
};
std::string_view regionName(Region region);

// A named, ordered row of vertices of the generic face (a lid margin from the inner
// to the outer corner, a lip from the right corner to the left one, ...): the Action
// Units are defined as displacements of these rows (face/au_catalog.cpp).
struct VertexRow {
  std::string name;
  std::vector<uint32_t> vertices;
};

struct FeaturePoint {
  std::string name;  // e.g. "brow_left_inner", "contour_03" (see face/feature_points.h)
  uint32_t vertex;   // index into FaceMesh::positions
};

struct FaceMesh {
  std::vector<glm::vec3> positions;    // neutral shape, face units
  std::vector<glm::vec2> uvs;          // one per vertex
  std::vector<uint32_t> indices;       // triangles, 3 per face, counter-clockwise from +z
  std::vector<Part> parts;             // one per vertex
  std::vector<FeaturePoint> features;  // the 39 fitting points first, then measurement points
  std::vector<Region> regions;         // one per vertex
  std::vector<VertexRow> rows;         // the key rows the Action Units move (face/generic_face.h)

  [[nodiscard]] size_t vertexCount() const { return positions.size(); }
  [[nodiscard]] size_t triangleCount() const { return indices.size() / 3; }
  // The vertex of a named feature point; throws Error naming it if there is none.
  [[nodiscard]] uint32_t vertex(std::string_view featureName) const;
  [[nodiscard]] const glm::vec3& point(std::string_view featureName) const { return positions[vertex(featureName)]; }
  // The vertices of a named row; throws Error naming it if there is none.
  [[nodiscard]] const std::vector<uint32_t>& row(std::string_view rowName) const;
};

}  // namespace facsimile::face
