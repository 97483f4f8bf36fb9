// regions.json: every region's outline in every frame (null where no face is
// tracked), in --regions' format per frame (motion/regions_json.h), and the face's 68
// landmarks where the frame has them. Streamed as each frame is written into a
// temporary beside it (io::AtomicFile), which finish() renames over regions.json
// (also when a run stops on bad input, a signal or a full disk, with the frames
// before): a reader of the name sees the old file or the whole new one, and the run
// holds no frame's regions in memory (issue 21: 30,000 frames grew the process by
// ~5 KB a frame, most of it these).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "io/atomic_file.h"
#include "track/track_sink.h"

namespace facsimile::track {

class RegionsJsonSink final : public TrackSink {
 public:
  // InputError naming the file where its temporary cannot be made.
  explicit RegionsJsonSink(std::string path);
  void write(const TrackedFrame& frame, StageTimes& times) override;
  void finish(StageTimes& times) override;
  bool dropLastFrame() override;
  [[nodiscard]] std::vector<std::string> files() const override { return {path_}; }

 private:
  // Appends `text`; on a failure the file is as it was before (out_ empty if its
  // temporary had to go).
  void put(const std::string& text);

  std::string path_;
  std::optional<io::AtomicFile> out_;  // empty once finished, or failed for good
  std::string failure_;                // why a write failed
  bool failed_ = false;                // a frame could not be written: no more are
  int frames_ = 0;
  std::uint64_t lastFrameAt_ = 0;  // where the last frame's entry starts
};

}  // namespace facsimile::track
