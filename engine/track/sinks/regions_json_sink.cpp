#include "track/sinks/regions_json_sink.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "motion/regions_json.h"

namespace facsimile::track {

RegionsJsonSink::RegionsJsonSink(std::string path) : path_(std::move(path)) {
  out_.emplace(path_);
  // As nlohmann::json's dump(1) of {"frames": [...]} writes it, entry by entry.
  put("{\n \"frames\": [");
}

void RegionsJsonSink::put(const std::string& text) {
  try {
    out_->write({text.data(), text.size()});
  } catch (const std::exception& e) {
    if (!out_->writable()) out_.reset();  // its temporary is gone: nothing is left to finish
    failure_ = withoutSubject(e.what(), path_);
    failed_ = true;
    throw;
  }
}

void RegionsJsonSink::write(const TrackedFrame& frame, StageTimes& times) {
  if (failed_) return;  // a write failed before: the run stops on it
  StageClock clock(times.write);
  nlohmann::json entry{{"frame", frame.index},
                       {"regions", frame.success() ? motion::regionsToJson(*frame.regions) : nlohmann::json()}};
  // The face's 68 landmarks (iBUG 300-W order), where the frame has them.
  if (frame.success() && frame.landmarks) {
    nlohmann::json points = nlohmann::json::array();
    for (const motion::Point& p : *frame.landmarks) points.push_back({p.x, p.y});
    entry["landmarks"] = std::move(points);
  }
  // The entry at the array's depth: each of its lines two spaces in.
  std::istringstream lines(entry.dump(1));
  std::string text = frames_ == 0 ? "\n" : ",\n";
  bool first = true;
  for (std::string line; std::getline(lines, line); first = false) text += (first ? "  " : "\n  ") + line;
  const std::uint64_t at = out_->size();
  put(text);
  lastFrameAt_ = at;
  ++frames_;
}

bool RegionsJsonSink::dropLastFrame() {
  if (failed_ || !out_ || frames_ == 0 || !out_->truncate(lastFrameAt_)) return false;
  --frames_;
  return true;
}

void RegionsJsonSink::finish(StageTimes& times) {
  StageClock clock(times.write);
  // After a failed write the file ends at the frame before it, if it could be kept.
  if (!out_) throw InputError("'" + path_ + "': " + failure_);
  put(frames_ == 0 ? "]\n}\n" : "\n ]\n}\n");
  try {
    out_->commit();
  } catch (...) {
    out_.reset();
    throw;
  }
  out_.reset();
}

}  // namespace facsimile::track
