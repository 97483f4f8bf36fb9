// The 39 fitting points of a photo that comes without a .pts file: OpenCV's Haar
// cascades (motion/face_detector.h: the largest face, its eyes and mouth where the
// cascades find them, face-box proportions where not), then the generic face's own
// 39 points carried into the photo by the affine map that takes its eye centres and
// mouth centre onto the detected ones. A rough start — the face's proportions are the
// generic's, not the person's — for when no landmark detector was run.
#pragma once

#include <string>

#include "core/image_rgba.h"
#include "face/face_mesh.h"
#include "fit/landmark_map.h"

namespace facsimile::fit {

struct DetectedPoints {
  FittingPoints points{};
  int faceX = 0, faceY = 0, faceWidth = 0, faceHeight = 0;  // the cascade's face box
  bool eyesFound = false, mouthFound = false;
};

// InputError "'<photoName>': no face found; give its points with --points F.pts"
// when the face cascade finds nothing.
DetectedPoints detectFittingPoints(const ImageRGBA& photo, const face::FaceMesh& generic, const std::string& photoName);

}  // namespace facsimile::fit
