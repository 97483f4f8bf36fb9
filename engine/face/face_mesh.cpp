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

uint32_t FaceMesh::vertex(std::string_view featureName) const {
  for (const FeaturePoint& f : features)
    if (f.name == featureName) return f.vertex;
  throw Error("face mesh: no feature point named '" + std::string(featureName) + "'");
}

}  // namespace facsimile::face
