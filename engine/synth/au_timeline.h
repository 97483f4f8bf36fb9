// Scripted Action Unit timelines: the three sequences of the paper's experiments
// (§5, Fig. 12-14: surprise, a smile, blinks at 440×330), as intensity curves that
// drive the 3D face (face::deform) frame by frame. They are the ground truth of the
// closed loop (`facsimile synth`, `facsimile demo`): what the tracker should read back.
//
// Every curve starts and ends at 0 and moves by raised-cosine ramps (no kinks, so
// the frame-to-frame motion stays within the flow's ±4 px search). Key times are in
// frames of the default length and scale with the length asked for. The shapes
// (frames counted from 0):
//   surprise (60): neutral 0-7; AU01, AU02 (peak 1.0), AU05 (0.8) and AU26 (0.7)
//                  rise over 8-20, hold 20-40, fall 40-52; neutral 52-59.
//   smile    (30): neutral 0-5; AU12 (1.0) with AU06 (0.6) rise over 6-14, hold
//                  14-22, fall 22-28; neutral 28-29.
//   blink    (42): neutral 0-7; three AU45 blinks (peak 1.0) starting at 8, 19 and
//                  30, each closing over 3 frames, closed 1, opening over 3 (7 frames,
//                  about 0.23 s at 30 fps: a blink, not a closure, in FACS' terms).
// The neutral lead-in is what the tracker learns its thresholds and baselines from
// (ActionUnitOptions::neutralFrames). No head motion: the truth is the AU curves.
#pragma once

#include <map>
#include <utility>
#include <string>
#include <string_view>
#include <vector>

#include "face/action_units.h"

namespace facsimile::synth {

// The paper's setting: 440×330 frames; we render them as a 30 fps video.
inline constexpr int kFrameWidth = 440;
inline constexpr int kFrameHeight = 330;
inline constexpr double kFrameRate = 30.0;

// A scripted sequence: one of the paper's three, or the AUs named, alone or together
// ("AU06", "AU06+AU12"): each rising to its full intensity (1.0) over 8-20, holding
// 20-30 and falling over 30-42 of 50 frames (neutral 0-7 and 42-49); a blink (AU45)
// closes and opens as the blink sequence's do, three times; AU43 (eyes closed) holds
// for 1.5 s (frames 8-56 of 64), beyond the tracker's half second of a blink.
class Sequence {
 public:
  static const Sequence Surprise, Smile, Blink;
  // "surprise", "smile", "blink", or the AUs joined by '+'.
  [[nodiscard]] const std::string& name() const { return name_; }
  // The AUs of an AU sequence, in the order named (empty for the paper's three).
  [[nodiscard]] const std::vector<std::string>& aus() const { return aus_; }
  bool operator==(const Sequence& other) const { return name_ == other.name_; }

 private:
  friend Sequence parseSequence(std::string_view name);
  Sequence(std::string name, std::vector<std::string> aus) : name_(std::move(name)), aus_(std::move(aus)) {}
  std::string name_;
  std::vector<std::string> aus_;
};

// "surprise", "smile", "blink", in that order.
const std::vector<std::string>& sequenceNames();
std::string_view sequenceName(const Sequence& sequence);
// The sequence of that name: one of the paper's three, or AUs of the 3D face
// (face::auNames()) joined by '+', each once; InputError saying what is allowed
// otherwise.
Sequence parseSequence(std::string_view name);
// 60, 30, 42: the paper's lengths; 50 for an AU sequence (64 with AU43).
int defaultFrames(const Sequence& sequence);

// The AU sequences `demo --all-aus` runs: each AU aus.csv has a column for that the
// 3D face performs, alone (OpenFace's, then the extras), then the combinations FACS
// uses: AU06+AU12, AU01+AU02+AU05+AU26, AU04+AU07, AU09+AU10, AU17+AU24, AU23+AU24.
const std::vector<std::string>& allAuSequenceNames();

struct AuTimeline {
  Sequence sequence = Sequence::Surprise;
  int frames = 0;
  // AU name (face::auNames()) → intensity 0..1 for each frame (index 0 = frame 1).
  std::map<std::string, std::vector<float>> curves;

  // The intensities of frame `index` (0-based), the AUs at 0 left out.
  [[nodiscard]] face::AuIntensities at(int index) const;
  // The AUs the timeline drives, in name order.
  [[nodiscard]] std::vector<std::string> driven() const;
  // How many frames at the start have every AU at 0.
  [[nodiscard]] int neutralLeadIn() const;
};

// The scripted timeline of `sequence` over `frames` frames (0: its default length).
// InputError for fewer than 2 frames or more than 100000.
AuTimeline scriptedTimeline(const Sequence& sequence, int frames = 0);

}  // namespace facsimile::synth
