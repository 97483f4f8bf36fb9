// glTF 2.0 (Khronos), §3.7.2 meshes and morph targets, §3.11 animations; the GLB
// container is written by tinygltf (Debian's libtinygltf), the PNG by OpenCV.
#include "export/gltf_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <span>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "face/mesh_normals.h"
#include "io/atomic_file.h"
#include "io/color_image.h"

namespace facsimile::gltf {

namespace {

constexpr int kArrayBuffer = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kElementArrayBuffer = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

[[noreturn]] void fail(const std::string& what) { throw Error("glTF export: " + what); }

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Appends `bytes` to the one buffer, 4-byte aligned (every accessor's component size
// divides 4), as a new buffer view; returns its index.
int addView(tinygltf::Model& model, const void* bytes, size_t size, int target) {
  std::vector<unsigned char>& data = model.buffers[0].data;
  data.resize((data.size() + 3) & ~size_t(3), 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = size;
  view.target = target;
  data.insert(data.end(), static_cast<const unsigned char*>(bytes), static_cast<const unsigned char*>(bytes) + size);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

int addAccessor(tinygltf::Model& model, int view, int componentType, int type, size_t count,
                std::vector<double> min = {}, std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = componentType;
  a.type = type;
  a.count = count;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size()) - 1;
}

// A VEC3 float accessor; min and max are required for POSITION (also in targets).
int addVec3(tinygltf::Model& model, const std::vector<glm::vec3>& values, bool bounds) {
  std::vector<double> lo, hi;
  if (bounds) {
    lo.assign(3, std::numeric_limits<double>::infinity());
    hi.assign(3, -std::numeric_limits<double>::infinity());
    for (const glm::vec3& v : values)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], double(v[k])), hi[k] = std::max(hi[k], double(v[k]));
  }
  const int view = addView(model, values.data(), values.size() * sizeof(glm::vec3), kArrayBuffer);
  return addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, values.size(), lo, hi);
}

void validate(const face::FaceMesh& mesh, const ImageRGBA& texture, const std::vector<MorphTarget>& targets,
              const GlbOptions& options) {
  const size_t n = mesh.vertexCount();
  if (n == 0 || mesh.indices.empty() || mesh.indices.size() % 3 != 0) fail("the mesh has no triangles");
  if (mesh.uvs.size() != n) fail("the mesh has " + std::to_string(mesh.uvs.size()) + " texture coordinates for " + std::to_string(n) + " vertices");
  for (uint32_t i : mesh.indices)
    if (i >= n) fail("triangle index " + std::to_string(i) + " beyond the " + std::to_string(n) + " vertices");
  for (const glm::vec3& p : mesh.positions)
    if (!finite(p)) fail("a vertex position is not finite");
  if (texture.empty() || texture.data.size() != texture.pixels() * 4) fail("the texture is empty");
  std::set<std::string> names;
  for (const MorphTarget& t : targets) {
    if (t.name.empty()) fail("a morph target has no name");
    if (!names.insert(t.name).second) fail("two morph targets are named '" + t.name + "'");
    if (t.positions.size() != n)
      fail("morph target '" + t.name + "' has " + std::to_string(t.positions.size()) + " displacements for " + std::to_string(n) + " vertices");
    for (const glm::vec3& d : t.positions)
      if (!finite(d)) fail("morph target '" + t.name + "' has a displacement that is not finite");
  }
  if (!options.weights.empty() && options.weights.size() != targets.size())
    fail(std::to_string(options.weights.size()) + " weights for " + std::to_string(targets.size()) + " morph targets");
  for (float w : options.weights)
    if (!std::isfinite(w)) fail("a weight is not finite");
  const WeightAnimation& a = options.animation;
  if (!a.weightsPerFrame.empty()) {
    if (targets.empty()) fail("an animation of the weights needs morph targets");
    if (!(a.fps > 0.0) || !std::isfinite(a.fps)) fail("the animation's fps must be positive");
    for (size_t f = 0; f < a.weightsPerFrame.size(); ++f) {
      if (a.weightsPerFrame[f].size() != targets.size())
        fail("animation frame " + std::to_string(f) + " has " + std::to_string(a.weightsPerFrame[f].size()) + " weights for " +
             std::to_string(targets.size()) + " morph targets");
      for (float w : a.weightsPerFrame[f])
        if (!std::isfinite(w)) fail("animation frame " + std::to_string(f) + " has a weight that is not finite");
    }
  }
  if (!a.rotationsPerFrame.empty()) {
    if (a.rotationsPerFrame.size() != a.weightsPerFrame.size())
      fail(std::to_string(a.rotationsPerFrame.size()) + " head rotations for " + std::to_string(a.weightsPerFrame.size()) +
           " animation frames");
    if (!finite(a.pivot)) fail("the head rotation's pivot is not finite");
    for (size_t f = 0; f < a.rotationsPerFrame.size(); ++f) {
      const glm::quat& q = a.rotationsPerFrame[f];
      const float length = glm::length(q);
      if (!std::isfinite(length) || length < 1e-6f)
        fail("animation frame " + std::to_string(f) + " has a head rotation that is zero or not finite");
    }
  }
}

// The mesh's extras: `targetNames` (the convention Blender and three.js read) and
// ours, `facsimile`, as one JSON text: Blender keeps a custom property it cannot store
// as its text (our features, pairs of a name and a vertex, are no Blender type), and
// a text it writes back as it was (gltf_read.h).
tinygltf::Value extras(const face::FaceMesh& mesh, const std::vector<MorphTarget>& targets) {
  tinygltf::Value::Array targetNames;
  for (const MorphTarget& t : targets) targetNames.emplace_back(t.name);
  nlohmann::json partNames = nlohmann::json::array(), parts = nlohmann::json::array(),
                 features = nlohmann::json::array();
  for (int p = 0; p <= static_cast<int>(face::Part::Nose); ++p) partNames.push_back(std::string(face::partName(face::Part(p))));
  for (face::Part p : mesh.parts) parts.push_back(static_cast<int>(p));
  for (const face::FeaturePoint& f : mesh.features) features.push_back({f.name, f.vertex});
  const nlohmann::json facsimile{{"partNames", partNames}, {"parts", parts}, {"features", features}};
  return tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(targetNames)},
                                                 {"facsimile", tinygltf::Value(facsimile.dump())}});
}

void addAnimation(tinygltf::Model& model, const WeightAnimation& a, size_t targetCount) {
  const size_t frames = a.weightsPerFrame.size();
  std::vector<float> times(frames), values;
  values.reserve(frames * targetCount);
  for (size_t f = 0; f < frames; ++f) {
    times[f] = static_cast<float>(f / a.fps);
    values.insert(values.end(), a.weightsPerFrame[f].begin(), a.weightsPerFrame[f].end());
  }
  // The sampler's input needs its min and max (glTF §3.11).
  const int input = addAccessor(model, addView(model, times.data(), times.size() * sizeof(float), 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                TINYGLTF_TYPE_SCALAR, frames, {times.front()}, {times.back()});
  const int output = addAccessor(model, addView(model, values.data(), values.size() * sizeof(float), 0),
                                 TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, values.size());
  tinygltf::Animation animation;
  animation.name = a.name;
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.output = output;
  sampler.interpolation = "LINEAR";
  animation.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = 0;
  channel.target_path = "weights";
  animation.channels.push_back(channel);
  if (!a.rotationsPerFrame.empty()) {
    // Unit quaternions in glTF's (x, y, z, w) order, on the same keyframe times.
    std::vector<float> rotations;
    rotations.reserve(frames * 4);
    for (const glm::quat& r : a.rotationsPerFrame) {
      const glm::quat q = glm::normalize(r);
      rotations.insert(rotations.end(), {q.x, q.y, q.z, q.w});
    }
    tinygltf::AnimationSampler rotationSampler;
    rotationSampler.input = input;
    rotationSampler.output = addAccessor(model, addView(model, rotations.data(), rotations.size() * sizeof(float), 0),
                                         TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, frames);
    rotationSampler.interpolation = "LINEAR";
    animation.samplers.push_back(rotationSampler);
    tinygltf::AnimationChannel rotation;
    rotation.sampler = 1;
    rotation.target_node = 1;  // the head node (encodeGlb)
    rotation.target_path = "rotation";
    animation.channels.push_back(rotation);
  }
  model.animations.push_back(animation);
}

}  // namespace

std::string encodeGlb(const face::FaceMesh& mesh, const ImageRGBA& texture, const std::vector<MorphTarget>& targets,
                      const GlbOptions& options) {
  validate(mesh, texture, targets, options);
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "facsimile";
  model.buffers.resize(1);

  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  const std::vector<glm::vec3> normals = face::vertexNormals(mesh.positions, mesh.indices);
  primitive.attributes["POSITION"] = addVec3(model, mesh.positions, true);
  primitive.attributes["NORMAL"] = addVec3(model, normals, false);
  const int uvView = addView(model, mesh.uvs.data(), mesh.uvs.size() * sizeof(glm::vec2), kArrayBuffer);
  primitive.attributes["TEXCOORD_0"] =
      addAccessor(model, uvView, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, mesh.uvs.size());
  const int indexView = addView(model, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t), kElementArrayBuffer);
  primitive.indices =
      addAccessor(model, indexView, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, mesh.indices.size());
  primitive.material = 0;

  // Normal deltas: the deformed face's normals minus the neutral's, so lighting
  // follows a smile in viewers that blend normals too.
  std::vector<glm::vec3> moved(mesh.vertexCount()), normalDeltas(mesh.vertexCount());
  for (const MorphTarget& t : targets) {
    for (size_t v = 0; v < moved.size(); ++v) moved[v] = mesh.positions[v] + t.positions[v];
    const std::vector<glm::vec3> n = face::vertexNormals(moved, mesh.indices);
    for (size_t v = 0; v < moved.size(); ++v) normalDeltas[v] = n[v] - normals[v];
    primitive.targets.push_back({{"POSITION", addVec3(model, t.positions, true)}, {"NORMAL", addVec3(model, normalDeltas, false)}});
  }

  const std::string png = io::encodePng(texture);
  tinygltf::Image image;
  image.name = options.name + "_texture";
  image.mimeType = "image/png";
  image.bufferView = addView(model, png.data(), png.size(), 0);
  model.images.push_back(image);
  tinygltf::Sampler sampler;
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
  sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
  model.samplers.push_back(sampler);
  tinygltf::Texture tex;
  tex.source = 0;
  tex.sampler = 0;
  model.textures.push_back(tex);
  tinygltf::Material material;
  material.name = options.name + "_skin";
  material.pbrMetallicRoughness.baseColorTexture.index = 0;
  material.pbrMetallicRoughness.metallicFactor = 0.0;  // skin is a dielectric
  material.pbrMetallicRoughness.roughnessFactor = 0.7;
  model.materials.push_back(material);

  tinygltf::Mesh gltfMesh;
  gltfMesh.name = options.name;
  gltfMesh.primitives.push_back(primitive);
  gltfMesh.weights.assign(targets.size(), 0.0);
  for (size_t i = 0; i < options.weights.size(); ++i) gltfMesh.weights[i] = options.weights[i];
  gltfMesh.extras = extras(mesh, targets);
  model.meshes.push_back(gltfMesh);

  tinygltf::Node node;
  node.name = options.name;
  node.mesh = 0;
  tinygltf::Scene scene;
  const WeightAnimation& a = options.animation;
  if (a.rotationsPerFrame.empty()) {
    model.nodes.push_back(node);
    scene.nodes.push_back(0);
  } else {
    // The mesh's node (0, the weights' target) under a head node (1) at the pivot:
    // world = T(pivot) R T(-pivot), the rotation about the pivot. At rest the head
    // node shows the first frame's pose.
    node.translation = {-a.pivot.x, -a.pivot.y, -a.pivot.z};
    model.nodes.push_back(node);
    tinygltf::Node head;
    head.name = "head";
    head.translation = {a.pivot.x, a.pivot.y, a.pivot.z};
    const glm::quat q = glm::normalize(a.rotationsPerFrame.front());
    head.rotation = {q.x, q.y, q.z, q.w};
    head.children = {0};
    model.nodes.push_back(head);
    scene.nodes.push_back(1);
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  if (!options.animation.weightsPerFrame.empty()) addAnimation(model, options.animation, targets.size());

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true)) fail("tinygltf could not write the model");
  return out.str();
}

void writeGlb(const std::string& path, const face::FaceMesh& mesh, const ImageRGBA& texture,
              const std::vector<MorphTarget>& targets, const GlbOptions& options) {
  const std::string bytes = encodeGlb(mesh, texture, targets, options);
  io::writeFileAtomically(path, std::span(bytes.data(), bytes.size()));
}

}  // namespace facsimile::gltf
