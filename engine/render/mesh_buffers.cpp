#include "render/mesh_buffers.h"

#include <string>

#include "core/error.h"
#include "face/face_mesh.h"
#include "face/mesh_normals.h"
#include "render/mesh_geometry.h"

namespace facsimile::render {

namespace {

constexpr VkBufferUsageFlags kVertexUsage = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
constexpr VkBufferUsageFlags kIndexUsage = VK_BUFFER_USAGE_INDEX_BUFFER_BIT;

// A host-visible buffer of at least `bytes`, kept when it already has exactly that size.
void ensure(const gpu::Context& context, gpu::Buffer& buffer, VkDeviceSize bytes, VkBufferUsageFlags usage,
            const char* name) {
  if (!buffer || buffer.size() != bytes) buffer = gpu::Buffer(context, bytes, usage, gpu::MemoryUse::Upload, name);
}

void checkMesh(const face::FaceMesh& mesh) {
  const size_t n = mesh.vertexCount();
  auto fail = [](const std::string& what) { throw InputError("face mesh: " + what); };
  if (n == 0 || mesh.indices.empty()) fail("no vertices or no triangles to draw");
  if (n > UINT32_MAX / 2) fail(std::to_string(n) + " vertices, more than 32-bit indices can address");
  if (mesh.indices.size() % 3 != 0)
    fail(std::to_string(mesh.indices.size()) + " triangle indices, not a multiple of 3");
  if (mesh.uvs.size() != n) fail(std::to_string(mesh.uvs.size()) + " uvs for " + std::to_string(n) + " vertices");
  if (mesh.parts.size() != n) fail(std::to_string(mesh.parts.size()) + " parts for " + std::to_string(n) + " vertices");
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= n)
      fail("index " + std::to_string(i) + " is " + std::to_string(mesh.indices[i]) + ", beyond its " +
           std::to_string(n) + " vertices");
}

}  // namespace

void MeshBuffers::setMesh(const face::FaceMesh& mesh) {
  checkMesh(mesh);
  const std::vector<uint32_t> edges = uniqueEdges(mesh.indices);
  const size_t n = mesh.vertexCount();

  ensure(*context_, dynamic_, n * sizeof(DynamicVertex), kVertexUsage, "face vertices (per frame)");
  ensure(*context_, static_, n * sizeof(StaticVertex), kVertexUsage, "face vertices (per mesh)");
  ensure(*context_, indices_, (mesh.indices.size() + edges.size()) * sizeof(uint32_t), kIndexUsage,
         "face triangles and edges");

  auto* fixed = static_cast<StaticVertex*>(static_.mapped());
  for (size_t i = 0; i < n; ++i) fixed[i] = {mesh.uvs[i], static_cast<uint32_t>(mesh.parts[i])};
  indices_.write(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
  indices_.write(edges.data(), edges.size() * sizeof(uint32_t), mesh.indices.size() * sizeof(uint32_t));

  triangles_ = mesh.indices;
  normals_.resize(n);
  vertexCount_ = static_cast<uint32_t>(n);
  triangleIndexCount_ = static_cast<uint32_t>(mesh.indices.size());
  edgeIndexCount_ = static_cast<uint32_t>(edges.size());

  // Until the first setPositions the neutral shape is drawn, never uninitialised memory.
  setPositions(mesh.positions, true);
}

void MeshBuffers::setPositions(std::span<const glm::vec3> positions, bool normals) {
  if (!hasMesh()) throw Error("renderer: positions given before a mesh");
  if (positions.size() != vertexCount_)
    throw InputError("face positions: " + std::to_string(positions.size()) + " for a mesh of " +
                     std::to_string(vertexCount_) + " vertices");
  if (normals) face::vertexNormals(positions, triangles_, normals_);
  auto* out = static_cast<DynamicVertex*>(dynamic_.mapped());
  for (size_t i = 0; i < positions.size(); ++i) {
    out[i].position = positions[i];
    if (normals) out[i].normal = normals_[i];
  }
}

void MeshBuffers::bind(VkCommandBuffer cmd, bool edges) const {
  const VkBuffer buffers[] = {dynamic_.handle(), static_.handle()};
  const VkDeviceSize offsets[] = {0, 0};
  vkCmdBindVertexBuffers(cmd, kDynamicBinding, 2, buffers, offsets);
  const VkDeviceSize at = edges ? triangleIndexCount_ * sizeof(uint32_t) : 0;
  vkCmdBindIndexBuffer(cmd, indices_.handle(), at, VK_INDEX_TYPE_UINT32);
}

}  // namespace facsimile::render
