// The frames of a sequence, from a video file, a printf-style image pattern
// ("frames/%04d.png") or a folder of images (sorted by name), one at a time, in
// colour (for drawing on) and as grey 0..255 floats (for the flow). Errors name
// the input and what is wrong: missing, unreadable, empty, a frame that changes size.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "core/image.h"

namespace facsimile::io {

class FrameSource {
 public:
  explicit FrameSource(const std::string& input);

  // The next frame; false at the end of the sequence.
  bool read(cv::Mat& colour, ImageF& gray);
  // Frames per second: the video's own, else 25.
  [[nodiscard]] double fps() const { return fps_; }
  [[nodiscard]] int framesRead() const { return read_; }
  // Total frames when the container says, else -1.
  [[nodiscard]] int frameCount() const { return count_; }
  [[nodiscard]] const std::string& input() const { return input_; }

 private:
  std::string input_;
  cv::VideoCapture video_;
  std::vector<std::string> files_;  // a folder's images
  double fps_ = 25.0;
  int count_ = -1;
  int read_ = 0;
  cv::Size size_;
};

}  // namespace facsimile::io
