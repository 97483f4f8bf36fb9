#include "face/face_mesh.h"

#include "core/error.h"

namespace facsimile::face {

std::string_view partName(Part part) {
  switch (part) {
    case Part::Skin: return "skin";
    case Part::Brow: return "brow";
    case Part::UpperLid: return "upper_lid";
    case Part::LowerLid: return "lower_lid";
    case Part::Eyeball: return "eyeball";
    case Part::UpperLip: return "upper_lip";
    case Part::LowerLip: return "lower_lip";
    case Part::MouthInterior: return "mouth_interior";
    case Part::Nose: return "nose";
  }
  return "unknown";
}

std::string_view regionName(Region region) {
  switch (region) {
    case Region::Forehead: return "forehead";
    case Region::BrowLeft: return "brow_left";
    case Region::BrowRight: return "brow_right";
    case Region::EyeLeft: return "eye_left";
    case Region::EyeRight: return "eye_right";
    case Region::Nose: return "nose";
    case Region::CheekLeft: return "cheek_left";
    case Region::CheekRight: return "cheek_right";
    case Region::UpperLip: return "upper_lip";
    case Region::LowerLip: return "lower_lip";
    case Region::MouthInterior: return "mouth_interior";
    case Region::Chin: return "chin";
    case Region::JawLeft: return "jaw_left";
    case Region::JawRight: return "jaw_right";
  }
  return "unknown";
}

const std::vector<uint32_t>& FaceMesh::row(std::string_view rowName) const {
  for (const VertexRow& r : rows)
    if (r.name == rowName) return r.vertices;
  throw Error("face mesh: no vertex row named '" + std::string(rowName) + "'");
}

uint32_t FaceMesh::vertex(std::string_view featureName) const {
  for (const FeaturePoint& f : features)
    if (f.name == featureName) return f.vertex;
  throw Error("face mesh: no feature point named '" + std::string(featureName) + "'");
}

}  // namespace facsimile::face
