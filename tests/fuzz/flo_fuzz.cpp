// The Middlebury .flo reader of `flowcmp` and the tests (flow/flow_io.h).
#include <sstream>

#include "flow/flow_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace facsimile;
  fuzz::refusalsAllowed([&] {
    std::istringstream in(fuzz::asString(data, size));
    (void)flow::readFlo(in, size, "fuzz");
  });
  return 0;
}
