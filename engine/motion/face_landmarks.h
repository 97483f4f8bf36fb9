// The face's 68 landmarks (the iBUG 300-W layout OpenFace's users know) in a frame,
// by dlib's shape predictor (Kazemi & Sullivan, "One millisecond face alignment with
// an ensemble of regression trees", 2014) with the model Debian's libdlib-data ships.
//
// The regions are the paper's and are tracked by the flow; the landmarks are a second,
// independent look at the same face, found afresh each frame (`track --init auto`):
// they confirm a closure one eye's picture reads alone, and give the brows' heights
// and the mouth's width (motion/action_units.h), the 3D face's fitting points
// (track/face_animator.h) and regions.json's landmarks. On real faces their eyes
// close with the lids: the eye aspect ratio (Soukupová & Čech 2016) falls to 0.3-0.6
// of its median through every closure of cap13_edit2 and Megamind, and stays above
// 0.7 where an eye's picture has changed for another reason (a head turned from
// three-quarter to frontal, glints on glasses) — see docs/real_faces.md. On the
// closed loop's renders they do not follow the lids.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "motion/region_pixels.h"

namespace dlib {
class shape_predictor;
}

namespace facsimile::motion {

using Landmarks = std::array<Point, 68>;

// A square round a face as dlib's face detector draws it, the box the predictor was
// trained from.
struct FaceSquare {
  Point centre;
  double side = 0.0;
};

class LandmarkDetector {
 public:
  static constexpr const char* kDefaultModel = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
  // Loads the model (about a second); InputError naming the file and the package if
  // it cannot.
  explicit LandmarkDetector(const std::string& modelPath = kDefaultModel);
  ~LandmarkDetector();
  LandmarkDetector(LandmarkDetector&&) noexcept;
  LandmarkDetector& operator=(LandmarkDetector&&) noexcept;

  // The landmarks of the face in `image` (one channel, grey levels 0-255) inside
  // `square`. The predictor returns whole pixels of the image it runs on; a square
  // under kDetailSide px is enlarged to it first, so that small faces are located to
  // a fraction of a pixel.
  [[nodiscard]] Landmarks locate(const ImageF& image, const FaceSquare& square) const;
  static constexpr double kDetailSide = 240.0;
  // From a square that is not the detector's (the face cascade's box): located, then
  // located again in the square round those points (squareAround).
  [[nodiscard]] Landmarks locateFromRough(const ImageF& image, const FaceSquare& rough) const;

 private:
  std::unique_ptr<dlib::shape_predictor> predictor_;
};

// The square dlib's detector draws round a face with these landmarks: 2.3 times the
// eyes' distance from the mouth wide, on the inner points' centre (measured on
// cap13_edit2 and Megamind: 2.0-2.6, the centre within 0.2 of that distance).
FaceSquare squareAround(const Landmarks& points);
// The square round a face quad (top-left, top-right, bottom-right, bottom-left) from
// the face cascade's box: its box, as wide as tall. For the first frame; the
// landmarks found in it give a better one (squareAround).
FaceSquare squareOfQuad(const std::vector<Point>& quad);

// Whether `square` (round a face's landmarks) is the face `face` is the square of:
// more than half and less than twice its side, its centre within half a side of it.
// Landmarks whose square is not have left that face.
bool onFace(const FaceSquare& square, const FaceSquare& face);

// Eye `e`'s aspect ratio (0 the subject's left: points 42-47, 1 the right: 36-41): the
// lids' two distances over twice the corners' — about 0.3 open, half that shut.
double eyeAspect(const Landmarks& points, int e);
// The mouth's corners' distance (points 48, 54) over the eyes' centres' (0 for eyes
// on each other).
double mouthOverEyes(const Landmarks& points);
// The distance of the eyes' centres (the means of each eye's six points).
double eyesDistance(const Landmarks& points);
// The brows' mean heights over the eye line (the line through the eyes' centres), in
// the eyes' distances: their inner parts (points 20-23), outer ends (17, 18, 25,
// 26) and whole (17-26) — what docs/real_faces.md's evaluation measures.
struct BrowHeights {
  double inner = 0.0, outer = 0.0, whole = 0.0;
};
BrowHeights browHeights(const Landmarks& points);
// Each brow's alone, over the same eye line: the subject's left (points 22-26: inner
// 22, 23, outer 25, 26), then right (17-21: inner 20, 21, outer 17, 18).
std::array<BrowHeights, 2> browHeightsBySide(const Landmarks& points);

}  // namespace facsimile::motion
