// facsimile flow A B -o out.flo: Singh's flow between two images, as Middlebury .flo
// (and a colour-coded picture with --png).
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "app/flow_options.h"
#include "core/error.h"
#include "flow/cpu.h"
#include "flow/flow_color.h"
#include "flow/flow_io.h"
#include "flow/gpu.h"
#include "io/image_io.h"

namespace facsimile::app {

namespace {

struct FlowCommand {
  std::string first, second, output, png;
  FlowOptions flow;
  Backend backend = Backend::Gpu;
};

void checkWritable(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    throw InputError("'" + path + "': the folder '" + parent.string() + "' does not exist");
}

void run(const FlowCommand& c) {
  const flow::FlowParams params = c.flow.params();
  checkWritable(c.output);
  if (!c.png.empty()) {
    checkWritable(c.png);
    io::checkImageWritable(c.png);
  }
  const ImageF a = io::loadGray(c.first);
  const ImageF b = io::loadGray(c.second);
  try {
    flow::checkFramePair(a, b, params);
  } catch (const InputError& e) {
    throw InputError("'" + c.first + "' and '" + c.second + "': " + e.what());
  }
  flow::FlowField result;
  if (c.backend == Backend::Cpu) {
    result = flow::cpu::computeFlow(a, b, params);
  } else {
    const auto context = makeContext();
    flow::gpu::GpuFlow gpuFlow(*context, params);
    result = gpuFlow.compute(a, b);
  }
  flow::writeFlo(c.output, result.flow);
  if (!c.png.empty()) io::saveImage(c.png, flow::flowToColor(result.flow));
}

}  // namespace

void registerFlow(CLI::App& app) {
  auto command_ = std::make_shared<FlowCommand>();
  auto* command = app.add_subcommand("flow", "optical flow from image A to image B (Singh 1991, paper §4.2)");
  command->add_option("A", command_->first, "first frame (any image OpenCV reads)")->required();
  command->add_option("B", command_->second, "second frame, same size")->required();
  command->add_option("-o,--output", command_->output, "output .flo (Middlebury)")->required();
  command->add_option("--png", command_->png, "also write the colour-coded flow here");
  addFlowOptions(*command, command_->flow);
  addBackendOption(*command, command_->backend);
  command->callback([command_] { run(*command_); });
}

}  // namespace facsimile::app
