// The .glb reader of `render --face`, `track --face` and `view --face`
// (export/gltf_read.h): tinygltf's parsing and our checks of what it gives.
#include "export/gltf_read.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace facsimile;
  fuzz::refusalsAllowed([&] { (void)gltf::parseGlb(fuzz::asString(data, size), "fuzz"); });
  return 0;
}
