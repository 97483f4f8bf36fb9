// facsimile bench flow [--size WxH] [--repeat N] [A B]: ms per stage per backend for
// both presets, beside OpenCV's DIS (medium) and Farnebäck timed in the same run,
// with the ratios, and the flows of one tracked frame (pairs, slots, a region).
// Speed targets live here, never in unit tests.
#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "app/bench_face.h"
#include "app/bench_track.h"
#include "app/commands.h"
#include "app/flow_options.h"
#include "app/timing.h"
#include "core/error.h"
#include "flow/cpu.h"
#include "flow/gpu.h"
#include "flow/peers.h"
#include "flow/roi.h"
#include "flow/synthetic.h"
#include "io/image_io.h"
#include "motion/anthropometric.h"
#include "motion/region_tracker.h"

#include <opencv2/core.hpp>

namespace facsimile::app {

namespace {

struct BenchCommand {
  std::string size = "440x330";
  std::string first, second;
  int repeat = 5;
  bool noCpu = false;
};

// Per-stage medians over `repeat` runs of `run`, which reports its StageTimes.
template <typename F>
flow::StageTimes medianStages(int repeat, F&& run) {
  std::vector<flow::StageTimes> all;
  for (int i = 0; i < repeat; ++i) all.push_back(run());
  auto medianOf = [&](double flow::StageTimes::*field) {
    std::vector<double> v;
    for (const auto& t : all) v.push_back(t.*field);
    return median(std::move(v));
  };
  flow::StageTimes t;
  t.valid = all.front().valid;
  t.bandpass = medianOf(&flow::StageTimes::bandpass);
  t.warp = medianOf(&flow::StageTimes::warp);
  t.correlation = medianOf(&flow::StageTimes::correlation);
  t.propagation = medianOf(&flow::StageTimes::propagation);
  t.transfer = medianOf(&flow::StageTimes::transfer);
  return t;
}

// Per-stage device times over `repeat` runs of `run` on `gpu`, with its timestamps
// on for those runs only: they cost a little themselves (GpuFlow::setStageTiming),
// so the wall columns come from runs without them.
template <typename F>
flow::StageTimes deviceStages(flow::gpu::GpuFlow& gpu, int repeat, F&& run) {
  gpu.setStageTiming(true);
  const flow::StageTimes t = medianStages(repeat, [&] {
    run();
    return gpu.lastTimes();
  });
  gpu.setStageTiming(false);
  return t;
}

// A tracked frame's flows with the facsimile preset (track/frame_tracker.cpp):
// previous → t and anchor → t. As two pair computations (each building both
// pyramids), with the slot API (TrackFlows: one new pyramid, both flows in one
// submission) on the whole frame, on a region of interest the size of the synthetic
// face (flow/roi.h) with the tracker's margin, and there with the step flow chained
// as TrackFlows runs it. Wall ms per frame.
void runTrackFlowBench(const gpu::Context& context, const ImageF& a, const ImageF& b, int repeat) {
  const flow::FlowParams params = flow::preset("facsimile");
  flow::gpu::GpuFlow pairs(context, params);
  flow::FlowField step, fromAnchor;
  // Three frames: the anchor a, the previous b, the current a (the flows differ in
  // their inputs' pyramids, which is all the timing sees).
  pairs.compute(a, b, step);
  const double twoPairs = medianMs(repeat, [&] {
    pairs.compute(b, a, step);
    pairs.compute(a, a, fromAnchor);
  });
  // The synthetic face's box in a 440×330 frame (facsimile synth), scaled.
  const double sx = a.width / 440.0, sy = a.height / 330.0;
  const flow::Box face{112 * sx, 74 * sy, 327 * sx, 307 * sy};
  const int margin = flow::kRoiMargin + static_cast<int>(motion::RegionTracker::kReanchorDistance);
  const flow::Roi roi = flow::roiAround(face, margin, a.width, a.height, params);
  flow::gpu::GpuFlow slots(context, params);
  std::vector<flow::StageTimes> stages;
  auto perFrame = [&](const flow::Roi& region) {
    slots.load(0, a, region);  // the anchor
    slots.load(1, b, region);  // the previous frame
    const flow::FlowRequest requests[] = {{1, 2, &step}, {0, 2, &fromAnchor}};
    const auto frame = [&] {
      slots.load(2, a, region);
      slots.compute(requests);
    };
    frame();  // warm-up, and the anchor's and previous frame's pyramids
    const double ms = medianMs(repeat, frame);
    stages.push_back(deviceStages(slots, repeat, frame));
    return ms;
  };
  const double whole = perFrame(flow::wholeFrame(a.width, a.height));
  const double region = perFrame(roi);
  // As TrackFlows does it: anchor → t through the pyramid, kept, and previous → t
  // refined at full resolution from the flow between the anchor flows (FlowRequest::via).
  slots.load(0, a, roi);
  slots.load(1, b, roi);
  const flow::FlowRequest first{0, 1, &fromAnchor, nullptr, -1, true};
  slots.compute(std::span(&first, 1));
  int previous = 1;
  const auto chainedFrame = [&] {
    const int current = 3 - previous;  // slots 1 and 2 take turns
    slots.load(current, previous == 1 ? a : b, roi);
    const flow::FlowRequest requests[] = {{0, current, &fromAnchor, nullptr, -1, true},
                                          {previous, current, &step, nullptr, 0, false}};
    slots.compute(requests);
    previous = current;
  };
  chainedFrame();
  const double chained = medianMs(repeat, chainedFrame);
  stages.push_back(deviceStages(slots, repeat, chainedFrame));
  std::printf("\ntracked frame (facsimile preset: previous -> t and anchor -> t), ms per frame:\n");
  std::printf("  %-46s %9s %9s %9s %9s %9s\n", "", "bandpass", "warp", "correlate", "propagate", "wall ms");
  std::printf("  %-46s %9s %9s %9s %9s %9.2f\n", "two pair computations", "", "", "", "", twoPairs);
  auto row = [&](const std::string& name, const flow::StageTimes& t, double wall) {
    std::printf("  %-46s %9.2f %9.2f %9.2f %9.2f %9.2f\n", name.c_str(), t.bandpass, t.warp, t.correlation,
                t.propagation, wall);
  };
  row("slots: one pyramid + two flows, one submission", stages[0], whole);
  char name[96];
  std::snprintf(name, sizeof name, "slots on a %dx%d region (%.2fx fewer pixels)", roi.width, roi.height,
                static_cast<double>(a.width) * a.height / (static_cast<double>(roi.width) * roi.height));
  row(name, stages[1], region);
  row("the same, step flow chained (track's way)", stages[2], chained);
  std::printf("\n");
}

void runFlowBench(const BenchCommand& c) {
  ImageF a, b;
  if (!c.first.empty()) {
    a = io::loadGray(c.first);
    b = io::loadGray(c.second);
  } else {
    int w = 0, h = 0;
    parseSize(c.size, "--size", w, h);
    auto pair = flow::warpPair(flow::makeTexture(w, h, 7), flow::Motion::translation(1.5, -0.7));
    a = pair.frame1;
    b = pair.frame2;
  }
  if (c.repeat < 1 || c.repeat > 1000)
    throw InputError("--repeat " + std::to_string(c.repeat) + ": expected 1..1000");
  const std::string inputs = c.first.empty() ? "--size " + c.size : "'" + c.first + "' and '" + c.second + "'";
  for (const std::string name : {"paper", "facsimile"}) {
    try {
      flow::checkFramePair(a, b, flow::preset(name));
    } catch (const InputError& e) {
      throw InputError(inputs + " (preset " + name + "): " + e.what());
    }
  }
  const auto context = makeContext();
  std::printf("bench flow: %dx%d, median of %d runs (CPU reference: of %d), device %s\n\n", a.width, a.height,
              c.repeat, std::min(c.repeat, 3), context->info().name.c_str());

  flow::peers::disMedium(a, b);  // warm-up
  const double disMs = medianMs(c.repeat, [&] { flow::peers::disMedium(a, b); });
  const double farnebackMs = medianMs(c.repeat, [&] { flow::peers::farneback(a, b); });

  std::printf("%-10s %-8s %10s %10s %10s %10s %10s %10s %9s %9s\n", "preset", "backend", "bandpass", "warp",
              "correlate", "propagate", "transfer", "wall ms", "/DIS", "/Farneb.");
  for (const std::string name : {"paper", "facsimile"}) {
    const flow::FlowParams params = flow::preset(name);
    flow::gpu::GpuFlow gpu(*context, params);
    flow::FlowField out;  // reused, as a video loop would
    gpu.compute(a, b, out);  // warm-up
    const flow::StageTimes g = deviceStages(gpu, c.repeat, [&] { gpu.compute(a, b, out); });
    const double gpuWall = medianMs(c.repeat, [&] { gpu.compute(a, b, out); });
    auto row = [&](const char* backend, const flow::StageTimes& t, double wall) {
      std::printf("%-10s %-8s %10.2f %10.2f %10.2f %10.2f %10.2f %10.2f %9.2f %9.2f\n", name.c_str(), backend,
                  t.bandpass, t.warp, t.correlation, t.propagation, t.transfer, wall, wall / disMs,
                  wall / farnebackMs);
    };
    row("gpu", g, gpuWall);
    if (!c.noCpu) {
      const int cpuRepeat = std::min(c.repeat, 3);  // the reference is slow: at most 3 runs
      std::vector<double> walls;
      const flow::StageTimes cpuTimes = medianStages(cpuRepeat, [&] {
        flow::StageTimes t;
        walls.push_back(elapsedMs([&] { flow::cpu::computeFlow(a, b, params, nullptr, &t); }));
        return t;
      });
      row("cpu", cpuTimes, median(walls));
    }
  }
  runTrackFlowBench(*context, a, b, c.repeat);
  std::printf("%-10s %-8s %65.2f\n", "OpenCV", "DIS-med", disMs);
  std::printf("%-10s %-8s %65.2f\n", "OpenCV", "Farneb.", farnebackMs);
  std::printf("\n/DIS, /Farneb.: wall time as a multiple of the peer's (below 1 is faster).\n");
  std::printf("GPU stage columns are device timestamps, taken in runs of their own; wall (runs without them) includes\n"
              "submit, wait and host copies.\n");
}

// Fitting the six regions of one frame (the region tracker's per-frame work, one
// hierarchy), single-threaded, on a 440×330 frame with anthropometric regions and a
// head-motion flow with noise, for each fit method.
void runRegionsBench(int repeat) {
  if (repeat < 1 || repeat > 100000) throw InputError("--repeat " + std::to_string(repeat) + ": expected 1..100000");
  const int w = 440, h = 330;
  const motion::FaceRegions regions = motion::anthropometricRegions({140, 60, 160, 200});
  motion::MotionParams head;
  head.a = {0.8, 0.01, -0.004, -0.3, 0.004, 0.01};
  head.p0 = 1e-5;
  ImageF flow(w, h, 2), covariance(w, h, 4);
  cv::RNG rng(5);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const motion::Flow2 f = motion::modelFlow(motion::ModelKind::Planar, head, x - 220.0, y - 165.0);
      flow.at(x, y, 0) = static_cast<float>(f.u + rng.gaussian(0.1));
      flow.at(x, y, 1) = static_cast<float>(f.v + rng.gaussian(0.1));
      covariance.at(x, y, 0) = covariance.at(x, y, 2) = 0.01f;
    }
  size_t pixels = 0;
  for (motion::RegionId id : motion::kRegions) pixels += motion::rasterize(regions[id], w, h).pixels.size();
  std::printf("bench regions: six regions (%zu pixels) of a %dx%d frame, one thread, median of %d runs\n\n", pixels,
              w, h, repeat);
  std::printf("%-14s %-14s %10s\n", "face fit", "feature fit", "ms/frame");
  using motion::FitMethod;
  const std::pair<FitMethod, FitMethod> configs[] = {{FitMethod::Robust, FitMethod::LeastSquares},
                                                     {FitMethod::LeastSquares, FitMethod::LeastSquares},
                                                     {FitMethod::Weighted, FitMethod::Weighted},
                                                     {FitMethod::Robust, FitMethod::Robust}};
  for (const auto& [face, features] : configs) {
    motion::TrackerOptions options;
    options.face.method = face;
    options.features.method = features;
    motion::RegionFits start;
    const double ms = medianMs(repeat, [&] { start = motion::fitHierarchy(flow, &covariance, regions, w, h, start, options); });
    const bool isDefault = face == motion::TrackerOptions{}.face.method && features == motion::TrackerOptions{}.features.method;
    std::printf("%-14s %-14s %10.3f%s\n", std::string(motion::fitMethodName(face)).c_str(),
                std::string(motion::fitMethodName(features)).c_str(), ms, isDefault ? "   (default)" : "");
  }
}

}  // namespace

void registerBench(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "benchmarks that print numbers");
  bench->require_subcommand(1);
  auto c = std::make_shared<BenchCommand>();
  auto* flowBench = bench->add_subcommand("flow", "ms per flow stage, both backends and presets, vs OpenCV");
  flowBench->add_option("--size", c->size, "generated input size WxH")->capture_default_str();
  flowBench->add_option("--repeat", c->repeat, "runs per measurement (median)")->capture_default_str();
  auto* first = flowBench->add_option("A", c->first, "first frame instead of the generated input");
  auto* second = flowBench->add_option("B", c->second, "second frame");
  first->needs(second);
  flowBench->add_flag("--no-cpu", c->noCpu, "skip the (slow) CPU reference");
  flowBench->callback([c] { runFlowBench(*c); });
  auto regionsRepeat = std::make_shared<int>(50);
  auto* regionsBench = bench->add_subcommand("regions", "ms to fit the six regions of a 440x330 frame, per fit method");
  regionsBench->add_option("--repeat", *regionsRepeat, "runs per measurement (median)")->capture_default_str();
  regionsBench->callback([regionsRepeat] { runRegionsBench(*regionsRepeat); });
  addFaceBench(*bench);
  addTrackBench(*bench);
}

}  // namespace facsimile::app
