// Checking VkResult: every Vulkan call that returns one goes through FACSIMILE_VK_CHECK,
// in every build type, and a failure throws a VulkanError naming the call, the
// result and the source location — never an assert that vanishes in Release.
#pragma once

#include <vulkan/vulkan.h>

#include "core/error.h"

namespace facsimile::gpu {

class VulkanError : public Error {
 public:
  VulkanError(const char* call, VkResult result, const char* file, int line);
  [[nodiscard]] VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// The enumerator's name, e.g. "VK_ERROR_OUT_OF_DEVICE_MEMORY".
const char* resultName(VkResult result);

}  // namespace facsimile::gpu

#define FACSIMILE_VK_CHECK(call)                                                       \
  do {                                                                                 \
    const VkResult facsimileVkResult_ = (call);                                        \
    if (facsimileVkResult_ != VK_SUCCESS)                                              \
      throw ::facsimile::gpu::VulkanError(#call, facsimileVkResult_, __FILE__, __LINE__); \
  } while (0)
