// facsimile track INPUT -o DIR [--regions F | --init auto] [--face F | --photo P
// [--points F]] [--backend] [--preset] [--set]: the regions of paper §4.3-4.5
// tracked through a video (or an image pattern, or a folder of images), with their
// motion, Table 2's actions and the AUs written frame by frame into DIR, and the 3D
// face driven by them (track/track_outputs.h lists the files). A progress bar on
// stderr while it works (plain lines when stderr is not a terminal), the summary on
// stdout.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/face_source.h"
#include "app/flow_options.h"
#include "app/progress.h"
#include "app/stop_signals.h"
#include "core/error.h"
#include "track/track_run.h"

namespace facsimile::app {

namespace {

struct TrackCommand {
  std::string input, output, regions, init;
  FlowOptions flow;
  fit::FaceSource face;
  Backend backend = Backend::Gpu;
  int neutralFrames = 10;
  int maxFrames = 0;  // 0: all
};

// The run's progress on stderr, and the cascades' finds on stdout between its bars.
class ProgressObserver final : public track::TrackObserver {
 public:
  void started(int frames) override { progress_.emplace(stderr, Progress::stderrIsTerminal(), frames, "track"); }
  void detected(int frame, const motion::Detection& found) override {
    if (progress_) progress_->clear();
    std::printf("frame %d: face %dx%d at (%d, %d), eyes %s, mouth %s\n", frame, found.face.width, found.face.height,
                found.face.x, found.face.y, found.eyesFound ? "detected" : "placed by proportion",
                found.mouthFound ? "detected" : "placed by proportion");
  }
  void written(int frame, double seconds) override {
    if (progress_) progress_->update(frame, seconds);
  }
  void ended(int frames, double seconds) override {
    if (progress_) progress_->finish(frames, seconds);
  }
  [[nodiscard]] std::string stopRequested() const override { return StopSignals::requested(); }

 private:
  std::optional<Progress> progress_;
};

void run(const TrackCommand& c) {
  track::TrackSettings settings;
  settings.input = c.input;
  settings.regions = c.regions;
  settings.init = c.init;
  settings.flow = c.flow.params();
  settings.backend = c.backend;
  settings.neutralFrames = c.neutralFrames;
  settings.maxFrames = c.maxFrames;
  settings.face = c.face;
  settings.device = deviceOption();
  ProgressObserver progress;
  const StopSignals stop;  // Ctrl-C ends the run with its files whole
  const track::TrackSummary s = track::trackToFolder(settings, c.output, &progress);
  std::string files;
  for (const std::string& path : s.files)
    files += (files.empty() ? "" : ", ") + std::filesystem::path(path).filename().string();
  std::printf("3D face: %s\n", s.faceDescription.c_str());
  for (const std::string& note : s.notes) std::printf("note: %s\n", note.c_str());
  std::printf("%d frames, %d with a tracked face (%d tracks), %.1f fps; wrote %s in '%s'\n", s.frames, s.withFace,
              s.tracks, s.fps(), files.c_str(), c.output.c_str());
  const track::StageTimes& t = s.stages;
  const double n = std::max(1, s.frames);
  std::printf("per frame (ms): decode %.1f, flow %.1f, fit %.1f, detect %.1f, landmarks %.1f, au %.2f, deform %.2f, "
              "render %.1f, encode %.1f, write %.1f; once: the 3D face's fit %.0f ms\n",
              t.decode / n, t.flow / n, t.fit / n, t.detect / n, t.landmarks / n, t.au / n, t.deform / n, t.render / n,
              t.encode / n, t.write / n, t.faceFit);
  if (s.withFace == 0)
    throw InputError("input '" + c.input + "': no face found in any of its " + std::to_string(s.frames) +
                     " frames (every row of aus.csv has success 0); give the regions with --regions FILE");
}

}  // namespace

void registerTrack(CLI::App& app) {
  auto c = std::make_shared<TrackCommand>();
  auto* command = app.add_subcommand("track", "track the face's regions through a video: motion, actions, AUs");
  command->add_option("INPUT", c->input, "video file, printf-style image pattern (frames/%04d.png) or folder of images")
      ->required();
  command->add_option("-o,--output", c->output, "output folder (created if missing)")->required();
  command->add_option("--regions", c->regions, "regions.json with the six regions in the first frame");
  command->add_option("--init", c->init, "'auto': find the regions with OpenCV's cascades");
  command->add_option("--neutral-frames", c->neutralFrames, "frames at rest at the start (Table 2's thresholds)")
      ->capture_default_str();
  command->add_option("--frames", c->maxFrames, "track only the first N frames (0: all)")->capture_default_str();
  addFaceSourceOptions(*command, c->face, "the generic face fitted to the first tracked frame");
  addFlowOptions(*command, c->flow);
  addBackendOption(*command, c->backend);
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
