#include "gpu/shader_library.h"

#include <string>

#include "gpu/check.h"
#include "gpu/context.h"

namespace facsimile::gpu {

ShaderModule loadShader(const Context& context, std::string_view name) {
  const auto words = findEmbeddedShader(name);
  if (words.empty()) throw Error("shader '" + std::string(name) + "' was not built into this binary");
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = words.size_bytes();
  info.pCode = words.data();
  VkShaderModule module = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateShaderModule(context.device(), &info, nullptr, &module));
  context.setName(reinterpret_cast<uint64_t>(module), VK_OBJECT_TYPE_SHADER_MODULE, std::string(name).c_str());
  return ShaderModule(context.device(), module);
}

}  // namespace facsimile::gpu
