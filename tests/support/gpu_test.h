// GPU tests share one Vulkan context on lavapipe with the validation layer forced on.
// Every GPU test derives from GpuTest, which fails the test if it caused any
// validation error. No device means the whole binary fails (never a silent skip).
#pragma once

#include <gtest/gtest.h>

#include "gpu/context.h"

namespace facsimile::testing {

gpu::Context& gpuContext();

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override { errorsAtStart_ = gpuContext().validation().errors(); }
  void TearDown() override {
    EXPECT_EQ(gpuContext().validation().errors(), errorsAtStart_)
        << "Vulkan validation errors during this test; last: " << gpuContext().validation().lastError();
  }

 private:
  int errorsAtStart_ = 0;
};

}  // namespace facsimile::testing
