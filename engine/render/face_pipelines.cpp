#include "render/face_pipelines.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "gpu/check.h"
#include "gpu/context.h"
#include "gpu/image.h"
#include "gpu/shader_library.h"
#include "graphics/face_shared.h"
#include "render/mesh_buffers.h"

namespace facsimile::render {

namespace {

using gpu::Pipeline;

gpu::RenderPass makeRenderPass(const gpu::Context& context, VkFormat depthFormat) {
  std::array<VkAttachmentDescription, 2> attachments{};
  attachments[0].format = FacePipelines::kColourFormat;
  attachments[0].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[0].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  attachments[1].format = depthFormat;
  attachments[1].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;

  const VkAttachmentReference colourRef{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  const VkAttachmentReference depthRef{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &colourRef;
  subpass.pDepthStencilAttachment = &depthRef;

  // In: the previous frame's copy out of the colour image and its depth writes are
  // done before this frame clears them. Out: the colour writes are visible to the copy.
  std::array<VkSubpassDependency, 2> dependencies{};
  dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[0].dstSubpass = 0;
  dependencies[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  dependencies[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                 VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  dependencies[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                                  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  dependencies[1].srcSubpass = 0;
  dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;

  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = static_cast<uint32_t>(attachments.size());
  info.pAttachments = attachments.data();
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = static_cast<uint32_t>(dependencies.size());
  info.pDependencies = dependencies.data();
  VkRenderPass pass = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateRenderPass(context.device(), &info, nullptr, &pass));
  context.setName(reinterpret_cast<uint64_t>(pass), VK_OBJECT_TYPE_RENDER_PASS, "face render pass");
  return gpu::RenderPass(context.device(), pass);
}

// Which vertex attributes a pipeline's vertex shader reads.
enum Attribute : unsigned { kPosition = 1, kNormal = 2, kUv = 4, kPart = 8 };

struct PipelineSpec {
  const char* name;
  const char* vertex;
  const char* fragment;
  unsigned attributes;
  VkPrimitiveTopology topology;
  VkCullModeFlags cull;
  bool depthBias;
  VkCompareOp depthCompare;
};

Pipeline makePipeline(const gpu::Context& context, VkRenderPass pass, VkPipelineLayout layout,
                      const PipelineSpec& spec) {
  const gpu::ShaderModule vertex = gpu::loadShader(context, spec.vertex);
  const gpu::ShaderModule fragment = gpu::loadShader(context, spec.fragment);
  std::array<VkPipelineShaderStageCreateInfo, 2> stages{};
  stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vertex.get();
  stages[0].pName = "main";
  stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fragment.get();
  stages[1].pName = "main";

  const std::array<VkVertexInputBindingDescription, 2> bindings{{
      {MeshBuffers::kDynamicBinding, sizeof(MeshBuffers::DynamicVertex), VK_VERTEX_INPUT_RATE_VERTEX},
      {MeshBuffers::kStaticBinding, sizeof(MeshBuffers::StaticVertex), VK_VERTEX_INPUT_RATE_VERTEX},
  }};
  const std::array<std::pair<Attribute, VkVertexInputAttributeDescription>, 4> all{{
      {kPosition,
       {shader::kPositionLocation, MeshBuffers::kDynamicBinding, VK_FORMAT_R32G32B32_SFLOAT,
        offsetof(MeshBuffers::DynamicVertex, position)}},
      {kNormal,
       {shader::kNormalLocation, MeshBuffers::kDynamicBinding, VK_FORMAT_R32G32B32_SFLOAT,
        offsetof(MeshBuffers::DynamicVertex, normal)}},
      {kUv,
       {shader::kUvLocation, MeshBuffers::kStaticBinding, VK_FORMAT_R32G32_SFLOAT,
        offsetof(MeshBuffers::StaticVertex, uv)}},
      {kPart,
       {shader::kPartLocation, MeshBuffers::kStaticBinding, VK_FORMAT_R32_UINT,
        offsetof(MeshBuffers::StaticVertex, part)}},
  }};
  // Only what the shader reads (an unread attribute is a validation performance warning).
  std::vector<VkVertexInputAttributeDescription> attributes;
  for (const auto& [bit, description] : all)
    if (spec.attributes & bit) attributes.push_back(description);
  VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertexInput.vertexBindingDescriptionCount = static_cast<uint32_t>(bindings.size());
  vertexInput.pVertexBindingDescriptions = bindings.data();
  vertexInput.vertexAttributeDescriptionCount = static_cast<uint32_t>(attributes.size());
  vertexInput.pVertexAttributeDescriptions = attributes.data();

  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = spec.topology;

  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;

  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = spec.cull;
  // Triangles are counter-clockwise seen from the front (face/face_mesh.h); the
  // projection's y flip keeps them counter-clockwise in Vulkan's framebuffer terms.
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.depthBiasEnable = spec.depthBias ? VK_TRUE : VK_FALSE;
  raster.depthBiasConstantFactor = spec.depthBias ? 2.0f : 0.0f;
  raster.depthBiasSlopeFactor = spec.depthBias ? 1.5f : 0.0f;
  raster.lineWidth = 1.0f;

  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;

  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = VK_TRUE;
  depth.depthWriteEnable = VK_TRUE;
  depth.depthCompareOp = spec.depthCompare;

  VkPipelineColorBlendAttachmentState blendAttachment{};
  blendAttachment.colorWriteMask =
      VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = 1;
  blend.pAttachments = &blendAttachment;

  const std::array<VkDynamicState, 2> dynamicStates{VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = static_cast<uint32_t>(dynamicStates.size());
  dynamic.pDynamicStates = dynamicStates.data();

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = static_cast<uint32_t>(stages.size());
  info.pStages = stages.data();
  info.pVertexInputState = &vertexInput;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = layout;
  info.renderPass = pass;
  info.subpass = 0;
  VkPipeline pipeline = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateGraphicsPipelines(context.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  context.setName(reinterpret_cast<uint64_t>(pipeline), VK_OBJECT_TYPE_PIPELINE, spec.name);
  return Pipeline(context.device(), pipeline);
}

}  // namespace

FacePipelines::FacePipelines(const gpu::Context& context)
    : depthFormat_(gpu::chooseDepthFormat(context)), renderPass_(makeRenderPass(context, depthFormat_)) {
  const VkDevice device = context.device();

  // The texture is bound by push descriptor, as the compute kernels bind their buffers.
  VkDescriptorSetLayoutBinding binding{};
  binding.binding = 0;
  binding.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  binding.descriptorCount = 1;
  binding.stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  setInfo.bindingCount = 1;
  setInfo.pBindings = &binding;
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &setLayout));
  setLayout_ = gpu::DescriptorSetLayout(device, setLayout);

  const VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                                  sizeof(shader::FacePush)};
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout;
  layoutInfo.pushConstantRangeCount = 1;
  layoutInfo.pPushConstantRanges = &range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout));
  layout_ = gpu::PipelineLayout(device, layout);

  const VkRenderPass pass = renderPass_.get();
  const VkPrimitiveTopology triangles = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  flat_ = makePipeline(context, pass, layout,
                       {"face flat", "face_flat.vert", "face_flat.frag", kPosition | kPart, triangles,
                        VK_CULL_MODE_BACK_BIT, false, VK_COMPARE_OP_LESS});
  textured_ =
      makePipeline(context, pass, layout,
                   {"face textured", "face_textured.vert", "face_textured.frag", kPosition | kNormal | kUv | kPart,
                    triangles, VK_CULL_MODE_BACK_BIT, false, VK_COMPARE_OP_LESS});
  fill_ = makePipeline(context, pass, layout,
                       {"face hidden-line fill", "face_solid.vert", "face_solid.frag", kPosition, triangles,
                        VK_CULL_MODE_NONE, true, VK_COMPARE_OP_LESS});
  lines_ = makePipeline(context, pass, layout,
                        {"face wireframe", "face_solid.vert", "face_solid.frag", kPosition,
                         VK_PRIMITIVE_TOPOLOGY_LINE_LIST, VK_CULL_MODE_NONE, false, VK_COMPARE_OP_LESS_OR_EQUAL});
}

}  // namespace facsimile::render
