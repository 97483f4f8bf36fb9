#include "gpu/kernel.h"

#include <array>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/check.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"

namespace facsimile::gpu {

namespace {
// Bytes a texel of `format` takes; 0 for the formats a kernel does not read.
VkDeviceSize texelBytes(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32_SFLOAT:
      return 4;
    case VK_FORMAT_R32G32_SFLOAT:
      return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
      return 16;
    default:
      return 0;
  }
}
}  // namespace

Kernel::Kernel(const Context& context, std::string_view shader, uint32_t bufferCount, uint32_t pushSize,
               WorkgroupSize groupSize, std::vector<int32_t> specialization)
    : Kernel(context, shader, std::vector<Binding>(bufferCount, Binding::storage()), pushSize, groupSize,
             std::move(specialization)) {}

Kernel::Kernel(const Context& context, std::string_view shader, std::vector<Binding> bindingKinds, uint32_t pushSize,
               WorkgroupSize groupSize, std::vector<int32_t> specialization)
    : context_(&context), name_(shader), bindings_(std::move(bindingKinds)), pushSize_(pushSize), groupSize_(groupSize) {
  const auto bufferCount = static_cast<uint32_t>(bindings_.size());
  if (bufferCount > kMaxBuffers)
    throw Error("kernel '" + name_ + "': " + std::to_string(bufferCount) + " buffers, at most " +
                std::to_string(kMaxBuffers));
  const VkDevice device = context.device();

  std::vector<VkDescriptorSetLayoutBinding> bindings(bufferCount);
  for (uint32_t i = 0; i < bufferCount; ++i) {
    const Binding& kind = bindings_[i];
    if (kind.type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
      VkFormatProperties properties{};
      vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), kind.format, &properties);
      if (texelBytes(kind.format) == 0 || !(properties.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT))
        throw Error("kernel '" + name_ + "': binding " + std::to_string(i) + " reads texels of format " +
                    std::to_string(kind.format) + ", which this device cannot read from a texel buffer");
    } else if (kind.type != VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) {
      throw Error("kernel '" + name_ + "': binding " + std::to_string(i) + " is neither a storage nor a texel buffer");
    }
    bindings[i].binding = i;
    bindings[i].descriptorType = kind.type;
    bindings[i].descriptorCount = 1;
    bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  setInfo.bindingCount = bufferCount;
  setInfo.pBindings = bindings.data();
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &setLayout));
  setLayout_ = DescriptorSetLayout(device, setLayout);

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushSize};
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout;
  layoutInfo.pushConstantRangeCount = pushSize > 0 ? 1 : 0;
  layoutInfo.pPushConstantRanges = &range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout));
  layout_ = PipelineLayout(device, layout);

  const ShaderModule module = loadShader(context, shader);
  std::vector<VkSpecializationMapEntry> entries;
  for (uint32_t i = 0; i < specialization.size(); ++i)
    entries.push_back({i, static_cast<uint32_t>(i * sizeof(int32_t)), sizeof(int32_t)});
  VkSpecializationInfo specializationInfo{static_cast<uint32_t>(entries.size()), entries.data(),
                                          specialization.size() * sizeof(int32_t), specialization.data()};
  VkComputePipelineCreateInfo pipelineInfo{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pipelineInfo.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipelineInfo.stage.module = module.get();
  pipelineInfo.stage.pName = "main";
  if (!specialization.empty()) pipelineInfo.stage.pSpecializationInfo = &specializationInfo;
  pipelineInfo.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &pipelineInfo, nullptr, &pipeline));
  pipeline_ = Pipeline(device, pipeline);
  context.setName(reinterpret_cast<uint64_t>(pipeline), VK_OBJECT_TYPE_PIPELINE, name_.c_str());
}

void Kernel::checkPushSize(size_t bytes) const {
  if (bytes != pushSize_)
    throw Error("kernel '" + name_ + "': push constants of " + std::to_string(bytes) + " bytes, layout has " +
                std::to_string(pushSize_));
}

void Kernel::dispatch(VkCommandBuffer cmd, std::initializer_list<const Buffer*> buffers, const void* push,
                      uint32_t threadsX, uint32_t threadsY, uint32_t threadsZ) const {
  if (buffers.size() != bindings_.size())
    throw Error("kernel '" + name_ + "': " + std::to_string(buffers.size()) + " buffers bound, shader has " +
                std::to_string(bindings_.size()));
  // Recording only: fixed arrays, no allocation per dispatch.
  std::array<VkDescriptorBufferInfo, kMaxBuffers> infos{};
  std::array<VkBufferView, kMaxBuffers> views{};
  std::array<VkWriteDescriptorSet, kMaxBuffers> writes{};
  uint32_t binding = 0;
  for (const Buffer* buffer : buffers) {
    const Binding& kind = bindings_[binding];
    writes[binding] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[binding].dstBinding = binding;
    writes[binding].descriptorCount = 1;
    writes[binding].descriptorType = kind.type;
    if (kind.type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
      const VkDeviceSize texels = buffer->size() / texelBytes(kind.format);
      if (texels > context_->limits().maxTexelBufferElements)
        throw Error("kernel '" + name_ + "': binding " + std::to_string(binding) + " views " + std::to_string(texels) +
                    " texels, the device allows " + std::to_string(context_->limits().maxTexelBufferElements));
      views[binding] = buffer->texelView(kind.format);
      writes[binding].pTexelBufferView = &views[binding];
    } else {
      infos[binding] = {buffer->handle(), 0, VK_WHOLE_SIZE};
      writes[binding].pBufferInfo = &infos[binding];
    }
    ++binding;
  }
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  context_->cmdPushDescriptorSet(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, binding, writes.data());
  if (pushSize_ > 0) vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, pushSize_, push);
  auto groups = [](uint32_t threads, uint32_t size) { return (threads + size - 1) / size; };
  const uint32_t counts[3] = {groups(threadsX, groupSize_.x), groups(threadsY, groupSize_.y),
                              groups(threadsZ, groupSize_.z)};
  for (int axis = 0; axis < 3; ++axis)
    if (counts[axis] > context_->limits().maxComputeWorkGroupCount[axis])
      throw Error("kernel '" + name_ + "': " + std::to_string(counts[axis]) + " workgroups along axis " +
                  std::to_string(axis) + ", the device allows " +
                  std::to_string(context_->limits().maxComputeWorkGroupCount[axis]));
  vkCmdDispatch(cmd, counts[0], counts[1], counts[2]);
}

namespace {
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags srcAccess, VkPipelineStageFlags dst,
                   VkAccessFlags dstAccess) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = srcAccess;
  barrier.dstAccessMask = dstAccess;
  vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}
}  // namespace

void computeBarrier(VkCommandBuffer cmd) {
  memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void transferToComputeBarrier(VkCommandBuffer cmd) {
  memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void computeToTransferBarrier(VkCommandBuffer cmd) {
  memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                VK_ACCESS_TRANSFER_READ_BIT);
}

void transferToHostBarrier(VkCommandBuffer cmd) {
  memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                VK_ACCESS_HOST_READ_BIT);
}

}  // namespace facsimile::gpu
