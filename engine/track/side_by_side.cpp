#include "track/side_by_side.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/image_reduce.h"
#include "track/region_overlay.h"

namespace facsimile::track {

namespace {

cv::Size panelSize(cv::Size frame) { return reducedSize(frame, kMaxPanelHeight); }

int faceWidthAt(int height, cv::Size face) {
  return std::max(1, static_cast<int>(std::lround(static_cast<double>(face.width) * height / face.height)));
}

}  // namespace

cv::Size sideBySideSize(cv::Size frame, cv::Size face) {
  const cv::Size panel = panelSize(frame);
  return {2 * panel.width + faceWidthAt(panel.height, face), panel.height};
}

void composeSideBySide(const cv::Mat& input, const motion::FaceRegions* regions, int frame, const cv::Mat& face,
                       cv::Mat& out, cv::Mat& scratch, const motion::Landmarks* landmarks) {
  if (input.type() != CV_8UC3 || face.type() != CV_8UC3)
    throw Error("composeSideBySide: expected 8-bit BGR pictures");
  const cv::Size panel = panelSize(input.size());
  out.create(sideBySideSize(input.size(), face.size()), CV_8UC3);
  cv::Mat left = out(cv::Rect(0, 0, panel.width, panel.height));
  cv::Mat middle = out(cv::Rect(panel.width, 0, panel.width, panel.height));
  if (panel == input.size()) {
    input.copyTo(left);
    drawRegionOverlay(input, regions, frame, middle, landmarks);
  } else {
    // Reduced once; the regions and landmarks drawn on it where they lie at that size.
    io::reduceImage(input, left, panel, scratch);
    left.copyTo(middle);
    drawOverlayShapes(regions, landmarks, input.size(), frame, middle);
  }
  const cv::Rect right(2 * panel.width, 0, out.cols - 2 * panel.width, panel.height);
  if (face.size() == right.size()) {
    face.copyTo(out(right));
  } else {
    cv::Mat target = out(right);
    cv::resize(face, target, right.size(), 0, 0, cv::INTER_AREA);
  }
}

}  // namespace facsimile::track
