// facsimile bench track: the whole of `facsimile track` on a synthetic sequence (the
// demo's, rendered first and written as an H.264 video, as a webcam's recording is,
// neither timed) at each frame size asked for — 440×330,
// 1280×720 and 1920×1080 by default, the same scene with the face at the same share
// of the frame — with every output written (the CSVs, aus.png, the three videos,
// animation.glb), and per size the wall time of each stage per frame
// (track/stage_times.h), the fps, its ratio to the first size's (issue 18's target:
// 1920×1080 at 0.8× or more of 440×330) and the peak resident memory. A 60-frame
// run lasts about two seconds and a shared machine's neighbours move it by 10-20%:
// each size is tracked --repeat times and its median run is the one reported; the
// sizes' runs are interleaved, so a slow minute falls on all of them alike.
#include "app/bench_track.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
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
#include "synth/sequence_renderer.h"
#include "synth/synth_folder.h"
#include "synth/synth_video.h"
#include "track/frame_tracker.h"
#include "track/track_run.h"

namespace facsimile::app {

namespace {

namespace fs = std::filesystem;

constexpr double kTargetFps = 30.0;    // the first size's, the paper's system in real time
constexpr double kTargetRatio = 0.8;   // the last size's fps over the first's (issue 18)

struct TrackBench {
  std::string sequence = "surprise";
  std::vector<std::string> sizes{"440x330", "1280x720", "1920x1080"};
  int frames = 0;    // 0: the sequence's own length
  int repeat = 3;    // tracks of the sequence at each size; the median is reported
  std::string keep;  // keep the sequences and the outputs here instead of a temporary folder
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

// This process's resident memory now, MiB (Linux's /proc/self/status VmRSS; 0 elsewhere).
double residentMiB() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kib = 0.0;
      status >> kib;
      return kib / 1024.0;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0.0;
}

// The peak of residentMiB() over a run's frames, and the resident memory at the
// 1,000th frame and at the last: a soak (--frames 10000) shows whether memory grows with
// the video (issue 21's target: the last within 5% of the 1,000th).
class MemoryWatch final : public track::TrackObserver {
 public:
  static constexpr int kEarly = 1000;
  void written(int frame, double) override {
    const double now = residentMiB();
    peak_ = std::max(peak_, now);
    if (frame == kEarly) early_ = now;
    last_ = now;
  }
  [[nodiscard]] double peak() const { return peak_; }
  [[nodiscard]] double early() const { return early_; }  // 0 for a run shorter than kEarly
  [[nodiscard]] double last() const { return last_; }

 private:
  double peak_ = 0.0, early_ = 0.0, last_ = 0.0;
};

struct SizeRuns {
  int width = 0, height = 0;
  track::TrackSettings settings;
  fs::path output;
  std::vector<track::TrackSummary> runs;
  double peakMiB = 0.0, earlyMiB = 0.0, lastMiB = 0.0;  // the last run's, at frame 1,000 and at its end
  [[nodiscard]] const track::TrackSummary& median() const {
    std::vector<const track::TrackSummary*> bySpeed;
    for (const track::TrackSummary& run : runs) bySpeed.push_back(&run);
    std::sort(bySpeed.begin(), bySpeed.end(),
              [](const track::TrackSummary* a, const track::TrackSummary* b) { return a->fps() < b->fps(); });
    return *bySpeed[bySpeed.size() / 2];
  }
};

void run(const TrackBench& c) {
  const synth::Sequence sequence = synth::parseSequence(c.sequence);
  if (c.frames < 0 || c.frames == 1) throw InputError("--frames " + std::to_string(c.frames) + ": expected 2 or more (0: the sequence's own length)");
  if (c.repeat < 1 || c.repeat > 100) throw InputError("--repeat " + std::to_string(c.repeat) + ": expected 1..100");
  if (c.sizes.empty()) throw InputError("--sizes: expected one or more WIDTHxHEIGHT");
  std::vector<SizeRuns> sizes(c.sizes.size());
  for (size_t i = 0; i < c.sizes.size(); ++i) parseSize(c.sizes[i], "--sizes", sizes[i].width, sizes[i].height);
  const int frames = c.frames > 0 ? c.frames : synth::defaultFrames(sequence);
  const flow::FlowParams params = c.flow.params();
  if (!c.keep.empty()) io::checkOutputFolder(c.keep, "--keep");

  std::unique_ptr<ScratchFolder> scratch;
  if (c.keep.empty()) scratch = std::make_unique<ScratchFolder>();
  const fs::path folder = c.keep.empty() ? scratch->path() : fs::path(c.keep);
  const synth::AuTimeline timeline = synth::scriptedTimeline(sequence, frames);
  std::string device, codec;
  {
    const std::unique_ptr<gpu::Context> context = makeContext();
    device = context->info().name;
    const fit::FaceAssets face = fit::loadFace(fit::FaceSource{});
    for (SizeRuns& size : sizes) {
      const std::string name = std::to_string(size.width) + "x" + std::to_string(size.height);
      synth::SynthFraming framing;
      framing.width = size.width;
      framing.height = size.height;
      synth::writeSynthFolder(*context, face, timeline, (folder / name / "sequence").string(), framing);
      const synth::SynthVideo video = synth::writeSynthVideo((folder / name / "sequence" / "frames").string(),
                                                             (folder / name / "sequence.mp4").string(), synth::kFrameRate);
      codec = video.codec;
      size.settings.input = video.path;
      size.settings.regions = (folder / name / "sequence" / "regions.json").string();
      size.output = folder / name / "track";
    }
  }
  // One device for every run's flows, as the demo's: stage 1 compiled once.
  const std::unique_ptr<gpu::Context> flowContext = c.backend == Backend::Gpu ? makeContext() : nullptr;
  for (SizeRuns& size : sizes) {
    size.settings.flow = params;
    size.settings.backend = c.backend;
    // A sequence stretched to thousands of frames (a soak) has a lead-in longer than
    // the most neutral frames track takes: the first thousand of it, then.
    size.settings.neutralFrames = std::clamp(timeline.neutralLeadIn() - 1, 1, track::kMaxNeutralFrames);
    size.settings.fps = synth::kFrameRate;
    size.settings.flowContext = flowContext.get();
    size.settings.device = deviceOption();
  }
  // Interleaved: round k tracks every size once, each writing over its last outputs.
  for (int k = 0; k < c.repeat; ++k)
    for (SizeRuns& size : sizes) {
      MemoryWatch memory;
      size.runs.push_back(track::trackToFolder(size.settings, size.output.string(), &memory));
      size.peakMiB = std::max(size.peakMiB, memory.peak());
      size.earlyMiB = memory.early();
      size.lastMiB = memory.last();
    }

  std::printf(
      "bench track: %s, %d frames as %s video, the face at %.0f%% of the frame's height, %s backend, device %s\nflow: "
      "%s\n\n",
      c.sequence.c_str(), frames, codec.c_str(), 100.0 * synth::kFaceHeightShare,
      c.backend == Backend::Gpu ? "gpu" : "cpu", device.c_str(), flow::describe(params).c_str());
  std::printf("%-10s", "ms/frame");
  for (const SizeRuns& size : sizes) std::printf(" %11s", (std::to_string(size.width) + "x" + std::to_string(size.height)).c_str());
  std::printf("\n");
  using Stage = double track::StageTimes::*;
  const std::pair<const char*, Stage> rows[] = {
      {"decode", &track::StageTimes::decode}, {"flow", &track::StageTimes::flow},
      {"fit", &track::StageTimes::fit},       {"detect", &track::StageTimes::detect},
      {"face fit", &track::StageTimes::faceFit}, {"au", &track::StageTimes::au},
      {"deform", &track::StageTimes::deform}, {"render", &track::StageTimes::render},
      {"encode", &track::StageTimes::encode}, {"write", &track::StageTimes::write}};
  for (const auto& [name, stage] : rows) {
    std::printf("%-10s", name);
    for (const SizeRuns& size : sizes) {
      const track::TrackSummary& s = size.median();
      std::printf(" %11.2f", s.stages.*stage / std::max(1, s.frames));
    }
    std::printf("\n");
  }
  std::printf("%-10s", "total");
  for (const SizeRuns& size : sizes) std::printf(" %11.2f", size.median().stages.total() / std::max(1, size.median().frames));
  std::printf("\n%-10s", "fps");
  for (const SizeRuns& size : sizes) std::printf(" %11.1f", size.median().fps());
  std::printf("\n%-10s", "vs first");
  for (const SizeRuns& size : sizes) std::printf(" %10.2fx", size.median().fps() / sizes.front().median().fps());
  std::printf("\n%-10s", "peak MiB");
  for (const SizeRuns& size : sizes) std::printf(" %11.0f", size.peakMiB);
  std::printf("\n%-10s", "re-anchors");
  for (const SizeRuns& size : sizes) std::printf(" %11d", size.median().reanchors);
  std::printf("\n%-10s", "re-frames");
  for (const SizeRuns& size : sizes) std::printf(" %11d", size.median().reframes);
  std::printf("\n\n");
  for (const SizeRuns& size : sizes) {
    std::printf("%dx%d: every run's fps:", size.width, size.height);
    for (const track::TrackSummary& r : size.runs) std::printf(" %.1f", r.fps());
    std::printf("\n");
  }
  if (frames > MemoryWatch::kEarly) {
    std::printf("\n");
    for (const SizeRuns& size : sizes)
      std::printf("%dx%d: resident %.0f MiB at frame %d, %.0f MiB at frame %d (%+.1f%%; target within 5%%: %s)\n",
                  size.width, size.height, size.earlyMiB, MemoryWatch::kEarly, size.lastMiB, frames,
                  100.0 * (size.lastMiB / size.earlyMiB - 1.0),
                  size.lastMiB <= 1.05 * size.earlyMiB ? "met" : "MISSED");
  }
  const double first = sizes.front().median().fps(), last = sizes.back().median().fps();
  std::printf("\n%s: %.1f fps (target %.0f: %s)", c.sizes.front().c_str(), first, kTargetFps,
              first >= kTargetFps ? "met" : "MISSED");
  if (sizes.size() > 1)
    std::printf("; %s at %.2fx of it (target %.1fx: %s)", c.sizes.back().c_str(), last / first, kTargetRatio,
                last / first >= kTargetRatio ? "met" : "MISSED");
  std::printf("\n");
  std::printf(
      "decode: reading frames; flow: the two flows a frame (previous and anchor to this one) in the face's frame,\n"
      "with its resampling, run beside the frame before's writing; fit: region tracking and the cut test; detect:\n"
      "the cascades' search (none here: the regions are given); face fit: the 3D face fitted once to the first\n"
      "frame; au: Table 2 and the AUs; deform, render: the 3D face (with readback); encode: the three videos;\n"
      "write: the CSVs, overlays, side-by-side composition, aus.png, animation.glb; peak MiB: resident memory\n");
  if (!c.keep.empty()) std::printf("kept the sequences and the outputs in '%s'\n", c.keep.c_str());
}

}  // namespace

void addTrackBench(CLI::App& bench) {
  auto c = std::make_shared<TrackBench>();
  auto* command = bench.add_subcommand("track", "fps and ms per stage of the whole track pipeline at several frame sizes");
  command->add_option("--sequence", c->sequence, "surprise, smile or blink")->capture_default_str();
  command->add_option("--sizes", c->sizes, "frame sizes WxH, the first the reference of the ratios")
      ->delimiter(',')
      ->capture_default_str();
  command->add_option("--frames", c->frames, "frames to render and track (0: the sequence's own length)")
      ->capture_default_str();
  command->add_option("--repeat", c->repeat, "tracks of the sequence at each size, the median reported (1..100)")
      ->capture_default_str();
  command->add_option("--keep", c->keep, "keep the sequences and the outputs in this folder");
  addFlowOptions(*command, c->flow);
  addBackendOption(*command, c->backend);
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
