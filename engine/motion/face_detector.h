// Automatic region initialisation (`track --init auto`): OpenCV's Haar cascades from
// Debian's opencv-data for the face, the eyes and the mouth (the smile cascade;
// OpenCV 4 ships no mouth cascade of its own), with anthropometric placement inside
// the face box for every feature its detector does not find. Measured on a 400×300
// webcam video with a face about 120 px wide: the face cascade finds the face, the
// eye cascade no eyes — so the fallback is the common case, not the exception.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>
#include <optional>
#include <string>
#include <utility>

#include "motion/face_regions.h"

namespace facsimile::motion {

struct Detection {
  FaceRegions regions;
  cv::Rect face;
  bool eyesFound = false, mouthFound = false;
};

class FaceDetector {
 public:
  // Loads the cascades; InputError naming the missing file and the package if absent.
  FaceDetector();

  // The largest face in a colour or grey 8-bit frame; false when there is none.
  // A frame taller than kSearchHeight is searched reduced to that height (the
  // cascades' smallest face is an eighth of the frame, so they find the same faces),
  // and the regions are scaled back: a 4K frame costs what a 480-line one does.
  bool detect(const cv::Mat& frame, Detection& out);
  static constexpr int kSearchHeight = 480;

 private:
  bool detectAtSize(const cv::Mat& frame, Detection& out);
  // The eye cascade's largest eye each side of `face`'s midline within `band` of the
  // equalised `gray`: the subject's left and right, or none unless both are found.
  std::optional<std::pair<cv::Rect, cv::Rect>> findEyes(const cv::Mat& gray, const cv::Rect& face, const cv::Rect& band);
  cv::Mat reduced_, scratch_;
  cv::CascadeClassifier face_, eye_, mouth_;
};

}  // namespace facsimile::motion
