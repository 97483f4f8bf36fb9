// One of a track's videos (io/video_file.h: an H.264 .mp4, else MPEG-4 Part 2 or
// Motion-JPEG, with a note saying so), a frame per tracked frame:
//   overlay.mp4       the input with the regions drawn (track/region_overlay.h), drawn
//                     straight into the buffer the encoder takes; at most
//                     kMaxOverlayHeight tall (a larger input reduced)
//   face.mp4          the textured 3D face driven by each frame (TrackedFrame::face)
//   side_by_side.mp4  input | overlay | 3D face, one row per frame (paper Fig. 12-14)
// The encoders run on threads of their own; a video that did not fully reach the
// disk is reported when finish() closes it, naming the file.
#pragma once

#include <optional>
#include <string>

#include "io/video_file.h"
#include "track/track_sink.h"

namespace facsimile::track {

class VideoSink final : public TrackSink {
 public:
  enum class Picture { Overlay, Face, SideBySide };
  // `stem`: the path without its extension. The size follows from `stream`.
  VideoSink(const std::string& stem, const TrackStream& stream, Picture picture);
  void write(const TrackedFrame& frame, StageTimes& times) override;
  void finish(StageTimes& times) override;
  [[nodiscard]] std::vector<std::string> files() const override { return {video_.path()}; }
  [[nodiscard]] std::vector<std::string> notes() const override;

 private:
  Picture picture_;
  io::VideoFile video_;
  cv::Mat row_, scratch_;  // side_by_side's composition; a reduction's intermediate step
};

}  // namespace facsimile::track
