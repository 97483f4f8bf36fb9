// regions.json as `track --regions` reads it (motion/regions_json.h), for a 640x480
// video: any text is regions or one InputError.
#include "fuzz_input.h"
#include "motion/regions_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace facsimile;
  fuzz::refusalsAllowed([&] { (void)motion::parseRegions(fuzz::asString(data, size), "fuzz", 640, 480); });
  return 0;
}
