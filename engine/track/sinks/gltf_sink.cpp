#include "track/sinks/gltf_sink.h"

namespace facsimile::track {

void GltfSink::finish(StageTimes& times) {
  StageClock clock(times.write);
  animator_->writeGlb(path_, fps_, name_);
}

}  // namespace facsimile::track
