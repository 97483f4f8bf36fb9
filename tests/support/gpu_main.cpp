// main() for GPU test binaries: one lavapipe context, validation on, and a non-zero
// exit if Vulkan is missing or any validation error occurred anywhere in the run.
#include <cstdio>
#include <memory>

#include "support/gpu_test.h"

namespace facsimile::testing {
namespace {
std::unique_ptr<gpu::Context> context;
}
gpu::Context& gpuContext() { return *context; }
}  // namespace facsimile::testing

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  try {
    facsimile::gpu::ContextOptions options;
    options.validation = true;
    facsimile::testing::context = std::make_unique<facsimile::gpu::Context>(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "GPU tests need Vulkan on lavapipe with the validation layer: %s\n"
                 "install: apt-get install mesa-vulkan-drivers vulkan-validationlayers (scripts/setup.sh does)\n",
                 e.what());
    return 1;
  }
  std::printf("GPU tests on: %s\n", facsimile::testing::gpuContext().info().name.c_str());
  const int result = RUN_ALL_TESTS();
  const auto counter = facsimile::testing::gpuContext().sharedValidation();
  facsimile::testing::context.reset();  // teardown messages (leaks) count too
  const int errors = counter->errors();
  if (errors > 0) {
    std::fprintf(stderr, "%d Vulkan validation error(s) in this run\n", errors);
    return 1;
  }
  return result;
}
