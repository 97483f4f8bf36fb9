#include "app/view/imgui_layer.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <array>
#include <atomic>

#include "core/error.h"
#include "gpu/check.h"
#include "gpu/context.h"
#include "gpu/submission.h"
#include "render/window.h"

namespace facsimile::app::view {

namespace {

std::atomic<bool> layerExists{false};

// The backend's VkResult checks: a failure throws, as every Vulkan call here does.
void checkResult(VkResult result) {
  if (result < 0) throw gpu::VulkanError("Dear ImGui's Vulkan backend", result, __FILE__, __LINE__);
}

// Colour only, kept from the panels' copies (LOAD), handed over to the presenter's
// copy at the end; the dependencies order it after those transfers and before that one.
gpu::RenderPass makeRenderPass(const gpu::Context& context) {
  VkAttachmentDescription colour{};
  colour.format = ImGuiLayer::kFormat;
  colour.samples = VK_SAMPLE_COUNT_1_BIT;
  colour.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  colour.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  colour.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  colour.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  colour.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  const VkAttachmentReference reference{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &reference;
  std::array<VkSubpassDependency, 2> dependencies{};
  dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[0].dstSubpass = 0;
  dependencies[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[0].srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependencies[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dependencies[1].srcSubpass = 0;
  dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = 1;
  info.pAttachments = &colour;
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = static_cast<uint32_t>(dependencies.size());
  info.pDependencies = dependencies.data();
  VkRenderPass pass = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateRenderPass(context.device(), &info, nullptr, &pass));
  context.setName(reinterpret_cast<uint64_t>(pass), VK_OBJECT_TYPE_RENDER_PASS, "viewer ui pass");
  return gpu::RenderPass(context.device(), pass);
}

// The backend allocates one descriptor set, for its font texture.
DescriptorPool makePool(const gpu::Context& context) {
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
  VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  info.maxSets = 1;
  info.poolSizeCount = 1;
  info.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateDescriptorPool(context.device(), &info, nullptr, &pool));
  return DescriptorPool(context.device(), pool);
}

}  // namespace

ImGuiLayer::ImGuiLayer(const gpu::Context& context, render::Window& window) : context_(&context) {
  if (layerExists.exchange(true))
    throw Error("the viewer's UI layer exists already (Dear ImGui's backends are global)");
  try {
    renderPass_ = makeRenderPass(context);
    pool_ = makePool(context);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini left in the working folder
    io.LogFilename = nullptr;
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForVulkan(window.handle(), true))
      throw Error("Dear ImGui could not take the window's input");
    glfwReady_ = true;

    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = context.instance();
    info.PhysicalDevice = context.physicalDevice();
    info.Device = context.device();
    info.QueueFamily = context.queueFamily();
    info.Queue = context.queue();
    info.DescriptorPool = pool_.get();
    // The presenter keeps one frame in flight and waits for it before recording the
    // next, so the backend's two sets of vertex buffers are never written while read.
    info.MinImageCount = 2;
    info.ImageCount = 2;
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkResult;
    if (!ImGui_ImplVulkan_Init(&info, renderPass_.get())) throw Error("Dear ImGui's Vulkan backend did not start");
    vulkanReady_ = true;

    gpu::Submission upload(context);
    if (!ImGui_ImplVulkan_CreateFontsTexture(upload.begin())) throw Error("Dear ImGui could not make its font texture");
    upload.submitAndWait();
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  } catch (...) {
    shutdown();
    throw;
  }
}

ImGuiLayer::~ImGuiLayer() {
  shutdown();
}

// The backends go before the render pass and the pool they were made with (members,
// destroyed after this).
void ImGuiLayer::shutdown() {
  vkDeviceWaitIdle(context_->device());
  if (vulkanReady_) ImGui_ImplVulkan_Shutdown();
  if (glfwReady_) ImGui_ImplGlfw_Shutdown();
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  vulkanReady_ = glfwReady_ = false;
  layerExists = false;
}

void ImGuiLayer::beginFrame() {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void ImGuiLayer::endFrame() {
  ImGui::Render();
}

void ImGuiLayer::record(VkCommandBuffer cmd, VkFramebuffer framebuffer, VkExtent2D extent) const {
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = renderPass_.get();
  begin.framebuffer = framebuffer;
  begin.renderArea.extent = extent;
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
  if (ImDrawData* data = ImGui::GetDrawData()) ImGui_ImplVulkan_RenderDrawData(data, cmd);
  vkCmdEndRenderPass(cmd);
}

}  // namespace facsimile::app::view
