// Where a face comes from: the generic face with its own skin texture (the default),
// a .glb written by `facsimile fit` (FaceSource::face), or a frontal photo fitted on
// the spot (FaceSource::photo, with its landmarks or the cascades). Every command and
// the tracker load a face through here, so each reads one alike.
#pragma once

#include <string>

#include "core/image_rgba.h"
#include "face/action_units.h"
#include "face/face_mesh.h"

namespace facsimile::fit {

struct FaceSource {
  std::string face;    // a .glb face; excludes photo
  std::string photo;   // a frontal photo
  std::string points;  // the photo's 68 landmarks (.pts); empty: the cascades find the features
  // Neither a face nor a photo: the generic face.
  [[nodiscard]] bool generic() const { return face.empty() && photo.empty(); }
};

struct FaceAssets {
  face::FaceMesh mesh;
  face::AuBasis basis;
  ImageRGBA texture;
  std::string description;  // one line: where the face came from
};

// The generic face fitted to `photo` (points from `points` or, empty, the cascades).
FaceAssets fitPhoto(const std::string& photo, const std::string& points);
// As the source says; InputError naming the file for anything unreadable.
FaceAssets loadFace(const FaceSource& source);

}  // namespace facsimile::fit
