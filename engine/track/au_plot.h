// aus.png: the AU intensity curves of a run over time, one labelled line per AU that
// was active (above kActive anywhere), on OpenFace's 0-5 scale; frames without a
// tracked face shaded. People would rather look at this than read aus.csv.
#pragma once

#include <string>

#include "motion/aus_csv.h"

namespace facsimile::track {

inline constexpr double kActive = 0.5;

// Draws `table` (frames at `fps`) under `title`, written atomically to `path`.
void writeAuPlot(const std::string& path, const motion::AusTable& table, double fps, const std::string& title);

}  // namespace facsimile::track
