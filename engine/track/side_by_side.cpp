#include "track/side_by_side.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace facsimile::track {

namespace {

int faceWidthAt(cv::Size frame, cv::Size face) {
  return std::max(1, static_cast<int>(std::lround(static_cast<double>(face.width) * frame.height / face.height)));
}

}  // namespace

cv::Size sideBySideSize(cv::Size frame, cv::Size face) {
  return {2 * frame.width + faceWidthAt(frame, face), frame.height};
}

void composeSideBySide(const cv::Mat& input, const cv::Mat& overlay, const cv::Mat& face, cv::Mat& out) {
  if (input.size() != overlay.size() || input.type() != CV_8UC3 || overlay.type() != CV_8UC3 || face.type() != CV_8UC3)
    throw Error("composeSideBySide: expected 8-bit BGR pictures, input and overlay of one size");
  const cv::Size frame = input.size();
  out.create(sideBySideSize(frame, face.size()), CV_8UC3);
  input.copyTo(out(cv::Rect(0, 0, frame.width, frame.height)));
  overlay.copyTo(out(cv::Rect(frame.width, 0, frame.width, frame.height)));
  const cv::Rect right(2 * frame.width, 0, out.cols - 2 * frame.width, frame.height);
  if (face.size() == right.size()) {
    face.copyTo(out(right));
  } else {
    cv::Mat target = out(right);
    cv::resize(face, target, right.size(), 0, 0, cv::INTER_AREA);
  }
}

}  // namespace facsimile::track
