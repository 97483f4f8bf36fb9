// facsimile flowcmp [A B] [--gt truth.flo] [--preset P] [--json]: the GPU-vs-CPU
// comparison tool. Runs both backends stage by stage, plus OpenCV's DIS (medium) and
// Farnebäck on the same pair in the same run; with no images it uses the built-in
// pair (a generated texture under a known affine motion, whose truth it knows).
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/commands.h"
#include "app/flow_options.h"
#include "app/timing.h"
#include "core/error.h"
#include "flow/cpu.h"
#include "flow/flow_io.h"
#include "flow/gpu.h"
#include "flow/metrics.h"
#include "flow/peers.h"
#include "flow/synthetic.h"
#include "io/image_io.h"

namespace facsimile::app {

namespace {

struct CompareCommand {
  std::string first, second, truthPath;
  FlowOptions flow;
  bool json = false;
};

struct Inputs {
  ImageF a, b;
  std::optional<ImageF> truth;
  std::string description;
};

Inputs loadInputs(const CompareCommand& c) {
  Inputs in;
  if (c.first.empty()) {
    // Built-in: 440×330 (the paper's frame size), a mild affine motion about the centre.
    const auto motion = flow::Motion::affine(1.01, 0.02, -0.02, 1.0, 1.5, -0.7, 220, 165);
    auto pair = flow::warpPair(flow::makeTexture(440, 330, 7), motion);
    in = {pair.frame1, pair.frame2, pair.truth, "built-in texture, affine motion " + motion.describe()};
  } else {
    in.a = io::loadGray(c.first);
    in.b = io::loadGray(c.second);
    in.description = c.first + " -> " + c.second;
  }
  if (!c.truthPath.empty()) {
    in.truth = flow::readFlo(c.truthPath);
    if (in.truth->width != in.a.width || in.truth->height != in.a.height)
      throw InputError("'" + c.truthPath + "': ground truth is " + std::to_string(in.truth->width) + "x" +
                       std::to_string(in.truth->height) + ", the images are " + std::to_string(in.a.width) + "x" +
                       std::to_string(in.a.height));
  }
  return in;
}

nlohmann::json toJson(const flow::Difference& d) { return {{"max_abs_diff", d.maxAbs}, {"mean_abs_diff", d.meanAbs}}; }

void run(const CompareCommand& c) {
  const flow::FlowParams params = c.flow.params();
  const Inputs in = loadInputs(c);
  try {
    flow::checkFramePair(in.a, in.b, params);
  } catch (const InputError& e) {
    throw InputError(in.description + ": " + e.what());
  }
  if (std::max(in.a.width, in.a.height) < flow::peers::kMinimumSide)
    throw InputError(in.description + ": frames of " + std::to_string(in.a.width) + "x" +
                     std::to_string(in.a.height) + " are too small for OpenCV's DIS, which flowcmp also runs (" +
                     std::to_string(flow::peers::kMinimumSide) + " px on one side at least)");

  flow::FlowTrace cpuTrace, gpuTrace;
  flow::FlowField cpuFlow, gpuFlow;
  const double cpuMs = elapsedMs([&] { cpuFlow = flow::cpu::computeFlow(in.a, in.b, params, &cpuTrace); });

  const auto context = makeContext();
  flow::gpu::GpuFlow gpu(*context, params);
  gpu.compute(in.a, in.b);  // warm-up: buffer allocation, first-use driver work
  const double gpuMs = elapsedMs([&] { gpuFlow = gpu.compute(in.a, in.b, &gpuTrace); });

  ImageF dis, farneback;
  flow::peers::disMedium(in.a, in.b);  // warm-up, as for the GPU
  const double disMs = elapsedMs([&] { dis = flow::peers::disMedium(in.a, in.b); });
  const double farnebackMs = elapsedMs([&] { farneback = flow::peers::farneback(in.a, in.b); });

  // A stage with two outputs (a mean and its covariance) is compared on both together:
  // the largest difference of either, the mean over all their values.
  auto pooled = [](const ImageF& a1, const ImageF& b1, const ImageF& a2, const ImageF& b2) {
    const auto d1 = flow::compareImages(a1, b1), d2 = flow::compareImages(a2, b2);
    const double n1 = static_cast<double>(a1.data.size()), n2 = static_cast<double>(a2.data.size());
    return flow::Difference{std::max(d1.maxAbs, d2.maxAbs), (d1.meanAbs * n1 + d2.meanAbs * n2) / (n1 + n2)};
  };
  const auto bandpass = pooled(cpuTrace.bandpass1, gpuTrace.bandpass1, cpuTrace.bandpass2, gpuTrace.bandpass2);
  const auto correlation = pooled(cpuTrace.correlation.ucc, gpuTrace.correlation.ucc, cpuTrace.correlation.scc,
                                  gpuTrace.correlation.scc);
  const auto propagation = pooled(cpuFlow.flow, gpuFlow.flow, cpuFlow.covariance, gpuFlow.covariance);
  const auto final = flow::compareImages(cpuFlow.flow, gpuFlow.flow);

  nlohmann::json out;
  out["width"] = in.a.width;
  out["height"] = in.a.height;
  out["preset"] = c.flow.preset;
  out["stages"] = {{"bandpass", toJson(bandpass)},
                   {"correlation", toJson(correlation)},
                   {"propagation", toJson(propagation)}};
  out["flow"] = toJson(final);
  out["time_ms"] = {{"cpu", cpuMs}, {"gpu", gpuMs}, {"opencv_dis_medium", disMs}, {"opencv_farneback", farnebackMs}};
  if (in.truth) {
    constexpr int kBorder = 8;
    out["epe"] = {{"cpu", flow::meanEndpointError(cpuFlow.flow, *in.truth, kBorder)},
                  {"gpu", flow::meanEndpointError(gpuFlow.flow, *in.truth, kBorder)},
                  {"opencv_dis_medium", flow::meanEndpointError(dis, *in.truth, kBorder)},
                  {"opencv_farneback", flow::meanEndpointError(farneback, *in.truth, kBorder)}};
  }
  if (c.json) {
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }

  std::printf("flowcmp: %s\n", in.description.c_str());
  std::printf("size %dx%d, preset %s (%s)\n", in.a.width, in.a.height, c.flow.preset.c_str(),
              flow::describe(params).c_str());
  std::printf("device: %s\n\n", context->info().name.c_str());
  std::printf("GPU vs CPU          max |diff|   mean |diff|   (band-pass: both frames; correlation: Ucc, Scc;\n"
              "                                              propagation: U and its covariance, full resolution)\n");
  auto row = [](const char* name, const flow::Difference& d) {
    std::printf("  %-16s %11.3e  %11.3e\n", name, d.maxAbs, d.meanAbs);
  };
  row("band-pass", bandpass);
  row("correlation", correlation);
  row("propagation", propagation);
  row("final flow (px)", final);
  std::printf("\n%-22s %10s", "method", "time ms");
  if (in.truth) std::printf(" %10s", "EPE px");
  std::printf("\n");
  const char* keys[] = {"cpu", "gpu", "opencv_dis_medium", "opencv_farneback"};
  const char* names[] = {"facsimile CPU", "facsimile GPU", "OpenCV DIS medium", "OpenCV Farneback"};
  for (int i = 0; i < 4; ++i) {
    std::printf("  %-20s %10.2f", names[i], out["time_ms"][keys[i]].get<double>());
    if (in.truth) std::printf(" %10.3f", out["epe"][keys[i]].get<double>());
    std::printf("\n");
  }
  if (in.truth) std::printf("(EPE: mean end-point error over the frame less an 8-px border)\n");
}

}  // namespace

void registerFlowCompare(CLI::App& app) {
  auto c = std::make_shared<CompareCommand>();
  auto* command = app.add_subcommand("flowcmp", "compare the GPU and CPU flow stage by stage, and against OpenCV");
  auto* first = command->add_option("A", c->first, "first frame (omit both for the built-in pair)");
  auto* second = command->add_option("B", c->second, "second frame");
  first->needs(second);
  command->add_option("--gt", c->truthPath, "ground-truth flow (.flo) for end-point errors");
  command->add_flag("--json", c->json, "print one JSON object instead of the table");
  addFlowOptions(*command, c->flow);
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
