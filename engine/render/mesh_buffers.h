// MeshBuffers — a face mesh's vertex and index data on the GPU. What a topology fixes
// (texture coordinates, Parts, the triangles and the wireframe's unique edges) is
// written once per mesh; the deformed positions and their smooth normals are written
// every frame into the same buffer, so a frame allocates nothing.
//
// All of it lives in host-visible memory that the draw reads directly: on lavapipe
// every memory is the same system RAM, and a staging copy would only add a pass over
// the data (on a discrete GPU the vertex fetch crosses the bus, for ~30 KB a frame).
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "gpu/buffer.h"

namespace facsimile::face {
struct FaceMesh;
}

namespace facsimile::render {

class MeshBuffers {
 public:
  static constexpr uint32_t kDynamicBinding = 0;
  static constexpr uint32_t kStaticBinding = 1;
  struct DynamicVertex {
    glm::vec3 position;
    glm::vec3 normal;
  };
  struct StaticVertex {
    glm::vec2 uv;
    uint32_t part;
  };

  explicit MeshBuffers(const gpu::Context& context) : context_(&context) {}

  // Checks the mesh (counts agree, indices in range; InputError otherwise) and writes
  // its topology, reusing the buffers when the sizes are unchanged.
  void setMesh(const face::FaceMesh& mesh);
  [[nodiscard]] bool hasMesh() const { return vertexCount_ > 0; }
  [[nodiscard]] uint32_t vertexCount() const { return vertexCount_; }
  [[nodiscard]] uint32_t triangleIndexCount() const { return triangleIndexCount_; }
  [[nodiscard]] uint32_t edgeIndexCount() const { return edgeIndexCount_; }

  // Writes a deformed shape (one position per mesh vertex; InputError otherwise) and,
  // with `normals`, its smooth vertex normals. The GPU must not be reading the buffer.
  void setPositions(std::span<const glm::vec3> positions, bool normals);

  // Binds both vertex buffers; `edges` binds the line list instead of the triangles.
  void bind(VkCommandBuffer cmd, bool edges) const;

 private:
  const gpu::Context* context_;
  uint32_t vertexCount_ = 0;
  uint32_t triangleIndexCount_ = 0;
  uint32_t edgeIndexCount_ = 0;
  std::vector<uint32_t> triangles_;  // kept for the normals
  std::vector<glm::vec3> normals_;   // scratch, one per vertex
  gpu::Buffer dynamic_;              // DynamicVertex per vertex
  gpu::Buffer static_;               // StaticVertex per vertex
  gpu::Buffer indices_;              // triangles, then edges
};

}  // namespace facsimile::render
