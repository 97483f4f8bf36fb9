// Context — the Vulkan instance, the chosen physical device, its logical device and
// one queue that does graphics, compute and transfer.
//
// Device choice: Mesa's lavapipe (llvmpipe, Vulkan on the CPU) unless the caller
// names another device by index or by a case-insensitive part of its name, so the
// same binary runs everywhere by default and on a real GPU when asked.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <typeindex>
#include <string>
#include <vector>

#include "gpu/handles.h"
#include "gpu/validation.h"

namespace facsimile::gpu {

struct DeviceInfo {
  uint32_t index = 0;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t apiVersion = 0;
  uint32_t driverVersion = 0;
  VkDriverId driverId = {};
  std::string driverName;
  std::string driverInfo;
  uint32_t subgroupSize = 0;
  bool suitable = false;
  std::string unsuitableReason;  // empty when suitable

  [[nodiscard]] bool isLavapipe() const;
  [[nodiscard]] std::string typeName() const;
  [[nodiscard]] std::string apiVersionString() const;
  [[nodiscard]] std::string driverVersionString() const;  // decoded per vendor convention
};

// Whether queue `family` of `device` can present to the display a window will open on
// (GLFW's glfwGetPhysicalDevicePresentationSupport); the context stays free of GLFW.
using PresentSupport = std::function<bool(VkInstance instance, VkPhysicalDevice device, uint32_t family)>;

struct ContextOptions {
  std::string device;  // "" = lavapipe if present, else the first suitable device
  bool validation = validationRequestedByEnvironment();
  // Presentation to a window (render/window.h): the instance gets the window system's
  // extensions, the device VK_KHR_swapchain, and the queue must be able to present
  // (per `canPresent`, when given). Off by default: headless work needs none of it.
  bool presentation = false;
  std::vector<std::string> instanceExtensions;
  PresentSupport canPresent;
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  [[nodiscard]] VkInstance instance() const { return instance_.handle; }
  [[nodiscard]] VkPhysicalDevice physicalDevice() const { return physical_; }
  [[nodiscard]] VkDevice device() const { return device_.handle; }
  [[nodiscard]] VkQueue queue() const { return queue_; }
  [[nodiscard]] uint32_t queueFamily() const { return queueFamily_; }
  [[nodiscard]] VkCommandPool commandPool() const { return commandPool_.get(); }
  [[nodiscard]] const DeviceInfo& info() const { return devices_[chosen_]; }
  [[nodiscard]] const std::vector<DeviceInfo>& devices() const { return devices_; }
  [[nodiscard]] const VkPhysicalDeviceLimits& limits() const { return limits_; }
  [[nodiscard]] bool validationEnabled() const { return validation_; }
  // VK_KHR_swapchain is enabled and the queue can present (ContextOptions::presentation).
  [[nodiscard]] bool presentationEnabled() const { return presentation_.enabled; }
  [[nodiscard]] const ValidationCounter& validation() const { return *counter_; }
  // Outlives the context: counts what the layer reports while the device is torn down.
  [[nodiscard]] std::shared_ptr<const ValidationCounter> sharedValidation() const { return counter_; }
  // Nanoseconds per timestamp tick, 0 if the queue cannot write timestamps.
  [[nodiscard]] double timestampPeriodNs() const { return timestampPeriodNs_; }

  // Memory type index with all `required` properties among `typeBits`; throws if none.
  [[nodiscard]] uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required) const;
  [[nodiscard]] bool hasMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required) const;

  // Gives a handle a debug name (visible in validation messages); no-op without the layer.
  void setName(uint64_t handle, VkObjectType type, const char* name) const;

  // VK_KHR_push_descriptor: compute kernels bind their buffers without descriptor pools.
  PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet = nullptr;

  // One T per device, made on first use as T(const Context&) and destroyed before the
  // device: compiled pipelines that every user of the device shares (lavapipe compiles
  // a specialised shader in hundreds of milliseconds; it should happen once).
  template <typename T>
  T& perDevice() const {
    auto& slot = perDevice_[std::type_index(typeid(T))];
    if (!slot) slot = std::make_shared<T>(*this);
    return *static_cast<T*>(slot.get());
  }

 private:
  struct InstanceOwner {
    VkInstance handle = VK_NULL_HANDLE;
    ~InstanceOwner();
  };
  struct MessengerOwner {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT handle = VK_NULL_HANDLE;
    ~MessengerOwner();
  };
  struct DeviceOwner {
    VkDevice handle = VK_NULL_HANDLE;
    ~DeviceOwner();
  };

  void createInstance();
  void enumerateDevices();
  uint32_t chooseDevice(const std::string& request) const;
  void createDevice();
  // The presentation check for one device's queue families; empty when none is asked.
  [[nodiscard]] std::function<bool(uint32_t)> presentQueue(uint32_t deviceIndex) const;

  // Declared in destruction order, last destroyed first: the counter outlives the
  // messenger that writes to it, the instance outlives everything made from it.
  std::shared_ptr<ValidationCounter> counter_ = std::make_shared<ValidationCounter>();
  bool validation_ = false;
  struct Presentation {
    bool enabled = false;
    std::vector<std::string> instanceExtensions;
    PresentSupport canPresent;
  } presentation_;
  InstanceOwner instance_;
  MessengerOwner messenger_;
  std::vector<DeviceInfo> devices_;
  std::vector<VkPhysicalDevice> physicalDevices_;
  uint32_t chosen_ = 0;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceLimits limits_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  double timestampPeriodNs_ = 0.0;
  uint32_t queueFamily_ = 0;
  DeviceOwner device_;
  VkQueue queue_ = VK_NULL_HANDLE;
  CommandPool commandPool_;
  mutable std::map<std::type_index, std::shared_ptr<void>> perDevice_;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;
};

// The lines `facsimile info` prints: every device, the chosen one marked.
std::string describeDevices(const Context& context);

}  // namespace facsimile::gpu
