// facsimile info: every Vulkan device, the one chosen, its subgroup size and driver.
#include <cstdio>

#include "app/commands.h"
#include "app/flow_options.h"

namespace facsimile::app {

void registerInfo(CLI::App& app) {
  auto* command = app.add_subcommand("info", "list Vulkan devices and the one facsimile would use");
  command->callback([] {
    const auto context = makeContext();
    std::printf("%s", gpu::describeDevices(*context).c_str());
  });
}

}  // namespace facsimile::app
