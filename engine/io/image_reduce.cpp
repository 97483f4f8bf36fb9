#include "io/image_reduce.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace facsimile::io {

void reduceImage(const cv::Mat& src, cv::Mat& dst, cv::Size size, cv::Mat& scratch) {
  const int k = std::max(1, std::min(src.cols / std::max(1, size.width), src.rows / std::max(1, size.height)));
  if (k == 1) {
    cv::resize(src, dst, size, 0, 0, cv::INTER_LINEAR);
    return;
  }
  cv::resize(src, scratch, cv::Size(src.cols / k, src.rows / k), 0, 0, cv::INTER_AREA);
  if (scratch.size() == size) scratch.copyTo(dst);
  else cv::resize(scratch, dst, size, 0, 0, cv::INTER_LINEAR);
}

}  // namespace facsimile::io
