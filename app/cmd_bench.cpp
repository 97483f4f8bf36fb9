// facsimile bench flow [--size WxH] [--repeat N] [A B]: ms per stage per backend for
// both presets, beside OpenCV's DIS (medium) and Farnebäck timed in the same run,
// with the ratios. Speed targets live here, never in unit tests.
#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "app/commands.h"
#include "app/flow_options.h"
#include "app/timing.h"
#include "core/error.h"
#include "flow/cpu.h"
#include "flow/gpu.h"
#include "flow/peers.h"
#include "flow/synthetic.h"
#include "io/image_io.h"

namespace facsimile::app {

namespace {

struct BenchCommand {
  std::string size = "440x330";
  std::string first, second;
  int repeat = 5;
  bool cpu = true;
};

template <typename F>
double medianMs(int repeat, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < repeat; ++i) ms.push_back(elapsedMs(f));
  return median(std::move(ms));
}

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
  t.correlation = medianOf(&flow::StageTimes::correlation);
  t.propagation = medianOf(&flow::StageTimes::propagation);
  t.transfer = medianOf(&flow::StageTimes::transfer);
  return t;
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

  std::printf("%-10s %-8s %10s %10s %10s %10s %10s %9s %9s\n", "preset", "backend", "bandpass", "correlate",
              "propagate", "transfer", "wall ms", "/DIS", "/Farneb.");
  for (const std::string name : {"paper", "facsimile"}) {
    const flow::FlowParams params = flow::preset(name);
    flow::gpu::GpuFlow gpu(*context, params);
    flow::FlowField out;  // reused, as a video loop would
    gpu.compute(a, b, out);  // warm-up
    const flow::StageTimes g = medianStages(c.repeat, [&] {
      gpu.compute(a, b, out);
      return gpu.lastTimes();
    });
    const double gpuWall = medianMs(c.repeat, [&] { gpu.compute(a, b, out); });
    auto row = [&](const char* backend, const flow::StageTimes& t, double wall) {
      std::printf("%-10s %-8s %10.2f %10.2f %10.2f %10.2f %10.2f %9.2f %9.2f\n", name.c_str(), backend, t.bandpass,
                  t.correlation, t.propagation, t.transfer, wall, wall / disMs, wall / farnebackMs);
    };
    row("gpu", g, gpuWall);
    if (c.cpu) {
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
  std::printf("%-10s %-8s %54.2f\n", "OpenCV", "DIS-med", disMs);
  std::printf("%-10s %-8s %54.2f\n", "OpenCV", "Farneb.", farnebackMs);
  std::printf("\n/DIS, /Farneb.: wall time as a multiple of the peer's (below 1 is faster).\n");
  std::printf("GPU stage columns are device timestamps; wall includes submit, wait and host copies.\n");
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
  flowBench->add_flag("!--no-cpu", c->cpu, "skip the (slow) CPU reference");
  flowBench->callback([c] { runFlowBench(*c); });
}

}  // namespace facsimile::app
