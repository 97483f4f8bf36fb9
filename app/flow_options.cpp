#include "app/flow_options.h"

#include <cctype>
#include <charconv>

#include "core/error.h"

namespace facsimile::app {

flow::FlowParams FlowOptions::params() const {
  flow::FlowParams p = flow::preset(preset);
  if (!overrides.empty()) flow::applyOverrides(p, overrides);
  return p;
}

void addFlowOptions(CLI::App& command, FlowOptions& options) {
  command.add_option("--preset", options.preset, "parameter preset: paper or facsimile")
      ->capture_default_str();
  command.add_option("--set", options.overrides,
                     std::string("override parameters: name=value,... (") + flow::kParameterNames + ")");
}

void addBackendOption(CLI::App& command, Backend& backend) {
  // The name (any case) to the enum's number, refusing any other word; the help shows
  // the two names, not a validator's text (CLI11's own would print the enum's type and
  // both maps, and its refusal the numbers too).
  const CLI::Validator names(
      [](std::string& value) -> std::string {
        std::string lower = value;
        for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        if (lower != "gpu" && lower != "cpu") return "'" + value + "' is no backend: gpu or cpu";
        value = std::to_string(static_cast<int>(lower == "gpu" ? Backend::Gpu : Backend::Cpu));
        return "";
      },
      "", "backend");
  command.add_option("--backend", backend, "gpu (Vulkan compute) or cpu (the reference)")
      ->transform(names)
      ->type_name("gpu|cpu")
      ->default_str("gpu");
}

std::string& deviceOption() {
  static std::string device;
  return device;
}

std::unique_ptr<gpu::Context> makeContext() {
  gpu::ContextOptions options;
  options.device = deviceOption();
  return std::make_unique<gpu::Context>(options);
}

void parseSize(const std::string& text, const std::string& what, int& width, int& height) {
  const auto x = text.find('x');
  auto parse = [&](std::string_view part, int& value) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    return ec == std::errc() && end == part.data() + part.size() && value > 0;
  };
  if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), width) ||
      !parse(std::string_view(text).substr(x + 1), height))
    throw InputError(what + " '" + text + "': expected WIDTHxHEIGHT with positive integers, e.g. 440x330");
  if (width > 16384 || height > 16384) throw InputError(what + " '" + text + "': at most 16384 on each side");
}

}  // namespace facsimile::app
