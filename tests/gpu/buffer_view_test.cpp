// Texel views of buffers (Buffer::texelView) and the kernels that read through them
// (Kernel's Binding::texels): a view needs the buffer's texel usage, is made once per
// format and kept, and a kernel refuses a texel format it cannot read. That the
// stages read the right values through them, the flow parity tests show bit for bit.
#include <vulkan/vulkan.h>

#include <string>

#include "core/error.h"
#include "gpu/buffer.h"
#include "gpu/kernel.h"
#include "support/gpu_test.h"

namespace facsimile::gpu {
namespace {

using testing::gpuContext;

class BufferViewTest : public testing::GpuTest {};

constexpr VkBufferUsageFlags kTexels = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

TEST_F(BufferViewTest, AViewNeedsTheTexelUsage) {
  const Buffer plain(gpuContext(), 1024, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device, "plain");
  try {
    (void)plain.texelView(VK_FORMAT_R32_SFLOAT);
    ADD_FAILURE() << "a buffer without VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT gave a texel view";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("UNIFORM_TEXEL_BUFFER"), std::string::npos) << e.what();
  }
}

TEST_F(BufferViewTest, ViewsAreMadeOncePerFormatAndMoveWithTheBuffer) {
  Buffer buffer(gpuContext(), 1024, kTexels, MemoryUse::Device, "texels");
  const VkBufferView grey = buffer.texelView(VK_FORMAT_R32_SFLOAT);
  const VkBufferView flow = buffer.texelView(VK_FORMAT_R32G32_SFLOAT);
  EXPECT_NE(grey, VK_NULL_HANDLE);
  EXPECT_NE(grey, flow);
  EXPECT_EQ(buffer.texelView(VK_FORMAT_R32_SFLOAT), grey);
  EXPECT_EQ(buffer.texelView(VK_FORMAT_R32G32_SFLOAT), flow);
  const Buffer moved = std::move(buffer);
  EXPECT_EQ(moved.texelView(VK_FORMAT_R32G32_SFLOAT), flow);
  EXPECT_NE(moved.texelView(VK_FORMAT_R32G32B32A32_SFLOAT), VK_NULL_HANDLE);
  EXPECT_THROW((void)moved.texelView(VK_FORMAT_R32_UINT), Error) << "a fourth format is one more than it keeps";
}

TEST_F(BufferViewTest, AKernelRefusesATexelFormatItCannotRead) {
  try {
    const Kernel kernel(gpuContext(), "flow_warp.comp",
                        {Binding::texels(VK_FORMAT_R8_UNORM), Binding::storage(), Binding::storage()}, 8,
                        WorkgroupSize{16, 4, 1});
    ADD_FAILURE() << "a kernel reading R8_UNORM texels was made";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("binding 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facsimile::gpu
