#include "gpu/check.h"

#include <string>

namespace facsimile::gpu {

namespace {
std::string describe(const char* call, VkResult result, const char* file, int line) {
  std::string where = file;
  // Keep the path short and stable: from "engine/" on.
  if (const auto pos = where.rfind("engine/"); pos != std::string::npos) where = where.substr(pos);
  return std::string("Vulkan call failed: ") + call + " returned " + resultName(result) + " (" + where +
         ":" + std::to_string(line) + ")";
}
}  // namespace

VulkanError::VulkanError(const char* call, VkResult result, const char* file, int line)
    : Error(describe(call, result, file, line)), result_(result) {}

const char* resultName(VkResult result) {
  switch (result) {
#define FACSIMILE_RESULT_CASE(r) \
  case r:                        \
    return #r;
    FACSIMILE_RESULT_CASE(VK_SUCCESS)
    FACSIMILE_RESULT_CASE(VK_NOT_READY)
    FACSIMILE_RESULT_CASE(VK_TIMEOUT)
    FACSIMILE_RESULT_CASE(VK_EVENT_SET)
    FACSIMILE_RESULT_CASE(VK_EVENT_RESET)
    FACSIMILE_RESULT_CASE(VK_INCOMPLETE)
    FACSIMILE_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    FACSIMILE_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    FACSIMILE_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    FACSIMILE_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    FACSIMILE_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    FACSIMILE_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    FACSIMILE_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    FACSIMILE_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    FACSIMILE_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    FACSIMILE_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    FACSIMILE_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    FACSIMILE_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    FACSIMILE_RESULT_CASE(VK_ERROR_UNKNOWN)
    FACSIMILE_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    FACSIMILE_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    FACSIMILE_RESULT_CASE(VK_ERROR_FRAGMENTATION)
    FACSIMILE_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    FACSIMILE_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    FACSIMILE_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
    FACSIMILE_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    FACSIMILE_RESULT_CASE(VK_SUBOPTIMAL_KHR)
    FACSIMILE_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    FACSIMILE_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef FACSIMILE_RESULT_CASE
    default:
      return "VkResult(unknown)";
  }
}

}  // namespace facsimile::gpu
