#include "track/sinks/regions_json_sink.h"

#include "io/atomic_file.h"
#include "motion/regions_json.h"

namespace facsimile::track {

void RegionsJsonSink::write(const TrackedFrame& frame, StageTimes& times) {
  StageClock clock(times.write);
  nlohmann::json entry{{"frame", frame.index},
                       {"regions", frame.success() ? motion::regionsToJson(*frame.regions) : nlohmann::json()}};
  // The face's 68 landmarks (iBUG 300-W order), where the frame has them.
  if (frame.success() && frame.landmarks) {
    nlohmann::json points = nlohmann::json::array();
    for (const motion::Point& p : *frame.landmarks) points.push_back({p.x, p.y});
    entry["landmarks"] = std::move(points);
  }
  frames_.push_back(std::move(entry));
}

void RegionsJsonSink::finish(StageTimes& times) {
  StageClock clock(times.write);
  const std::string text = nlohmann::json{{"frames", frames_}}.dump(1) + "\n";
  io::writeFileAtomically(path_, {text.data(), text.size()});
}

}  // namespace facsimile::track
