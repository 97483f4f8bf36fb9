#include "io/mat_convert.h"

#include <cstring>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace facsimile::io {

ImageF toGrayF(const cv::Mat& mat) {
  ImageF out;
  toGrayF(mat, out);
  return out;
}

void toGrayF(const cv::Mat& mat, ImageF& out) {
  cv::Mat gray;
  switch (mat.channels()) {
    case 1: gray = mat; break;
    case 3: cv::cvtColor(mat, gray, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(mat, gray, cv::COLOR_BGRA2GRAY); break;
    default: throw InputError("image with " + std::to_string(mat.channels()) + " channels (expected 1, 3 or 4)");
  }
  double scale = 1.0;
  if (gray.depth() == CV_16U) scale = 1.0 / 257.0;
  if (gray.depth() == CV_32F || gray.depth() == CV_64F) {
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(gray, &lo, &hi);
    if (hi <= 1.0) scale = 255.0;
  }
  // Straight into `out`'s pixels, reused when its shape fits: a video's frames are
  // all one size, and a fresh 1080p float image a frame is 8 MB the kernel maps anew.
  if (out.width != gray.cols || out.height != gray.rows || out.channels != 1) out = ImageF(gray.cols, gray.rows, 1);
  cv::Mat target(out.height, out.width, CV_32F, out.data.data());
  gray.convertTo(target, CV_32F, scale);
}

cv::Mat toMatF(const ImageF& image) {
  cv::Mat mat(image.height, image.width, CV_32FC(image.channels));
  std::memcpy(mat.data, image.data.data(), image.bytes());
  return mat;
}

cv::Mat toMat8(const ImageF& image) {
  cv::Mat out;
  toMatF(image).convertTo(out, CV_8U);  // saturate_cast rounds and clamps
  return out;
}

ImageF fromMatF(const cv::Mat& mat) {
  CV_Assert(mat.depth() == CV_32F);
  ImageF image(mat.cols, mat.rows, mat.channels());
  const cv::Mat contiguous = mat.isContinuous() ? mat : mat.clone();
  std::memcpy(image.data.data(), contiguous.data, image.bytes());
  return image;
}

}  // namespace facsimile::io
