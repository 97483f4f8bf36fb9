// aus.png: the AU intensity curves of a run over time, one labelled line per AU that
// was active (above kActive anywhere), on OpenFace's 0-5 scale; frames without a
// tracked face shaded. People would rather look at this than read aus.csv.
#pragma once

#include <string>

#include "motion/aus_csv.h"

namespace facsimile::track {

inline constexpr double kActive = 0.5;

// How the k-th curve is drawn: one of ten colours that stay apart on white (Tableau's,
// BGR for OpenCV), then solid, dashed, dotted or dash-dotted — kStyles curves each
// their own look, more than the AU columns aus.csv has (ten colours alone repeated on
// Megamind: AU01/AU26, AU02/AU43 and AU04/AU45 shared one).
struct CurveStyle {
  int colour = 0;   // 0-9
  int pattern = 0;  // 0 solid, 1 dashed, 2 dotted, 3 dash-dotted
};
inline constexpr int kStyles = 40;
CurveStyle curveStyle(int k);

// Draws `table` (frames at `fps`) under `title`, written atomically to `path`.
void writeAuPlot(const std::string& path, const motion::AusTable& table, double fps, const std::string& title);

}  // namespace facsimile::track
