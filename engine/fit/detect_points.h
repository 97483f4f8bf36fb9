// The 39 fitting points of a photo that comes without a .pts file: OpenCV's Haar
// cascades (motion/face_detector.h: the largest face, its eyes and mouth where the
// cascades find them, face-box proportions where not), then the generic face's own
// 39 points carried into the photo by the affine map that takes its eye centres and
// mouth centre onto the detected ones, each upper lid then moved onto the photo's. A
// rough start — the face's proportions are the generic's, not the person's — for when
// no landmark detector was run.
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

// Each eye's upper lid (eye_*_top) moved to where the photo shows it. The generic
// face's eye, carried by the three anchors, keeps the generic opening, and a person's
// eyes are often narrower (cap13_edit2's, 5 px tall at 56 px between the eyes, where
// the carried generic eye is 7): its upper margin then lies on the photo's lid, and a
// lid the 3D face raises uncovers lid skin rather than eye. In the middle third of the eye's
// width the open eye is the darkest band of the rows round it (the lash line, the
// iris); its upper edge, where the rows' mean crosses halfway between the band's
// darkest row and the skin above, is the upper margin's middle (cap13_edit2's frame
// 51: 154.4, face-api's 154.7; carried 152.1). The band's lower edge runs on into the
// shadow under the eye (162.2 against face-api's 159.5): the lower margin stays where
// it was carried. Kept only where the band makes a plausible eye: its upper edge
// within half the carried opening of the carried one and above the corners' line by
// 0.15 of it, the opening left at least 0.35 of the carried.
void fitUpperLids(const ImageRGBA& photo, FittingPoints& points);

// The narrowest face (px) a photo is fitted and textured from.
inline constexpr int kSmallestPortraitFace = 64;

// The cascades' points, their upper lids fitted to the photo (fitUpperLids).
// InputError "'<photoName>': no face found; give its points with --points F.pts"
// when the face cascade finds nothing, and one naming the photo where the face is
// narrower than kSmallestPortraitFace or shows neither eyes nor a mouth (a scene, not
// a portrait).
DetectedPoints detectFittingPoints(const ImageRGBA& photo, const face::FaceMesh& generic, const std::string& photoName);

}  // namespace facsimile::fit
