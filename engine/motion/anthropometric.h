// Region placement by facial proportions inside a face box (what OpenCV's frontal
// face cascade returns: about brow-top to chin, cheek to cheek), for when no feature
// detector finds an eye or a mouth, and for built-in inputs. The proportions are the
// usual neoclassical canons: eyes on the horizontal midline of the head (about 0.4
// of a cascade box down), one eye-width apart; brows a tenth of the box above them;
// the mouth at the upper third between nose and chin.
#pragma once

#include "motion/face_regions.h"

namespace facsimile::motion {

struct FaceBox {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;
};

FaceRegions anthropometricRegions(const FaceBox& box);
// The box whose anthropometricRegions face quad is (about) `faceQuad`: the face's
// box again from its tracked corners, from their bounding box.
FaceBox faceBoxOf(const std::vector<Point>& faceQuad);

// The parts of anthropometricRegions one at a time, for a detector's own box
// (an eye box from the eye cascade, a mouth box from the mouth cascade).
std::vector<Point> eyeQuad(double cx, double cy, double width, double height);
std::vector<Point> browOutline(double cx, double cy, double width, double height);
std::vector<Point> mouthOutline(double cx, double cy, double width, double height);

}  // namespace facsimile::motion
