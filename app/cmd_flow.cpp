// facsimile flow A B -o out.flo: Singh's flow between two images, as Middlebury .flo
// (and a colour-coded picture with --png).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>

#include "app/commands.h"
#include "app/flow_options.h"
#include "core/error.h"
#include "flow/flow_color.h"
#include "flow/flow_io.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

namespace facsimile::app {

namespace {

struct FlowCommand {
  std::string first, second, output, png;
  FlowOptions flow;
  Backend backend = Backend::Gpu;
};

// The same file named twice (also as "./x", or through a symlinked folder).
bool sameFile(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  // Absolute first: weakly_canonical leaves a relative name relative if nothing in it exists yet.
  auto resolved = [](const std::string& path) {
    std::error_code ec;
    fs::path full = fs::absolute(path, ec);
    if (ec) return fs::path(path).lexically_normal();
    fs::path canonical = fs::weakly_canonical(full, ec);
    return ec ? full.lexically_normal() : canonical;
  };
  return resolved(a) == resolved(b);
}

void run(const FlowCommand& c) {
  const flow::FlowParams params = c.flow.params();
  // Every output checked before the flow is computed, and none of them an input: a
  // flow written over its own first frame (`flow A A -o A`) lost the frame.
  const auto checkOutput = [&](const std::string& path, const char* option) {
    io::checkWritable(path);
    for (const std::string& input : {c.first, c.second})
      if (sameFile(path, input))
        throw InputError("'" + path + "' (" + option + ") is the input '" + input + "': it would be overwritten");
  };
  checkOutput(c.output, "--output");
  if (!c.png.empty()) {
    checkOutput(c.png, "--png");
    io::checkImageWritable(c.png);
    if (sameFile(c.output, c.png))
      throw InputError("'" + c.png + "' (--png) and '" + c.output + "' (--output) are the same file");
  }
  const ImageF a = io::loadGray(c.first);
  const ImageF b = io::loadGray(c.second);
  try {
    flow::checkFramePair(a, b, params);
  } catch (const InputError& e) {
    throw InputError("'" + c.first + "' and '" + c.second + "': " + e.what());
  }
  flow::FlowField result;
  flow::FlowRunner(c.backend, params, nullptr, deviceOption()).compute(a, b, result);
  if (c.png.empty()) {
    flow::writeFlo(c.output, result.flow);
    return;
  }
  // Both outputs or neither: each write leaves the old file or the complete new one,
  // and the picture, written first, is removed again if the .flo then fails (an older
  // picture it replaced is gone by then; the .flo, the result that matters, is kept).
  io::saveImage(c.png, flow::flowToColor(result.flow));
  try {
    flow::writeFlo(c.output, result.flow);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(c.png, ignored);
    throw;
  }
}

}  // namespace

void registerFlow(CLI::App& app) {
  auto options = std::make_shared<FlowCommand>();
  auto* command = app.add_subcommand("flow", "optical flow from image A to image B (Singh 1991, paper §4.2)");
  command->add_option("A", options->first, "first frame (any image OpenCV reads)")->required();
  command->add_option("B", options->second, "second frame, same size")->required();
  command->add_option("-o,--output", options->output, "output .flo (Middlebury)")->required();
  command->add_option("--png", options->png, "also write the colour-coded flow here");
  addFlowOptions(*command, options->flow);
  addBackendOption(*command, options->backend);
  command->callback([options] { run(*options); });
}

}  // namespace facsimile::app
