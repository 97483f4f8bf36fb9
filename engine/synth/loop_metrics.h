// Scoring the closed loop (issue 5): how well the tracker's AU intensities follow the
// truth that drove the rendered face. Per driven AU, Pearson's correlation and the
// mean absolute error (OpenFace's 0-5 scale); per sequence, the highest reading of
// an AU that was not driven (leakage). Targets: correlation ≥ 0.9 for every driven
// AU, no AU that was not driven above 1.0.
//
// Like with like. The tracker reads some AUs off one measurement (engine/motion/
// action_units.h): the mouth's opening gives AU25, then AU26, then AU27; the eye's
// closure gives AU45 for a blink's first half second, AU43 after. An AU read off
// the same measurement as a driven one is "coupled" to it: its reading is reported,
// but it is not counted as leakage (the jaw drop of AU26 parts the lips, AU25, in
// FACS as on our face). A driven AU whose column is empty (aus.csv leaves the AUs
// the tracker does not read empty) is listed as not read, and misses its target.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace facsimile::synth {

inline constexpr double kTargetCorrelation = 0.9;
inline constexpr double kTargetLeakage = 1.0;

// Intensity curves by AU name, one value per frame, 0-5.
using AuCurves = std::map<std::string, std::vector<double>>;

// Pearson's r of two equally long series; NaN when either is constant (no r exists).
double pearson(const std::vector<double>& a, const std::vector<double>& b);
double meanAbsError(const std::vector<double>& a, const std::vector<double>& b);

// The AUs the tracker reads off the same measurement as `au` (not `au` itself).
std::vector<std::string> coupledAus(const std::string& au);

struct DrivenScore {
  std::string au;
  bool read = false;          // the tracker has a column with readings for it
  double correlation = 0.0;   // NaN when a curve is flat
  double meanAbsError = 0.0;  // 0-5 scale
  double truthPeak = 0.0, recoveredPeak = 0.0;
  // Read, and r at the target: an AU the tracker does not read misses it.
  [[nodiscard]] bool met() const { return read && correlation >= kTargetCorrelation; }
};

struct SequenceScore {
  std::vector<DrivenScore> driven;
  std::string leakAu;   // the highest non-driven, non-coupled AU ("" if none read)
  double leak = 0.0;    // its peak, 0-5
  std::string coupledAu;  // the highest coupled AU and its peak (reported, not a target)
  double coupled = 0.0;
  int frames = 0;
  [[nodiscard]] bool correlationMet() const;
  [[nodiscard]] bool leakageMet() const { return leak <= kTargetLeakage; }
};

// `truth`: the driven AUs (any other entry all zero is ignored); `recovered`: every
// column the tracker wrote. Frames where `use` is false (no tracked face) are left
// out; `use` empty means all. Error if lengths differ.
SequenceScore scoreSequence(const AuCurves& truth, const AuCurves& recovered, const std::vector<bool>& use = {});

}  // namespace facsimile::synth
