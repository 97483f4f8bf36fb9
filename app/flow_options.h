// Options shared by the flow commands (--preset, --set, --backend, --device) and the
// helpers that turn them into engine objects, so every command parses them alike.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "flow/flow_runner.h"
#include "flow/params.h"
#include "gpu/context.h"

namespace facsimile::app {

struct FlowOptions {
  std::string preset = "facsimile";
  std::string overrides;  // --set name=value,...
  [[nodiscard]] flow::FlowParams params() const;
};

void addFlowOptions(CLI::App& command, FlowOptions& options);

// --backend: the flow's backend (flow/flow_runner.h).
using Backend = flow::Backend;
void addBackendOption(CLI::App& command, Backend& backend);

// --device lives on the top-level app; every GPU command reads it from here, and
// hands it to the engine (gpu::ContextOptions::device, track::TrackSettings::device).
std::string& deviceOption();
std::unique_ptr<gpu::Context> makeContext();

// "WxH" → width, height; throws InputError naming `what`.
void parseSize(const std::string& text, const std::string& what, int& width, int& height);

}  // namespace facsimile::app
