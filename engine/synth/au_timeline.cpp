#include "synth/au_timeline.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace facsimile::synth {

namespace {

// One rise-hold-fall of an AU, in frames of the default length.
struct Pulse {
  double start, rise, hold, fall, peak;
};

// Raised cosine from 0 at t=0 to 1 at t=1: zero slope at both ends.
double ease(double t) { return 0.5 - 0.5 * std::cos(std::numbers::pi * std::clamp(t, 0.0, 1.0)); }

double pulseAt(const Pulse& p, double t) {
  if (t <= p.start) return 0.0;
  const double top = p.start + p.rise, down = top + p.hold, end = down + p.fall;
  if (t < top) return p.peak * ease((t - p.start) / p.rise);
  if (t <= down) return p.peak;
  if (t < end) return p.peak * (1.0 - ease((t - down) / p.fall));
  return 0.0;
}

struct Script {
  int frames;
  std::vector<std::pair<std::string, std::vector<Pulse>>> aus;
};

// The blink sequence's three blinks.
const std::vector<Pulse> kBlinks = {{8, 3, 1, 3, 1.0}, {19, 3, 1, 3, 1.0}, {30, 3, 1, 3, 1.0}};

Script scriptOf(const Sequence& sequence) {
  if (sequence == Sequence::Surprise) {
    const auto rise = [](double peak) { return std::vector<Pulse>{{8, 12, 20, 12, peak}}; };
    return {60, {{"AU01", rise(1.0)}, {"AU02", rise(1.0)}, {"AU05", rise(0.8)}, {"AU26", rise(0.7)}}};
  }
  if (sequence == Sequence::Smile) {
    const auto rise = [](double peak) { return std::vector<Pulse>{{6, 8, 8, 6, peak}}; };
    return {30, {{"AU12", rise(1.0)}, {"AU06", rise(0.6)}}};
  }
  if (sequence == Sequence::Blink) return {42, {{"AU45", kBlinks}}};
  Script script{50, {}};
  for (const std::string& au : sequence.aus()) {
    if (au == "AU45") {
      script.aus.push_back({au, kBlinks});
    } else if (au == "AU43") {
      script.frames = 64;
      script.aus.push_back({au, {{8, 3, 42, 3, 1.0}}});
    } else {
      script.aus.push_back({au, {{8, 12, 10, 12, 1.0}}});
    }
  }
  return script;
}

}  // namespace

const Sequence Sequence::Surprise{"surprise", {}};
const Sequence Sequence::Smile{"smile", {}};
const Sequence Sequence::Blink{"blink", {}};

const std::vector<std::string>& sequenceNames() {
  static const std::vector<std::string> names = {"surprise", "smile", "blink"};
  return names;
}

std::string_view sequenceName(const Sequence& sequence) { return sequence.name(); }

Sequence parseSequence(std::string_view name) {
  if (name == "surprise") return Sequence::Surprise;
  if (name == "smile") return Sequence::Smile;
  if (name == "blink") return Sequence::Blink;
  const std::string text(name);
  auto refuse = [&](const std::string& why) {
    return InputError("--sequence '" + text + "': " + why +
                      "; expected surprise, smile, blink, or AUs of the 3D face joined by '+' (AU06, AU06+AU12)");
  };
  if (!text.starts_with("AU")) throw refuse("not a sequence");
  std::vector<std::string> aus;
  size_t start = 0;
  for (;;) {
    const size_t plus = text.find('+', start);
    const std::string au = text.substr(start, plus == std::string::npos ? std::string::npos : plus - start);
    const auto& known = face::auNames();
    if (std::find(known.begin(), known.end(), au) == known.end()) throw refuse("'" + au + "' is not an AU of the 3D face");
    if (std::find(aus.begin(), aus.end(), au) != aus.end()) throw refuse(au + " is named twice");
    aus.push_back(au);
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  return Sequence(text, aus);
}

int defaultFrames(const Sequence& sequence) { return scriptOf(sequence).frames; }

const std::vector<std::string>& allAuSequenceNames() {
  static const std::vector<std::string> names = {
      "AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09", "AU10", "AU12", "AU14", "AU15",
      "AU17", "AU20", "AU23", "AU25", "AU26", "AU28", "AU45", "AU18", "AU24", "AU27", "AU43",
      "AU06+AU12", "AU01+AU02+AU05+AU26", "AU04+AU07", "AU09+AU10", "AU17+AU24", "AU23+AU24",
      // One side alone, for the one-sided columns.
      "AU01_L", "AU02_R", "AU04_L", "AU12_L", "AU12_R", "AU15_R"};
  return names;
}

face::AuIntensities AuTimeline::at(int index) const {
  face::AuIntensities out;
  for (const auto& [name, curve] : curves)
    if (index >= 0 && index < static_cast<int>(curve.size()) && curve[index] > 0.0f) out[name] = curve[index];
  return out;
}

std::vector<std::string> AuTimeline::driven() const {
  std::vector<std::string> names;
  for (const auto& [name, curve] : curves) names.push_back(name);
  return names;
}

int AuTimeline::neutralLeadIn() const {
  for (int i = 0; i < frames; ++i)
    if (!at(i).empty()) return i;
  return frames;
}

AuTimeline scriptedTimeline(const Sequence& sequence, int frames) {
  const Script script = scriptOf(sequence);
  if (frames == 0) frames = script.frames;
  if (frames < 2 || frames > 100000)
    throw InputError("--frames " + std::to_string(frames) + ": expected 2..100000 (0: the sequence's own length)");
  AuTimeline timeline;
  timeline.sequence = sequence;
  timeline.frames = frames;
  // Frame i of the asked length sits at i·scale on the script's clock, so the shape
  // stretches or shrinks with the length and its last frame is the script's last.
  const double scale = frames > 1 ? (script.frames - 1.0) / (frames - 1.0) : 1.0;
  for (const auto& [name, pulses] : script.aus) {
    std::vector<float>& curve = timeline.curves[name];
    curve.resize(frames);
    for (int i = 0; i < frames; ++i) {
      double v = 0.0;
      for (const Pulse& p : pulses) v = std::max(v, pulseAt(p, i * scale));
      curve[i] = static_cast<float>(std::clamp(v, 0.0, 1.0));
    }
  }
  return timeline;
}

}  // namespace facsimile::synth
