#include "io/frame_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio/registry.hpp>

#include "core/error.h"
#include "io/image_io.h"
#include "io/mat_convert.h"

namespace facsimile::io {

namespace {

bool isImageName(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* known : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm", ".pnm", ".webp"})
    if (ext == known) return true;
  return false;
}

// A container's frame count, or -1 where it has none a video could have: a damaged
// header's 5e13 is no count, and no int.
int plausibleCount(double count) {
  return count > 0.0 && count < 1e9 ? static_cast<int>(count) : -1;
}

}  // namespace

FrameSource::FrameSource(const std::string& input) : input_(input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string name = "input '" + input + "'";
  if (input.find('%') != std::string::npos) {
    if (!video_.open(input, cv::CAP_IMAGES)) throw InputError(name + ": no image matches the pattern");
    // Known here, and reading past it would make OpenCV log its failed attempt.
    const double count = video_.get(cv::CAP_PROP_FRAME_COUNT);
    count_ = plausibleCount(count);
  } else if (fs::is_directory(input, ec)) {
    for (const auto& entry : fs::directory_iterator(input, ec))
      if (entry.is_regular_file() && isImageName(entry.path())) files_.push_back(entry.path().string());
    if (ec) throw InputError(name + ": the folder cannot be read (" + ec.message() + ")");
    if (files_.empty()) throw InputError(name + ": the folder holds no images (png, jpg, bmp, tif, pgm, ppm, webp)");
    std::sort(files_.begin(), files_.end());
    count_ = static_cast<int>(files_.size());
  } else {
    if (!fs::exists(input, ec)) throw InputError(name + ": no such file or folder");
    // By FFmpeg where OpenCV has it: the backend OpenCV tries first (GStreamer) reads
    // no file FFmpeg cannot, and says so at length when it fails.
    const int backend = cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
    if (!video_.open(input, backend)) throw InputError(name + ": cannot be opened as a video");
    const double fps = video_.get(cv::CAP_PROP_FPS);
    if (fps > 0.0 && fps < 1000.0) fps_ = fps;
    const double count = video_.get(cv::CAP_PROP_FRAME_COUNT);
    count_ = plausibleCount(count);
  }
}

bool FrameSource::read(cv::Mat& colour, ImageF& gray) {
  // A video's frames are decoded straight into `colour`'s pixels (OpenCV reuses a
  // buffer of the frame's size), not into a fresh 6 MB at 1080p that the kernel maps
  // anew each frame; an image file always comes in a buffer of its own.
  cv::Mat& frame = colour;
  if (!files_.empty()) {
    if (read_ >= static_cast<int>(files_.size())) return false;
    const std::string& file = files_[read_];
    try {
      frame = readImage(file, cv::IMREAD_COLOR);
    } catch (const InputError& e) {
      throw InputError("input '" + input_ + "': " + e.what());
    }
  } else {
    const bool pattern = input_.find('%') != std::string::npos;
    if (pattern && count_ >= 0 && read_ >= count_) return false;
    if (!video_.read(frame) || frame.empty()) {
      // A pattern says how many images match it: one that cannot be read before
      // that is an error, not the end.
      if (pattern && count_ >= 0 && read_ < count_)
        throw InputError("input '" + input_ + "': frame " + std::to_string(read_ + 1) + " of " +
                         std::to_string(count_) + " cannot be read");
      // Nor is a video's end short of the frames its container holds: a damaged or
      // cut file stops decoding part-way (a few bytes flipped in cap13_edit2's
      // middle: 381 of 765). A container's count may be its duration times its
      // rate, a frame or two off, hence the slack.
      if (!pattern && count_ > 0 && read_ < count_ - std::max(2, count_ / 100))
        throw InputError("input '" + input_ + "': frame " + std::to_string(read_ + 1) + " of " +
                         std::to_string(count_) + " cannot be decoded (the file is damaged or cut short)");
      return false;
    }
  }
  if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
  if (frame.depth() != CV_8U) frame.convertTo(frame, CV_8U);
  if (read_ == 0) {
    size_ = frame.size();
  } else if (frame.size() != size_) {
    throw InputError("input '" + input_ + "': frame " + std::to_string(read_ + 1) + " is " +
                     std::to_string(frame.cols) + "x" + std::to_string(frame.rows) + ", the first was " +
                     std::to_string(size_.width) + "x" + std::to_string(size_.height));
  }
  toGrayF(frame, gray);
  ++read_;
  return true;
}

}  // namespace facsimile::io
