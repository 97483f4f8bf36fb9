#include "track/sinks/regions_json_sink.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "motion/regions_json.h"

namespace facsimile::track {

namespace fs = std::filesystem;

RegionsJsonSink::RegionsJsonSink(std::string path) : path_(std::move(path)) {
  const fs::path at(path_);
  std::string name = ".";  // appended, not added: GCC 12 warns (-Wrestrict) on "." + string
  name += at.filename().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  temporary_ = (at.parent_path() / name).string();
  out_.open(temporary_, std::ios::trunc);
  if (!out_) fail(std::strerror(errno));
  // As nlohmann::json's dump(1) of {"frames": [...]} writes it, entry by entry.
  out_ << "{\n \"frames\": [";
}

RegionsJsonSink::~RegionsJsonSink() {
  if (finished_) return;
  out_.close();
  std::error_code ec;
  fs::remove(temporary_, ec);
}

void RegionsJsonSink::fail(const std::string& why) {
  out_.close();
  std::error_code ec;
  fs::remove(temporary_, ec);
  finished_ = true;
  throw InputError("'" + path_ + "': could not be written (" + why + ")");
}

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
  // The entry at the array's depth: each of its lines two spaces in.
  std::istringstream lines(entry.dump(1));
  out_ << (frames_ == 0 ? "\n" : ",\n");
  bool first = true;
  for (std::string line; std::getline(lines, line); first = false) out_ << (first ? "" : "\n") << "  " << line;
  if (!out_) fail("the write failed; is the disk full?");
  ++frames_;
}

void RegionsJsonSink::finish(StageTimes& times) {
  StageClock clock(times.write);
  if (finished_) return;
  out_ << (frames_ == 0 ? "]\n}\n" : "\n ]\n}\n");
  out_.close();
  if (!out_) fail("the write failed; is the disk full?");
  std::error_code ec;
  fs::rename(temporary_, path_, ec);
  if (ec) fail(ec.message());
  finished_ = true;
}

}  // namespace facsimile::track
