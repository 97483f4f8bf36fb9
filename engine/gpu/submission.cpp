#include "gpu/submission.h"

#include <cstdint>
#include <limits>
#include <string>

#include "gpu/check.h"
#include "gpu/context.h"

namespace facsimile::gpu {

Submission::Submission(const Context& context) : context_(&context) {
  VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocate.commandPool = context.commandPool();
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  FACSIMILE_VK_CHECK(vkAllocateCommandBuffers(context.device(), &allocate, &cmd_));

  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateFence(context.device(), &fenceInfo, nullptr, &fence));
  fence_ = Fence(context.device(), fence);
}

Submission::~Submission() {
  if (inFlight_) {
    // The command buffer may not be freed while the device runs it.
    const VkFence fence = fence_.get();
    vkWaitForFences(context_->device(), 1, &fence, VK_TRUE, std::numeric_limits<uint64_t>::max());
  }
  if (cmd_) vkFreeCommandBuffers(context_->device(), context_->commandPool(), 1, &cmd_);
}

VkCommandBuffer Submission::begin() {
  wait();
  FACSIMILE_VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  FACSIMILE_VK_CHECK(vkBeginCommandBuffer(cmd_, &info));
  return cmd_;
}

void Submission::submitAndWait() {
  submit();
  wait();
}

void Submission::submit() {
  FACSIMILE_VK_CHECK(vkEndCommandBuffer(cmd_));
  VkSubmitInfo info{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  info.commandBufferCount = 1;
  info.pCommandBuffers = &cmd_;
  const VkFence fence = fence_.get();
  FACSIMILE_VK_CHECK(vkResetFences(context_->device(), 1, &fence));
  FACSIMILE_VK_CHECK(vkQueueSubmit(context_->queue(), 1, &info, fence));
  inFlight_ = true;
}

void Submission::wait() {
  if (!inFlight_) return;
  inFlight_ = false;  // a failed wait leaves nothing to wait for again
  const VkFence fence = fence_.get();
  FACSIMILE_VK_CHECK(vkWaitForFences(context_->device(), 1, &fence, VK_TRUE, std::numeric_limits<uint64_t>::max()));
}

bool Timestamps::supported(const Context& context) { return context.timestampPeriodNs() > 0.0; }

Timestamps::Timestamps(const Context& context, uint32_t capacity) : context_(&context), capacity_(capacity) {
  if (!supported(context)) throw Error("device '" + context.info().name + "' cannot write timestamps");
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = capacity;
  VkQueryPool pool = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateQueryPool(context.device(), &info, nullptr, &pool));
  pool_ = QueryPool(context.device(), pool);
}

void Timestamps::reset(VkCommandBuffer cmd) { vkCmdResetQueryPool(cmd, pool_.get(), 0, capacity_); }

void Timestamps::mark(VkCommandBuffer cmd, uint32_t index) {
  if (index >= capacity_) throw Error("timestamp mark " + std::to_string(index) + " beyond capacity");
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_.get(), index);
}

std::vector<double> Timestamps::intervalsMs(uint32_t count) const {
  std::vector<uint64_t> ticks(count);
  FACSIMILE_VK_CHECK(vkGetQueryPoolResults(context_->device(), pool_.get(), 0, count, count * sizeof(uint64_t),
                                           ticks.data(), sizeof(uint64_t),
                                           VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  std::vector<double> ms;
  for (uint32_t i = 1; i < count; ++i)
    ms.push_back(static_cast<double>(ticks[i] - ticks[i - 1]) * context_->timestampPeriodNs() * 1e-6);
  return ms;
}

}  // namespace facsimile::gpu
