// The iBUG .pts landmark file `fit --points` reads (fit/pts_file.h).
#include "fit/pts_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace facsimile;
  fuzz::refusalsAllowed([&] { (void)fit::parsePts(fuzz::asString(data, size), "fuzz"); });
  return 0;
}
