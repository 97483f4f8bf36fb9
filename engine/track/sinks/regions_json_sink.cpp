#include "track/sinks/regions_json_sink.h"

#include "io/atomic_file.h"
#include "motion/regions_json.h"

namespace facsimile::track {

void RegionsJsonSink::write(const TrackedFrame& frame, StageTimes& times) {
  StageClock clock(times.write);
  frames_.push_back(
      {{"frame", frame.index}, {"regions", frame.success() ? motion::regionsToJson(*frame.regions) : nlohmann::json()}});
}

void RegionsJsonSink::finish(StageTimes& times) {
  StageClock clock(times.write);
  const std::string text = nlohmann::json{{"frames", frames_}}.dump(1) + "\n";
  io::writeFileAtomically(path_, {text.data(), text.size()});
}

}  // namespace facsimile::track
