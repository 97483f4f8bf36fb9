#include "track/sinks/video_sink.h"

#include <filesystem>

#include "core/error.h"
#include "track/region_overlay.h"
#include "track/side_by_side.h"

namespace facsimile::track {

namespace {

cv::Size pictureSize(const TrackStream& stream, VideoSink::Picture picture) {
  switch (picture) {
    case VideoSink::Picture::Overlay: return reducedSize(stream.frameSize, kMaxOverlayHeight);
    case VideoSink::Picture::Face: return stream.faceSize;
    case VideoSink::Picture::SideBySide: return sideBySideSize(stream.frameSize, stream.faceSize);
  }
  return stream.frameSize;
}

}  // namespace

VideoSink::VideoSink(const std::string& stem, const TrackStream& stream, Picture picture)
    : picture_(picture), video_(stem, stream.fps, pictureSize(stream, picture)) {}

void VideoSink::write(const TrackedFrame& frame, StageTimes& times) {
  if (!frame.colour || !frame.face) throw Error("VideoSink: a frame without its pictures");
  if (picture_ == Picture::Overlay) {
    // The drawing is the write stage's, the wait for the encoder the encode stage's.
    double drawing = 0.0, all = 0.0;
    {
      StageClock clock(all);
      video_.writeDrawn([&](cv::Mat& buffer) {
        StageClock draw(drawing);
        buffer.create(video_.size(), CV_8UC3);
        drawReducedOverlay(*frame.colour, frame.regions, frame.index, buffer, scratch_, frame.landmarks);
      });
    }
    times.write += drawing;
    times.encode += all - drawing;
    return;
  }
  const cv::Mat* picture = frame.face;
  if (picture_ == Picture::SideBySide) {
    StageClock clock(times.write);
    composeSideBySide(*frame.colour, frame.regions, frame.index, *frame.face, row_, scratch_, frame.landmarks);
    picture = &row_;
  }
  StageClock clock(times.encode);
  video_.write(*picture);
}

void VideoSink::finish(StageTimes& times) {
  StageClock clock(times.encode);
  video_.close();
}

std::vector<std::string> VideoSink::notes() const {
  if (video_.codec() == "h264") return {};
  const std::string name = std::filesystem::path(video_.path()).filename().string();
  return {name + " is " + (video_.codec() == "mpeg4" ? "MPEG-4 Part 2" : "Motion-JPEG") +
          ", not H.264: this FFmpeg has no libx264 (browsers play only H.264 in an .mp4)"};
}

}  // namespace facsimile::track
