// A video written frame by frame through OpenCV: an .mp4 (MPEG-4 Part 2, 'mp4v')
// where the OpenCV build can write one, else a Motion-JPEG .avi, as `track`'s
// overlay.mp4, face.mp4 and side_by_side.mp4.
//
// OpenCV's writer says nothing when a write fails (a full disk, a file-size limit:
// cv::VideoWriter::write returns void), so close() reads the file back and checks
// that it opens and holds every frame written: a video that did not fully reach the
// disk is reported there, naming the file, rather than left looking finished.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace facsimile::app {

class VideoFile {
 public:
  // `stem` is the path without its extension ("out/face" → out/face.mp4).
  // InputError naming the file when neither kind can be opened.
  VideoFile(const std::string& stem, double fps, cv::Size size);

  // One 8-bit BGR frame of the size given (Error otherwise).
  void write(const cv::Mat& frame);
  // Closes the file (playable from then on) and checks it, as above: InputError
  // "'<path>': could not be written (...)". Once closed, later calls do nothing.
  void close();

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int frames() const { return frames_; }

 private:
  std::string path_;
  cv::Size size_;
  cv::VideoWriter writer_;
  int frames_ = 0;
  bool closed_ = false;
};

}  // namespace facsimile::app
