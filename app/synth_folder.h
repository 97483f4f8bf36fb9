// A synthetic sequence on disk (issue 5's closed loop): what `facsimile synth` writes
// and `facsimile demo` tracks.
//   frames/0001.png ...  440×330 8-bit grey frames of the face driven by the timeline
//   truth_aus.csv        the timeline in aus.csv's layout (app/track_outputs.h), 0-5
//                        (×5 of the face's 0..1); an AU with no column there (AU06) is
//                        not written
//   regions.json         the six regions in frame 1, in --regions' format
//                        (motion/regions_json.h): `track --regions` starts from them
#pragma once

#include <string>

#include "app/face_source.h"
#include "synth/au_timeline.h"

namespace facsimile::gpu {
class Context;
}

namespace facsimile::app {

// Refuses (InputError, one line naming it) an output folder that cannot be made or
// written: a file in its place, or no writable folder to make it in. Makes nothing.
void checkOutputFolder(const std::string& folder, const std::string& option = "-o");

struct SynthResult {
  synth::AuTimeline timeline;
  double seconds = 0.0;  // rendering and writing
};

// Renders `timeline` on `face` into `folder` (made if missing).
SynthResult writeSynthFolder(const gpu::Context& context, const FaceAssets& face, const synth::AuTimeline& timeline,
                             const std::string& folder);

}  // namespace facsimile::app
