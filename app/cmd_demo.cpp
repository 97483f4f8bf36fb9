// facsimile demo [-o DIR] [--sizes S,...] [--sequences Q,... | --all-aus]
// [--length-scale S] [face and flow options]: the closed loop of issue 5. Each
// sequence (by default the paper's three, surprise, smile, blink; with --all-aus
// every AU aus.csv has a column for, alone, and FACS' usual combinations —
// engine/synth/au_timeline.h) is rendered on the 3D face (synth/synth_folder.h) at
// each face size (issue 18: a small face, the paper's 440×330 close-up, a large
// face in a 1080p frame; --all-aus: the close-up unless --sizes says) into
// DIR/<size>/<sequence>/, tracked in-process from its
// known first-frame regions into DIR/<size>/<sequence>/track/ (the files of
// `facsimile track`), and what the tracker read is scored against the truth
// (engine/synth/loop_metrics.h). One table for all goes to stdout and, with the
// numbers, to DIR/demo.json. Exit 0 whether or not the targets are met: the table
// says which.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/face_source.h"
#include "app/flow_options.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/folder_lock.h"
#include "motion/aus_csv.h"
#include "synth/au_timeline.h"
#include "synth/loop_metrics.h"
#include "synth/synth_folder.h"
#include "track/track_run.h"

namespace facsimile::app {

namespace {

namespace fs = std::filesystem;

// The face sizes the loop runs at: the frame, and the neutral face's height (chin
// to hairline) in it.
struct DemoSize {
  const char* name;
  int width, height;
  double faceHeight;
};
constexpr DemoSize kSizes[] = {{"small", 440, 330, 120.0}, {"default", 440, 330, 297.0}, {"large", 1920, 1080, 700.0}};

struct DemoCommand {
  std::string output = "demo";
  std::vector<std::string> sizes{"small", "default", "large"};
  bool sizesGiven = false;
  std::vector<std::string> sequences = synth::sequenceNames();
  bool sequencesGiven = false, allAus = false;
  fit::FaceSource source;
  double lengthScale = 1.0;
  FlowOptions flow;
  Backend backend = Backend::Gpu;
};

struct SequenceRun {
  std::string size, name;
  synth::SequenceScore score;
  int frames = 0, withFace = 0, reanchors = 0;
  double trackFps = 0.0, synthFps = 0.0;
};

std::string numberOrNa(double v, const char* format) {
  if (!std::isfinite(v)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

void printTable(const std::vector<SequenceRun>& runs) {
  size_t width = 9;
  for (const SequenceRun& run : runs) width = std::max(width, run.name.size());
  const int w = static_cast<int>(width);
  std::printf("\n%-8s %-*s %-6s %7s %6s %6s %6s  %s\n", "size", w, "sequence", "AU", "r", "MAE", "truth", "read",
              "target r >= 0.9");
  std::printf("%-8s %-*s %-6s %7s %6s %6s %6s\n", "", w, "", "", "", "(0-5)", "peak", "peak");
  for (const SequenceRun& run : runs) {
    const std::string who = [&] {
      char text[128];
      std::snprintf(text, sizeof text, "%-8s %-*s", run.size.c_str(), w, run.name.c_str());
      return std::string(text);
    }();
    for (const synth::DrivenScore& s : run.score.driven) {
      if (!s.read) {
        std::printf("%s %-6s %7s %6s %6.2f %6s  MISSED: not read (aus.csv's %s cells are empty)\n", who.c_str(),
                    s.au.c_str(), "-", "-", s.truthPeak, "-", s.au.c_str());
        continue;
      }
      std::printf("%s %-6s %7s %6.2f %6.2f %6.2f  %s\n", who.c_str(), s.au.c_str(),
                  numberOrNa(s.correlation, "%.3f").c_str(), s.meanAbsError, s.truthPeak, s.recoveredPeak,
                  std::isfinite(s.correlation) ? (s.met() ? "met" : "MISSED")
                                               : "MISSED (a flat curve has no correlation)");
    }
    std::printf("%s leakage: highest AU not driven %s %.2f (target <= 1.0: %s)", who.c_str(),
                run.score.leakAu.empty() ? "-" : run.score.leakAu.c_str(), run.score.leak,
                run.score.leakageMet() ? "met" : "MISSED");
    if (!run.score.coupledAu.empty())
      std::printf("; %s %.2f is read off the same measure as a driven AU, not counted", run.score.coupledAu.c_str(),
                  run.score.coupled);
    std::printf("\n%s %d frames, %d tracked, %d re-anchorings; track %.1f fps, synth %.1f fps\n", who.c_str(),
                run.frames, run.withFace, run.reanchors, run.trackFps, run.synthFps);
  }
}

void run(const DemoCommand& c) {
  if (!(c.lengthScale >= 0.1 && c.lengthScale <= 10.0))
    throw InputError("--length-scale " + std::to_string(c.lengthScale) + ": expected 0.1..10");
  std::vector<DemoSize> sizes;
  if (c.allAus && c.sequencesGiven) throw InputError("--all-aus: not with --sequences (it names its own)");
  const std::vector<std::string> sizeNames =
      c.allAus && !c.sizesGiven ? std::vector<std::string>{"default"} : c.sizes;
  const std::vector<std::string> sequenceNames = c.allAus ? synth::allAuSequenceNames() : c.sequences;
  std::vector<synth::Sequence> sequences;
  for (const std::string& name : sequenceNames) sequences.push_back(synth::parseSequence(name));
  if (sequences.empty()) throw InputError("--sequences: expected one or more sequences");
  for (const std::string& name : sizeNames) {
    const DemoSize* found = nullptr;
    for (const DemoSize& s : kSizes)
      if (name == s.name) found = &s;
    if (!found) throw InputError("--sizes: '" + name + "' is not one of small, default, large");
    sizes.push_back(*found);
  }
  if (sizes.empty()) throw InputError("--sizes: expected one or more of small, default, large");
  const io::FolderLock lock(c.output);  // one run at a time into it
  const flow::FlowParams flowParams = c.flow.params();  // a bad --preset or --set before any work
  const fit::FaceAssets face = fit::loadFace(c.source);
  std::vector<SequenceRun> runs;
  nlohmann::json report = nlohmann::json::object();
  report["face"] = face.description;
  report["targets"] = {{"correlation", synth::kTargetCorrelation}, {"leakage", synth::kTargetLeakage}};
  bool allMet = true;
  // One device for the three tracks' flows: stage 1 is compiled once, not three times.
  const std::unique_ptr<gpu::Context> flowContext = c.backend == Backend::Gpu ? makeContext() : nullptr;
  for (const DemoSize& size : sizes) {
    for (const synth::Sequence& sequence : sequences) {
      const std::string& name = sequence.name();
      const int frames = std::max(2, static_cast<int>(std::lround(synth::defaultFrames(sequence) * c.lengthScale)));
      const synth::AuTimeline timeline = synth::scriptedTimeline(sequence, frames);
      const fs::path folder = fs::path(c.output) / size.name / name;
      synth::SynthFraming framing;
      framing.width = size.width;
      framing.height = size.height;
      framing.faceHeight = size.faceHeight;
      synth::SynthResult made;
      {
        // The renderer's context goes before the track makes the 3D face's.
        const std::unique_ptr<gpu::Context> context = makeContext();
        made = synth::writeSynthFolder(*context, face, timeline, folder.string(), framing);
      }
      track::TrackSettings settings;
      settings.input = (folder / "frames").string();
      settings.regions = (folder / "regions.json").string();
      settings.flow = flowParams;
      settings.backend = c.backend;
      // The thresholds and baselines learn from the neutral lead-in: frames 2.. of it
      // (the first frame has no motion yet).
      settings.neutralFrames = std::max(1, timeline.neutralLeadIn() - 1);
      settings.fps = synth::kFrameRate;
      settings.flowContext = flowContext.get();
      settings.device = deviceOption();
      const track::TrackSummary tracked = track::trackToFolder(settings, (folder / "track").string());

      const motion::AusTable truth = motion::readAusCsv((folder / "truth_aus.csv").string());
      const motion::AusTable read = motion::readAusCsv((folder / "track" / "aus.csv").string());
      synth::AuCurves truthCurves;
      // Every column the timeline moves: its AUs, and what they move besides (an AU on
      // one side moves the AU's own column by half, an AU on both sides each side's).
      for (const auto& [au, curve] : truth.intensities)
        if (std::any_of(curve.begin(), curve.end(), [](double v) { return v > 0.0; })) truthCurves[au] = curve;
      // A driven AU with no column (AU16: the 3D face has it, aus.csv does not) is
      // scored as not read, its truth from the timeline.
      for (const std::string& au : timeline.driven()) {
        if (truth.intensities.contains(au)) continue;
        std::vector<double>& curve = truthCurves[au];
        for (float v : timeline.curves.at(au)) curve.push_back(5.0 * v);
      }
      SequenceRun r;
      r.size = size.name;
      r.name = name;
      r.score = synth::scoreSequence(truthCurves, read.intensities, read.success);
      r.frames = tracked.frames;
      r.withFace = tracked.withFace;
      r.reanchors = tracked.reanchors;
      r.trackFps = tracked.fps();
      r.synthFps = timeline.frames / std::max(made.seconds, 1e-9);
      const bool met = r.score.correlationMet() && r.score.leakageMet() && r.withFace == r.frames;
      allMet = allMet && met;

      nlohmann::json driven = nlohmann::json::array();
      for (const synth::DrivenScore& s : r.score.driven)
        driven.push_back({{"au", s.au},
                          {"read", s.read},
                          {"correlation", std::isfinite(s.correlation) ? nlohmann::json(s.correlation) : nlohmann::json()},
                          {"mae", s.meanAbsError},
                          {"truth_peak", s.truthPeak},
                          {"read_peak", s.recoveredPeak},
                          {"met", s.met()}});
      report["sizes"][size.name]["frame"] = {size.width, size.height};
      report["sizes"][size.name]["face_height"] = size.faceHeight;
      report["sizes"][size.name]["sequences"][name] = {{"frames", r.frames},
                                   {"tracked_frames", r.withFace},
                                   {"reanchors", r.reanchors},
                                   {"driven", driven},
                                   {"leak_au", r.score.leakAu},
                                   {"leak", r.score.leak},
                                   {"coupled_au", r.score.coupledAu},
                                   {"coupled", r.score.coupled},
                                   {"track_fps", r.trackFps},
                                   {"synth_fps", r.synthFps},
                                   {"met", met}};
      runs.push_back(r);
    }
  }
  report["all_met"] = allMet;
  const std::string text = report.dump(1) + "\n";
  io::writeFileAtomically((fs::path(c.output) / "demo.json").string(), {text.data(), text.size()});
  printTable(runs);
  std::printf("\ntargets (every driven AU read, r >= %.1f, no AU not driven above %.1f, every frame tracked): %s\n",
              synth::kTargetCorrelation, synth::kTargetLeakage, allMet ? "all met" : "NOT all met (see MISSED above)");
  std::printf("wrote %s/<size>/<sequence>/{frames,truth_aus.csv,regions.json,track/} and %s/demo.json\n",
              c.output.c_str(), c.output.c_str());
  // The closed loop is a check: a miss fails the run (scripts and CI see it), the
  // files it scored written whole all the same.
  if (!allMet)
    throw Error("demo: the targets were not all met (the MISSED lines above); its files in '" + c.output +
                "' are complete");
}

}  // namespace

void registerDemo(CLI::App& app) {
  auto c = std::make_shared<DemoCommand>();
  auto* command =
      app.add_subcommand("demo", "the closed loop: synthesise surprise, smile and blink, track them, score the AUs");
  command->add_option("-o,--output", c->output, "output folder (created if missing)")->capture_default_str();
  addFaceSourceOptions(*command, c->source);
  command->add_option("--sizes", c->sizes,
                      "face sizes: small (a 120-px face in 440x330), default (297 px in 440x330), large (700 px in "
                      "1920x1080)")
      ->delimiter(',')
      ->capture_default_str();
  command->add_option("--sequences", c->sequences,
                      "the sequences: surprise, smile, blink, or AUs joined by '+' (AU06, AU06+AU12, AU12_L)")
      ->delimiter(',')
      ->capture_default_str();
  command->add_flag("--all-aus", c->allAus,
                    "every AU aus.csv has a column for, alone, FACS' combinations (AU06+AU12, AU01+AU02+AU05+AU26, "
                    "AU04+AU07, AU09+AU10, AU17+AU24, AU23+AU24) and one side alone (AU01_L, AU02_R, AU04_L, AU12_L, "
                    "AU12_R, AU15_R); at the default size unless --sizes says");
  command->add_option("--length-scale", c->lengthScale, "stretch (>1) or shorten (<1) every sequence")
      ->capture_default_str();
  addFlowOptions(*command, c->flow);
  addBackendOption(*command, c->backend);
  command->callback([c, command] {
    c->sizesGiven = command->count("--sizes") > 0;
    c->sequencesGiven = command->count("--sequences") > 0;
    run(*c);
  });
}

}  // namespace facsimile::app
