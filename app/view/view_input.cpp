#include "app/view/view_input.h"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "app/face_source.h"
#include "core/error.h"
#include "io/frame_source.h"
#include "io/mat_convert.h"
#include "synth/au_timeline.h"
#include "synth/sequence_renderer.h"

namespace facsimile::app::view {

namespace {

// A file, folder or pattern. The first frame is read when opening, for the size and
// so that an input without frames is refused before any window opens.
class VideoInput final : public ViewInput {
 public:
  explicit VideoInput(const std::string& path) : source_(path) {
    if (!source_.read(firstColour_, firstGray_)) throw InputError("input '" + path + "': no frames");
    pending_ = true;
  }
  bool read(cv::Mat& colour, ImageF& gray) override {
    if (pending_) {
      pending_ = false;
      colour = firstColour_;
      gray = firstGray_;
      return true;
    }
    return source_.read(colour, gray);
  }
  double fps() const override { return source_.fps(); }
  int frameCount() const override { return source_.frameCount(); }
  int width() const override { return firstGray_.width; }
  int height() const override { return firstGray_.height; }
  std::string description() const override { return source_.input(); }

 private:
  io::FrameSource source_;
  cv::Mat firstColour_;
  ImageF firstGray_;
  bool pending_ = false;
};

class CameraInput final : public ViewInput {
 public:
  explicit CameraInput(int index) : index_(index) {
    const std::string name = "--camera " + std::to_string(index);
    if (index < 0) throw InputError(name + ": expected a camera number, 0 or more");
    {
      // OpenCV's capture backends each log their failed attempt; the user gets one line.
      const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
      // A webcam is a V4L2 device (/dev/videoN); CAP_ANY would also ask GStreamer and
      // libgphoto2, which scans the USB bus for still cameras (and leaks what it
      // found: 2505 blocks per probe under LeakSanitizer).
      const int backend = cv::videoio_registry::hasBackend(cv::CAP_V4L2) ? cv::CAP_V4L2 : cv::CAP_ANY;
      const bool opened =
          camera_.open(index, backend) && camera_.isOpened() && camera_.read(first_) && !first_.empty();
      cv::utils::logging::setLogLevel(level);
      if (!opened) throw InputError(name + ": no camera there (none that OpenCV can open and read a frame from)");
    }
    const double fps = camera_.get(cv::CAP_PROP_FPS);
    if (fps > 0.0 && fps < 1000.0) fps_ = fps;
  }
  bool read(cv::Mat& colour, ImageF& gray) override {
    cv::Mat frame;
    if (!first_.empty()) {
      frame = first_;
      first_.release();
    } else if (!camera_.read(frame) || frame.empty()) {
      return false;  // unplugged
    }
    if (frame.channels() == 1)
      cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
    else if (frame.channels() == 4)
      cv::cvtColor(frame, frame, cv::COLOR_BGRA2BGR);
    width_ = frame.cols;
    height_ = frame.rows;
    colour = frame;
    gray = io::toGrayF(frame);
    return true;
  }
  double fps() const override { return fps_; }
  int frameCount() const override { return -1; }
  int width() const override { return width_ ? width_ : first_.cols; }
  int height() const override { return height_ ? height_ : first_.rows; }
  std::string description() const override { return "camera " + std::to_string(index_); }
  bool live() const override { return true; }

 private:
  int index_;
  cv::VideoCapture camera_;
  cv::Mat first_;
  double fps_ = 30.0;
  int width_ = 0, height_ = 0;
};

class SyntheticInput final : public ViewInput {
 public:
  SyntheticInput(const gpu::Context& context, const fit::FaceAssets& face, const synth::Sequence& sequence)
      : timeline_(synth::scriptedTimeline(sequence)),
        renderer_(context, face.mesh, face.basis, face.texture, synth::kFrameWidth, synth::kFrameHeight),
        description_("synthetic '" + std::string(synth::sequenceName(sequence)) + "' (" + face.description + ")") {}
  bool read(cv::Mat& colour, ImageF& gray) override {
    if (next_ >= timeline_.frames) return false;
    gray = renderer_.render(timeline_.at(next_++));
    cv::cvtColor(io::toMat8(gray), colour, cv::COLOR_GRAY2BGR);
    return true;
  }
  double fps() const override { return synth::kFrameRate; }
  int frameCount() const override { return timeline_.frames; }
  int width() const override { return synth::kFrameWidth; }
  int height() const override { return synth::kFrameHeight; }
  std::string description() const override { return description_; }
  std::optional<motion::FaceRegions> knownRegions() const override { return renderer_.neutralRegions(); }

 private:
  synth::AuTimeline timeline_;
  synth::SequenceRenderer renderer_;
  std::string description_;
  int next_ = 0;
};

}  // namespace

std::unique_ptr<ViewInput> openVideo(const std::string& path) {
  return std::make_unique<VideoInput>(path);
}

std::unique_ptr<ViewInput> openCamera(int index) {
  return std::make_unique<CameraInput>(index);
}

std::unique_ptr<ViewInput> openSynthetic(const gpu::Context& context, const fit::FaceAssets& face,
                                         const synth::Sequence& sequence) {
  return std::make_unique<SyntheticInput>(context, face, sequence);
}

}  // namespace facsimile::app::view
