#include "flow/peers.h"

#include <opencv2/video/tracking.hpp>

#include "io/mat_convert.h"

namespace facsimile::flow::peers {

namespace {
cv::Mat to8(const ImageF& gray) { return io::toMat8(gray); }
}  // namespace

ImageF disMedium(const ImageF& gray1, const ImageF& gray2) {
  auto dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
  cv::Mat flow;
  dis->calc(to8(gray1), to8(gray2), flow);
  return io::fromMatF(flow);
}

ImageF farneback(const ImageF& gray1, const ImageF& gray2) {
  cv::Mat flow;
  cv::calcOpticalFlowFarneback(to8(gray1), to8(gray2), flow, 0.5, 3, 15, 3, 5, 1.2, 0);
  return io::fromMatF(flow);
}

}  // namespace facsimile::flow::peers
