// Conversions between OpenCV matrices and the engine's ImageF.
#pragma once

#include <opencv2/core.hpp>

#include "core/image.h"

namespace facsimile::io {

// Grey 0..255 floats from any depth (8-bit kept, 16-bit scaled by 1/257, float taken
// as 0..1 if its maximum is at most 1) and any channel count (colour → luma).
ImageF toGrayF(const cv::Mat& mat);
// The same into `out`, whose pixels are reused when its size fits.
void toGrayF(const cv::Mat& mat, ImageF& out);
// An ImageF (1, 2 or 3 channels) as a CV_32FC{n} Mat sharing no memory.
cv::Mat toMatF(const ImageF& image);
// 8-bit Mat (1 or 3 channels) from 0..255 floats, rounded and clamped.
cv::Mat toMat8(const ImageF& image);
// ImageF from a CV_32F Mat of any channel count.
ImageF fromMatF(const cv::Mat& mat);

}  // namespace facsimile::io
