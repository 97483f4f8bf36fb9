// Options shared by the flow commands (--preset, --set, --backend, --device) and the
// helpers that turn them into engine objects, so every command parses them alike.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "flow/gpu.h"
#include "flow/params.h"
#include "gpu/context.h"

namespace facsimile::app {

struct FlowOptions {
  std::string preset = "facsimile";
  std::string overrides;  // --set name=value,...
  [[nodiscard]] flow::FlowParams params() const;
};

void addFlowOptions(CLI::App& command, FlowOptions& options);

enum class Backend { Gpu, Cpu };
void addBackendOption(CLI::App& command, Backend& backend);

// --device lives on the top-level app; every GPU command reads it from here.
std::string& deviceOption();
std::unique_ptr<gpu::Context> makeContext();

// Flow by the chosen backend: the GPU's context and buffers are made once and
// reused for every pair (a video's frames), the CPU reference computes each anew.
class FlowRunner {
 public:
  FlowRunner(Backend backend, const flow::FlowParams& params);
  void compute(const ImageF& a, const ImageF& b, flow::FlowField& out);

 private:
  flow::FlowParams params_;
  std::unique_ptr<gpu::Context> context_;
  std::optional<flow::gpu::GpuFlow> gpu_;
};

// "WxH" → width, height; throws InputError naming `what`.
void parseSize(const std::string& text, const std::string& what, int& width, int& height);

}  // namespace facsimile::app
