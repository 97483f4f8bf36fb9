// A synthetic sequence on disk (issue 5's closed loop): what `facsimile synth` writes
// and `facsimile demo` tracks.
//   frames/0001.png ...  8-bit grey frames (440×330 by default, SynthFraming) of the
//                        face driven by the timeline
//   truth_aus.csv        the timeline in aus.csv's layout (motion/aus_csv.h), 0-5
//                        (×5 of the face's 0..1); an AU with no column there (AU06) is
//                        not written
//   regions.json         the six regions in frame 1, in --regions' format
//                        (motion/regions_json.h): `track --regions` starts from them
#pragma once

#include <string>

#include "fit/face_source.h"
#include "synth/au_timeline.h"

namespace facsimile::gpu {
class Context;
}

namespace facsimile::synth {

// The frames' size and the face's in them.
struct SynthFraming {
  int width = kFrameWidth, height = kFrameHeight;
  double faceHeight = 0.0;  // the neutral face, chin to hairline, px; 0: SequenceRenderer's default
};

struct SynthResult {
  AuTimeline timeline;
  double seconds = 0.0;  // rendering and writing
};

// Renders `timeline` on `face` into `folder` (made if missing).
SynthResult writeSynthFolder(const gpu::Context& context, const fit::FaceAssets& face, const AuTimeline& timeline,
                             const std::string& folder, const SynthFraming& framing = {});

}  // namespace facsimile::synth
