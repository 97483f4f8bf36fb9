// facsimile bench track: the whole of `facsimile track` on a 440×330 synthetic
// sequence (the demo's, rendered first and not timed), with every output written —
// the CSVs, aus.png, the three videos, animation.glb — and the wall time of each
// stage of the loop per frame (track/stage_times.h). The issue's
// target: 30 fps for the whole pipeline, the paper's system in real time on a CPU.
// A 60-frame run lasts two seconds, and a shared machine's neighbours move it by
// 10-20%: the track runs --repeat times and the median run is the one reported.
#include "app/bench_track.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "app/flow_options.h"
#include "core/error.h"
#include "fit/face_source.h"
#include "gpu/context.h"
#include "io/output_folder.h"
#include "synth/au_timeline.h"
#include "synth/synth_folder.h"
#include "track/track_run.h"

namespace facsimile::app {

namespace {

namespace fs = std::filesystem;

constexpr double kTargetFps = 30.0;

struct TrackBench {
  std::string sequence = "surprise";
  int frames = 0;    // 0: the sequence's own length
  int repeat = 3;    // tracks of the sequence; the median is reported
  std::string keep;  // keep the sequence and the outputs here instead of a temporary folder
  FlowOptions flow;
  Backend backend = Backend::Gpu;
};

// A temporary folder, removed with everything in it when the bench ends.
class ScratchFolder {
 public:
  ScratchFolder()
      : path_(fs::temp_directory_path() / ("facsimile-bench-track-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void run(const TrackBench& c) {
  const synth::Sequence sequence = synth::parseSequence(c.sequence);
  if (c.frames < 0 || c.frames == 1) throw InputError("--frames " + std::to_string(c.frames) + ": expected 2 or more (0: the sequence's own length)");
  if (c.repeat < 1 || c.repeat > 100) throw InputError("--repeat " + std::to_string(c.repeat) + ": expected 1..100");
  const int frames = c.frames > 0 ? c.frames : synth::defaultFrames(sequence);
  const flow::FlowParams params = c.flow.params();
  if (!c.keep.empty()) io::checkOutputFolder(c.keep, "--keep");

  std::unique_ptr<ScratchFolder> scratch;
  if (c.keep.empty()) scratch = std::make_unique<ScratchFolder>();
  const fs::path folder = c.keep.empty() ? scratch->path() : fs::path(c.keep);
  const synth::AuTimeline timeline = synth::scriptedTimeline(sequence, frames);
  std::string device;
  {
    const std::unique_ptr<gpu::Context> context = makeContext();
    device = context->info().name;
    synth::writeSynthFolder(*context, fit::loadFace(fit::FaceSource{}), timeline, (folder / "sequence").string());
  }

  track::TrackSettings settings;
  settings.input = (folder / "sequence" / "frames").string();
  settings.regions = (folder / "sequence" / "regions.json").string();
  settings.flow = params;
  settings.backend = c.backend;
  settings.neutralFrames = std::max(1, timeline.neutralLeadIn() - 1);
  settings.fps = synth::kFrameRate;
  // One device for every run's flows, as the demo's: stage 1 compiled once.
  const std::unique_ptr<gpu::Context> flowContext = c.backend == Backend::Gpu ? makeContext() : nullptr;
  settings.flowContext = flowContext.get();
  settings.device = deviceOption();
  // Every run writes the same outputs over the last one's.
  std::vector<track::TrackSummary> runs;
  for (int i = 0; i < c.repeat; ++i) runs.push_back(track::trackToFolder(settings, (folder / "track").string()));
  std::vector<const track::TrackSummary*> bySpeed;
  for (const track::TrackSummary& run : runs) bySpeed.push_back(&run);
  std::sort(bySpeed.begin(), bySpeed.end(),
            [](const track::TrackSummary* a, const track::TrackSummary* b) { return a->fps() < b->fps(); });
  const track::TrackSummary& s = *bySpeed[bySpeed.size() / 2];

  std::printf("bench track: %s, %d frames of 440x330, %s backend, device %s\nflow: %s\n\n", c.sequence.c_str(), s.frames,
              c.backend == Backend::Gpu ? "gpu" : "cpu", device.c_str(), flow::describe(params).c_str());
  const track::StageTimes& t = s.stages;
  const double n = std::max(1, s.frames), total = t.total();
  std::printf("%-9s %9s %7s\n", "stage", "ms/frame", "share");
  const std::pair<const char*, double> rows[] = {
      {"decode", t.decode}, {"flow", t.flow},     {"fit", t.fit},       {"detect", t.detect}, {"face fit", t.faceFit},
      {"au", t.au},         {"deform", t.deform}, {"render", t.render}, {"encode", t.encode}, {"write", t.write}};
  for (const auto& [name, ms] : rows) std::printf("%-9s %9.2f %6.1f%%\n", name, ms / n, 100.0 * ms / std::max(total, 1e-9));
  std::printf("%-9s %9.2f\n\n", "total", total / n);
  const double fps = s.fps();
  std::printf("%d frames in %.2f s: %.1f fps (target %.0f fps: %s)", s.frames, s.seconds, fps, kTargetFps,
              fps >= kTargetFps ? "met" : "MISSED");
  if (runs.size() > 1) {
    std::printf(", the median of %zu runs:", runs.size());
    for (const track::TrackSummary& run : runs) std::printf(" %.1f", run.fps());
  }
  std::printf("\n");
  std::printf("re-anchors: %d; next frames' flows started ahead and withdrawn: %d\n", s.reanchors, s.withdrawn);
  std::printf(
      "decode: reading frames; flow: the two flows a frame (previous and anchor to this one), run beside the frame\n"
      "before's writing (on a GPU, also beside its fit: FrameTrackerSettings::lookAhead); fit: region tracking;\n"
      "detect: the cascades' search (none here: the regions are given); face fit: the 3D face fitted once to the\n"
      "first frame; au: Table 2 and the AUs; deform, render: the 3D face (with readback); encode: the three videos;\n"
      "write: the CSVs, overlays, side-by-side composition, aus.png, animation.glb\n");
  if (!c.keep.empty()) std::printf("kept the sequence and the outputs in '%s'\n", c.keep.c_str());
}

}  // namespace

void addTrackBench(CLI::App& bench) {
  auto c = std::make_shared<TrackBench>();
  auto* command = bench.add_subcommand("track", "fps and ms per stage of the whole track pipeline on a 440x330 sequence");
  command->add_option("--sequence", c->sequence, "surprise, smile or blink")->capture_default_str();
  command->add_option("--frames", c->frames, "frames to render and track (0: the sequence's own length)")
      ->capture_default_str();
  command->add_option("--repeat", c->repeat, "tracks of the sequence, the median reported (1..100)")
      ->capture_default_str();
  command->add_option("--keep", c->keep, "keep the sequence and the outputs in this folder");
  addFlowOptions(*command, c->flow);
  addBackendOption(*command, c->backend);
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
