// SIGINT and SIGTERM as a request to stop, for the commands that write files frame by
// frame (`track`): the run stops before its next frame and closes every file whole,
// where the default action killed it with every video unplayable (no moov atom) and no
// regions.json, aus.png or animation.glb. A second signal of either kind kills as
// before: a user who insists is not kept waiting.
#pragma once

#include <string>

namespace facsimile::app {

class StopSignals {
 public:
  StopSignals();   // installs the handlers
  ~StopSignals();  // puts the previous ones back
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // "SIGINT" or "SIGTERM" once one has arrived, else empty.
  [[nodiscard]] static std::string requested();
};

}  // namespace facsimile::app
