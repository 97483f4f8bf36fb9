// An H.264 .mp4 written through FFmpeg's own libraries (libavformat, libavcodec with
// libx264, libswscale), for the videos `track` writes: browsers and most tools play
// nothing else in an .mp4.
//
// OpenCV's VideoWriter writes H.264 too ('avc1'), but with x264's default preset and
// threads, which halved `track`'s speed on two cores (bench track on this 2-core VM,
// 440x330: 53.8 fps with MPEG-4 Part 2, 29.4 with OpenCV's H.264; x264's "veryfast"
// on one thread 42.8, "ultrafast" 45.4). Here the encoder runs "ultrafast" on one
// thread of its own, the frames in 4:2:0 as players expect, and the index ('moov')
// first, so that a browser starts playing before the file is loaded.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace facsimile::io {

class H264Writer {
 public:
  // Opens `path` for `size` frames (8-bit BGR) at `fps`; false (nothing left behind)
  // where this FFmpeg has no H.264 encoder or cannot write there.
  [[nodiscard]] static std::unique_ptr<H264Writer> open(const std::string& path, double fps, cv::Size size);
  ~H264Writer();
  H264Writer(const H264Writer&) = delete;
  H264Writer& operator=(const H264Writer&) = delete;

  // One frame of the size given; Error with FFmpeg's reason where encoding or writing
  // fails (a full disk).
  void write(const cv::Mat& frame);
  // Flushes the encoder and writes the index; Error as above. Once closed, later
  // calls do nothing; the destructor closes what was not.
  void close();

 private:
  struct State;
  explicit H264Writer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace facsimile::io
