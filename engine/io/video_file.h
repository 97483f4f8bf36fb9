// A video written frame by frame: an H.264 .mp4 (io/h264_writer.h) where FFmpeg has
// libx264, else through OpenCV an .mp4 in MPEG-4 Part 2 ('mp4v'), else a Motion-JPEG
// .avi, as `track`'s overlay.mp4, face.mp4 and side_by_side.mp4.
//
// OpenCV's writer says nothing when a write fails (a full disk, a file-size limit:
// cv::VideoWriter::write returns void), so close() reads the file back and checks
// that it opens and holds every frame written: a video that did not fully reach the
// disk is reported there, naming the file, rather than left looking finished.
//
// Frames are encoded on a thread of the file's own, a few frames behind write(), so
// that the encoder runs beside the next frame's flow instead of after it; write()
// waits only when kQueued frames are still waiting. An encoder that throws is
// reported by the next write() or by close().
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>
#include <vector>

#include "io/h264_writer.h"

namespace facsimile::io {

class VideoFile {
 public:
  // `stem` is the path without its extension ("out/face" → out/face.mp4).
  // InputError naming the file when neither kind can be opened.
  VideoFile(const std::string& stem, double fps, cv::Size size);
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  // One 8-bit BGR frame of the size given (Error otherwise), copied: the caller may
  // reuse it at once.
  void write(const cv::Mat& frame);
  // One frame drawn straight into the buffer it will be encoded from (a frame
  // encoded before, or an empty matrix): `draw` must leave it 8-bit BGR of the
  // video's size (Error otherwise). Saves write()'s copy of a whole frame.
  void writeDrawn(const std::function<void(cv::Mat&)>& draw);
  // Encodes what is queued, closes the file (playable from then on) and checks it, as
  // above: InputError "'<path>': could not be written (...)". Once closed, later calls
  // do nothing.
  void close();

  // Frames write() may queue ahead of the encoder.
  static constexpr size_t kQueued = 3;

  [[nodiscard]] const std::string& path() const { return path_; }
  // The codec it is written in, as ffprobe names it: "h264", else "mpeg4" or "mjpeg".
  [[nodiscard]] const std::string& codec() const { return codec_; }
  [[nodiscard]] int frames() const { return frames_; }
  [[nodiscard]] cv::Size size() const { return size_; }

 private:
  std::string path_, codec_;
  cv::Size size_;
  std::unique_ptr<H264Writer> h264_;  // or, where FFmpeg has no H.264 encoder, OpenCV's writer:
  cv::VideoWriter writer_;
  int frames_ = 0;
  bool closed_ = false;

  void encodeQueued();  // the encoder thread
  void stopEncoder();   // encodes what is queued, then joins the thread
  // The encoder's failure, if any, as InputError "'<path>': could not be written (...)" + after.
  void rethrowFailure(const std::string& after = "");

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<cv::Mat> queued_;
  std::vector<cv::Mat> spare_;  // encoded frames' buffers, for the next copies
  bool ending_ = false;
  std::exception_ptr failure_;
  std::thread encoder_;
};

}  // namespace facsimile::io
