// regions.json: every region's outline in every frame (null where no face is
// tracked), in --regions' format per frame (motion/regions_json.h). Written once, at
// the end (atomically), also when a run stops on bad input.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "track/track_sink.h"

namespace facsimile::track {

class RegionsJsonSink final : public TrackSink {
 public:
  explicit RegionsJsonSink(std::string path) : path_(std::move(path)) {}
  void write(const TrackedFrame& frame, StageTimes& times) override;
  void finish(StageTimes& times) override;
  [[nodiscard]] std::vector<std::string> files() const override { return {path_}; }

 private:
  std::string path_;
  nlohmann::json frames_ = nlohmann::json::array();
};

}  // namespace facsimile::track
