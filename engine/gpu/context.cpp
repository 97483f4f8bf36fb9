#include "gpu/context.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/error.h"
#include "gpu/check.h"

namespace facsimile::gpu {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr const char* kInstallLavapipe =
    "install Mesa's lavapipe (Vulkan on the CPU): apt-get install mesa-vulkan-drivers libvulkan1";

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
  auto* counter = static_cast<ValidationCounter*>(user);
  const std::string message = data && data->pMessage ? data->pMessage : "(no message)";
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    counter->recordError(message);
    std::fprintf(stderr, "vulkan validation error: %s\n", message.c_str());
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    counter->recordWarning(message);
    std::fprintf(stderr, "vulkan validation warning: %s\n", message.c_str());
  }
  return VK_FALSE;  // never abort the call: the counter decides whether a test fails
}

bool hasLayer(const char* name) {
  uint32_t count = 0;
  FACSIMILE_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
  std::vector<VkLayerProperties> layers(count);
  FACSIMILE_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool hasDeviceExtension(VkPhysicalDevice device, const char* name) {
  uint32_t count = 0;
  FACSIMILE_VK_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr));
  std::vector<VkExtensionProperties> extensions(count);
  FACSIMILE_VK_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data()));
  return std::any_of(extensions.begin(), extensions.end(), [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

// A family that does graphics and compute (and so, by the spec, transfer) and, when
// `canPresent` is given, can present too.
bool findUniversalQueue(VkPhysicalDevice device, uint32_t& family,
                        const std::function<bool(uint32_t)>& canPresent = nullptr) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  for (uint32_t i = 0; i < count; ++i) {
    const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & need) == need && (!canPresent || canPresent(i))) {
      family = i;
      return true;
    }
  }
  return false;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

bool DeviceInfo::isLavapipe() const {
  return driverId == VK_DRIVER_ID_MESA_LLVMPIPE || name.find("llvmpipe") != std::string::npos;
}

std::string DeviceInfo::typeName() const {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

std::string DeviceInfo::apiVersionString() const {
  return std::to_string(VK_API_VERSION_MAJOR(apiVersion)) + "." + std::to_string(VK_API_VERSION_MINOR(apiVersion)) +
         "." + std::to_string(VK_API_VERSION_PATCH(apiVersion));
}

std::string DeviceInfo::driverVersionString() const {
  // NVIDIA packs 10.8.8.6 bits; everyone else (Mesa included) uses the Vulkan packing.
  if (driverId == VK_DRIVER_ID_NVIDIA_PROPRIETARY) {
    return std::to_string((driverVersion >> 22) & 0x3ff) + "." + std::to_string((driverVersion >> 14) & 0xff) + "." +
           std::to_string((driverVersion >> 6) & 0xff);
  }
  return std::to_string(VK_API_VERSION_MAJOR(driverVersion)) + "." +
         std::to_string(VK_API_VERSION_MINOR(driverVersion)) + "." +
         std::to_string(VK_API_VERSION_PATCH(driverVersion));
}

Context::InstanceOwner::~InstanceOwner() {
  if (handle) vkDestroyInstance(handle, nullptr);
}

Context::MessengerOwner::~MessengerOwner() {
  if (!handle) return;
  auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
  if (destroy) destroy(instance, handle, nullptr);
}

Context::DeviceOwner::~DeviceOwner() {
  if (handle) vkDestroyDevice(handle, nullptr);
}

Context::Context(const ContextOptions& options)
    : validation_(options.validation),
      presentation_{options.presentation, options.instanceExtensions, options.canPresent} {
  createInstance();
  enumerateDevices();
  chosen_ = chooseDevice(options.device);
  createDevice();
}

Context::~Context() {
  if (device_.handle) vkDeviceWaitIdle(device_.handle);
  perDevice_.clear();
}

void Context::createInstance() {
  if (validation_ && !hasLayer(kValidationLayer))
    throw Error(std::string("FACSIMILE_VALIDATE is set but the Khronos validation layer (") + kValidationLayer +
                ") is not installed: apt-get install vulkan-validationlayers");

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "facsimile";
  app.pEngineName = "facsimile";
  app.apiVersion = VK_API_VERSION_1_2;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation_) {
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  if (presentation_.enabled)
    for (const std::string& name : presentation_.instanceExtensions)
      if (std::none_of(extensions.begin(), extensions.end(), [&](const char* e) { return name == e; }))
        extensions.push_back(name.c_str());

  VkDebugUtilsMessengerCreateInfoEXT messenger{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger.pfnUserCallback = onValidationMessage;
  messenger.pUserData = counter_.get();

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  if (validation_) info.pNext = &messenger;  // also catches messages from vkCreateInstance itself

  const VkResult result = vkCreateInstance(&info, nullptr, &instance_.handle);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER || result == VK_ERROR_INITIALIZATION_FAILED)
    throw Error(std::string("no Vulkan driver could be loaded (") + resultName(result) + "): " + kInstallLavapipe);
  FACSIMILE_VK_CHECK(result);

  if (validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_.handle, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw Error("the validation layer is loaded but vkCreateDebugUtilsMessengerEXT is missing");
    messenger_.instance = instance_.handle;
    FACSIMILE_VK_CHECK(create(instance_.handle, &messenger, nullptr, &messenger_.handle));
    setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetInstanceProcAddr(instance_.handle, "vkSetDebugUtilsObjectNameEXT"));
  }
}

void Context::enumerateDevices() {
  uint32_t count = 0;
  FACSIMILE_VK_CHECK(vkEnumeratePhysicalDevices(instance_.handle, &count, nullptr));
  if (count == 0) throw Error(std::string("no Vulkan device found: ") + kInstallLavapipe);
  physicalDevices_.resize(count);
  FACSIMILE_VK_CHECK(vkEnumeratePhysicalDevices(instance_.handle, &count, physicalDevices_.data()));

  for (uint32_t i = 0; i < count; ++i) {
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    subgroup.pNext = &driver;
    VkPhysicalDeviceProperties2 properties{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    properties.pNext = &subgroup;
    vkGetPhysicalDeviceProperties2(physicalDevices_[i], &properties);

    DeviceInfo d;
    d.index = i;
    d.name = properties.properties.deviceName;
    d.type = properties.properties.deviceType;
    d.apiVersion = properties.properties.apiVersion;
    d.driverVersion = properties.properties.driverVersion;
    d.driverId = driver.driverID;
    d.driverName = driver.driverName;
    d.driverInfo = driver.driverInfo;
    d.subgroupSize = subgroup.subgroupSize;

    uint32_t family = 0;
    if (VK_API_VERSION_MINOR(d.apiVersion) < 2 && VK_API_VERSION_MAJOR(d.apiVersion) == 1)
      d.unsuitableReason = "needs Vulkan 1.2, device has " + d.apiVersionString();
    else if (!findUniversalQueue(physicalDevices_[i], family))
      d.unsuitableReason = "no queue family with graphics and compute";
    else if (!hasDeviceExtension(physicalDevices_[i], VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME))
      d.unsuitableReason = "no VK_KHR_push_descriptor";
    else if (presentation_.enabled && !hasDeviceExtension(physicalDevices_[i], VK_KHR_SWAPCHAIN_EXTENSION_NAME))
      d.unsuitableReason = "no VK_KHR_swapchain, so it cannot show a window";
    else if (presentation_.enabled && !findUniversalQueue(physicalDevices_[i], family, presentQueue(i)))
      d.unsuitableReason = "no queue family with graphics and compute that can present to this display";
    d.suitable = d.unsuitableReason.empty();
    devices_.push_back(std::move(d));
  }
}

uint32_t Context::chooseDevice(const std::string& request) const {
  auto available = [&] {
    std::string list;
    for (const auto& d : devices_) list += (list.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
    return list;
  };
  auto accept = [&](const DeviceInfo& d) {
    if (!d.suitable) throw InputError("device '" + d.name + "' cannot run facsimile: " + d.unsuitableReason);
    return d.index;
  };

  if (request.empty()) {
    for (const auto& d : devices_)
      if (d.isLavapipe() && d.suitable) return d.index;
    for (const auto& d : devices_)
      if (d.suitable) return d.index;
    // Say why each device was passed over; the install hint only helps without lavapipe.
    std::string reasons;
    bool haveLavapipe = false;
    for (const auto& d : devices_) {
      reasons += (reasons.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name + ": " + d.unsuitableReason;
      haveLavapipe = haveLavapipe || d.isLavapipe();
    }
    throw Error("no suitable Vulkan device (" + reasons + ")" +
                (haveLavapipe ? "" : std::string(": ") + kInstallLavapipe));
  }

  unsigned index = 0;
  const auto [end, ec] = std::from_chars(request.data(), request.data() + request.size(), index);
  if (ec == std::errc() && end == request.data() + request.size()) {
    if (index >= devices_.size())
      throw InputError("--device " + request + ": no device with that index (devices: " + available() + ")");
    return accept(devices_[index]);
  }
  const std::string wanted = lower(request);
  for (const auto& d : devices_)
    if (lower(d.name).find(wanted) != std::string::npos) return accept(d);
  throw InputError("--device '" + request + "': no device by that name (devices: " + available() + ")");
}

void Context::createDevice() {
  physical_ = physicalDevices_[chosen_];
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(physical_, &properties);
  limits_ = properties.limits;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
  findUniversalQueue(physical_, queueFamily_, presentation_.enabled ? presentQueue(chosen_) : nullptr);

  uint32_t familyCount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &familyCount, nullptr);
  std::vector<VkQueueFamilyProperties> families(familyCount);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &familyCount, families.data());
  if (families[queueFamily_].timestampValidBits > 0) timestampPeriodNs_ = limits_.timestampPeriod;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;

  std::vector<const char*> extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
  if (presentation_.enabled) extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queueInfo;
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  FACSIMILE_VK_CHECK(vkCreateDevice(physical_, &info, nullptr, &device_.handle));
  vkGetDeviceQueue(device_.handle, queueFamily_, 0, &queue_);

  cmdPushDescriptorSet = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
      vkGetDeviceProcAddr(device_.handle, "vkCmdPushDescriptorSetKHR"));
  if (!cmdPushDescriptorSet) throw Error("device '" + devices_[chosen_].name + "' lacks vkCmdPushDescriptorSetKHR");

  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool.queueFamilyIndex = queueFamily_;
  VkCommandPool handle = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateCommandPool(device_.handle, &pool, nullptr, &handle));
  commandPool_ = CommandPool(device_.handle, handle);
}

std::function<bool(uint32_t)> Context::presentQueue(uint32_t deviceIndex) const {
  if (!presentation_.canPresent) return nullptr;  // the window checks its own surface
  const VkPhysicalDevice device = physicalDevices_[deviceIndex];
  return [this, device](uint32_t family) { return presentation_.canPresent(instance_.handle, device, family); };
}

bool Context::hasMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required) const {
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
    if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & required) == required) return true;
  return false;
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required) const {
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
    if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & required) == required) return i;
  throw Error("device '" + info().name + "' has no memory type with property flags " + std::to_string(required));
}

void Context::setName(uint64_t handle, VkObjectType type, const char* name) const {
  if (!setObjectName_ || !handle) return;
  VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = name;
  FACSIMILE_VK_CHECK(setObjectName_(device_.handle, &info));
}

std::string describeDevices(const Context& context) {
  std::ostringstream out;
  for (const auto& d : context.devices()) {
    const bool chosen = d.index == context.info().index;
    out << (chosen ? "* " : "  ") << d.index << ": " << d.name << " (" << d.typeName() << ")\n"
        << "     Vulkan " << d.apiVersionString() << ", driver " << d.driverName << " " << d.driverVersionString();
    if (!d.driverInfo.empty()) out << " [" << d.driverInfo << "]";
    out << "\n     subgroup size " << d.subgroupSize;
    if (!d.suitable) out << "; unsuitable: " << d.unsuitableReason;
    out << "\n";
  }
  const auto& c = context.info();
  out << "chosen: " << c.index << " (" << c.name << "), subgroup size " << c.subgroupSize << ", driver "
      << c.driverVersionString() << ", validation " << (context.validationEnabled() ? "on" : "off") << "\n";
  return out.str();
}

}  // namespace facsimile::gpu
