// The Vulkan context: lavapipe by default, a device chosen by index or by part of its
// name, a clear InputError (listing the devices) for a device that does not exist, the
// `facsimile info` description, and a validation counter that really counts.
#include "gpu/context.h"

#include <vulkan/vulkan.h>

#include <memory>
#include <string>

#include "core/error.h"
#include "support/gpu_test.h"

namespace facsimile::gpu {
namespace {

using testing::gpuContext;

class ContextTest : public testing::GpuTest {
 protected:
  static uint32_t lavapipeIndex() {
    for (const DeviceInfo& d : gpuContext().devices())
      if (d.isLavapipe()) return d.index;
    ADD_FAILURE() << "no lavapipe among the Vulkan devices: apt-get install mesa-vulkan-drivers";
    return 0;
  }

  // Extra contexts report to their own counter, not the shared one the fixture checks:
  // run `use` on one and expect no validation error, teardown included (the counter
  // outlives the context).
  template <typename Use>
  static void withContext(const ContextOptions& options, Use&& use) {
    std::shared_ptr<const ValidationCounter> counter;
    {
      const Context context(options);
      ASSERT_TRUE(context.validationEnabled());
      counter = context.sharedValidation();
      use(context);
    }
    EXPECT_EQ(counter->errors(), 0) << counter->lastError();
  }

  // Expects `options` to be refused with an InputError that names the request and
  // lists every available device.
  static void expectRefused(const ContextOptions& options) {
    try {
      Context context(options);
      ADD_FAILURE() << "device '" << options.device << "' was accepted as " << context.info().name;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(options.device), std::string::npos) << message;
      for (const DeviceInfo& d : gpuContext().devices()) {
        EXPECT_NE(message.find(std::to_string(d.index) + ": " + d.name), std::string::npos)
            << "the message should list device " << d.index << " (" << d.name << "): " << message;
      }
    }
  }
};

TEST_F(ContextTest, DefaultDeviceIsLavapipe) {
  const DeviceInfo& info = gpuContext().info();
  EXPECT_TRUE(info.isLavapipe()) << "default device: " << info.name;
  EXPECT_TRUE(info.suitable) << info.unsuitableReason;
  EXPECT_EQ(info.index, lavapipeIndex());
  EXPECT_NE(gpuContext().device(), VK_NULL_HANDLE);
  EXPECT_NE(gpuContext().queue(), VK_NULL_HANDLE);
  EXPECT_NE(gpuContext().cmdPushDescriptorSet, nullptr) << "compute kernels need VK_KHR_push_descriptor";
}

TEST_F(ContextTest, ChoosesADeviceByIndex) {
  withContext({.device = "0", .validation = true}, [](const Context& context) {
    EXPECT_EQ(context.info().index, 0u);
    EXPECT_EQ(context.info().name, gpuContext().devices().at(0).name);
  });
  withContext({.device = std::to_string(lavapipeIndex()), .validation = true},
              [](const Context& context) { EXPECT_TRUE(context.info().isLavapipe()) << context.info().name; });
}

TEST_F(ContextTest, ChoosesADeviceByCaseInsensitivePartOfItsName) {
  for (const char* name : {"llvmpipe", "LLVMPIPE", "LlvmPipe"}) {
    SCOPED_TRACE(name);
    withContext({.device = name, .validation = true}, [](const Context& context) {
      EXPECT_TRUE(context.info().isLavapipe()) << context.info().name;
      EXPECT_EQ(context.info().index, lavapipeIndex());
    });
  }
}

TEST_F(ContextTest, RefusesAnUnknownDeviceName) {
  expectRefused({.device = "no-such-gpu", .validation = true});
}

TEST_F(ContextTest, RefusesAnIndexOutOfRange) {
  expectRefused({.device = "99", .validation = true});
}

TEST_F(ContextTest, DescribeDevicesMarksTheChosenOneWithItsSubgroupSize) {
  const Context& context = gpuContext();
  const std::string text = describeDevices(context);
  const DeviceInfo& info = context.info();
  EXPECT_GT(info.subgroupSize, 0u);
  EXPECT_NE(text.find("* " + std::to_string(info.index) + ": " + info.name), std::string::npos) << text;
  EXPECT_NE(text.find("subgroup size " + std::to_string(info.subgroupSize)), std::string::npos) << text;
  EXPECT_NE(text.find("validation on"), std::string::npos) << text;
  // Exactly one device is marked as chosen.
  size_t marks = 0;
  for (size_t at = text.find("* "); at != std::string::npos; at = text.find("* ", at + 1))
    if (at == 0 || text[at - 1] == '\n') ++marks;
  EXPECT_EQ(marks, 1u) << text;
}

TEST_F(ContextTest, ValidationIsOnAndCleanInTests) {
  EXPECT_TRUE(gpuContext().validationEnabled()) << "GPU tests must run with the Khronos validation layer";
  EXPECT_EQ(gpuContext().validation().errors(), 0) << gpuContext().validation().lastError();
  withContext({.validation = true}, [](const Context& fresh) {
    EXPECT_EQ(fresh.validation().errors(), 0) << fresh.validation().lastError();
  });
}

// The counter is what makes a validation error fail a test, so it must count: inject
// an error-severity message through VK_EXT_debug_utils on a separate context (its own
// messenger and counter, so the shared one stays clean) and see it arrive.
TEST_F(ContextTest, ValidationCounterCountsReportedErrors) {
  std::shared_ptr<const ValidationCounter> counter;
  {
    const Context context({.validation = true});
    counter = context.sharedValidation();
    auto submit = reinterpret_cast<PFN_vkSubmitDebugUtilsMessageEXT>(
        vkGetInstanceProcAddr(context.instance(), "vkSubmitDebugUtilsMessageEXT"));
    ASSERT_NE(submit, nullptr);
    VkDebugUtilsMessengerCallbackDataEXT data{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CALLBACK_DATA_EXT};
    data.pMessageIdName = "facsimile-context-test";
    data.pMessage = "injected by context_test";
    submit(context.instance(), VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
           VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT, &data);
    EXPECT_EQ(context.validation().errors(), 1);
    EXPECT_NE(context.validation().lastError().find("injected by context_test"), std::string::npos)
        << context.validation().lastError();
  }
  EXPECT_EQ(counter->errors(), 1) << "only the injected message, nothing at teardown";
  EXPECT_EQ(gpuContext().validation().errors(), 0);
}

}  // namespace
}  // namespace facsimile::gpu
