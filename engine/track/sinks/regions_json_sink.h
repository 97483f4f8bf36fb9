// regions.json: every region's outline in every frame (null where no face is
// tracked), in --regions' format per frame (motion/regions_json.h), and the face's 68
// landmarks where the frame has them. Streamed as each frame is written into a
// temporary beside it, which finish() closes and renames over regions.json (also
// when a run stops on bad input or a signal): a reader of the name sees the old file
// or the whole new one, and the run holds no frame's regions in memory (issue 21:
// 30,000 frames grew the process by ~5 KB a frame, most of it these).
#pragma once

#include <fstream>
#include <string>

#include "track/track_sink.h"

namespace facsimile::track {

class RegionsJsonSink final : public TrackSink {
 public:
  // InputError naming the file where its temporary cannot be made.
  explicit RegionsJsonSink(std::string path);
  ~RegionsJsonSink() override;
  void write(const TrackedFrame& frame, StageTimes& times) override;
  void finish(StageTimes& times) override;
  [[nodiscard]] std::vector<std::string> files() const override { return {path_}; }

 private:
  [[noreturn]] void fail(const std::string& why);

  std::string path_, temporary_;
  std::ofstream out_;
  int frames_ = 0;
  bool finished_ = false;
};

}  // namespace facsimile::track
