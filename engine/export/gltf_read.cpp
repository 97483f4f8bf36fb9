#include "export/gltf_read.h"

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"
#include "io/color_image.h"
#include "io/input_file.h"

namespace facsimile::gltf {

namespace {

class Reader {
 public:
  Reader(const tinygltf::Model& model, const std::string& path) : model_(model), path_(path) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError("'" + path_ + "': " + what); }

  // The accessor's elements as floats, `width` components each (FLOAT only), every one
  // finite: a NaN vertex rendered a blank face with exit 0.
  std::vector<float> floats(int index, int width) const {
    const tinygltf::Accessor& a = accessor(index);
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) fail("accessor " + std::to_string(index) + " is not float");
    if (tinygltf::GetNumComponentsInType(a.type) != width) fail("accessor " + std::to_string(index) + " has the wrong type");
    checkBounds(a, sizeof(float) * width);  // before allocating: the count is the file's word
    std::vector<float> out(a.count * width);
    copy(a, out.data(), sizeof(float) * width);
    for (size_t i = 0; i < out.size(); ++i)
      if (!std::isfinite(out[i]))
        fail("accessor " + std::to_string(index) + " element " + std::to_string(i / width) +
             " is not a finite number");
    return out;
  }

  std::vector<uint32_t> indices(int index) const {
    const tinygltf::Accessor& a = accessor(index);
    const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
    if (a.type != TINYGLTF_TYPE_SCALAR || (size != 1 && size != 2 && size != 4)) fail("the indices are not unsigned integers");
    checkBounds(a, static_cast<size_t>(size));
    std::vector<uint32_t> out(a.count);
    std::vector<unsigned char> raw(a.count * size);
    copy(a, raw.data(), size);
    for (size_t i = 0; i < a.count; ++i) {
      if (size == 1) out[i] = raw[i];
      else if (size == 2) out[i] = uint16_t(raw[2 * i] | (raw[2 * i + 1] << 8));
      else std::memcpy(&out[i], &raw[4 * i], 4);
    }
    return out;
  }

  std::vector<glm::vec3> vec3s(int index) const {
    const std::vector<float> f = floats(index, 3);
    std::vector<glm::vec3> out(f.size() / 3);
    if (!f.empty()) std::memcpy(out.data(), f.data(), f.size() * sizeof(float));
    return out;
  }

 private:
  const tinygltf::Accessor& accessor(int index) const {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size())) fail("accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = model_.accessors[index];
    if (a.bufferView < 0 || a.bufferView >= static_cast<int>(model_.bufferViews.size()) || a.sparse.isSparse)
      fail("accessor " + std::to_string(index) + " has no plain buffer view");
    return a;
  }

  // That count elements of `elementSize` bytes, at the view's stride, lie inside the
  // buffer — in arithmetic that cannot overflow, whatever count the file claims.
  void checkBounds(const tinygltf::Accessor& a, size_t elementSize) const {
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size())) fail("a buffer view names no buffer");
    const size_t bytes = model_.buffers[view.buffer].data.size();
    const size_t stride = view.byteStride ? view.byteStride : elementSize;
    const size_t start = view.byteOffset + a.byteOffset;
    if (a.count == 0) return;
    if (start > bytes || elementSize > bytes - start || (a.count - 1) > (bytes - start - elementSize) / stride)
      fail("an accessor runs past its buffer");
  }

  // Copies count elements of `elementSize` bytes, honouring the view's stride.
  void copy(const tinygltf::Accessor& a, void* out, size_t elementSize) const {
    checkBounds(a, elementSize);
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
    const size_t stride = view.byteStride ? view.byteStride : elementSize;
    const size_t start = view.byteOffset + a.byteOffset;
    for (size_t i = 0; i < a.count; ++i)
      std::memcpy(static_cast<unsigned char*>(out) + i * elementSize, data.data() + start + i * stride, elementSize);
  }

  const tinygltf::Model& model_;
  std::string path_;
};

// tinygltf's image loader, instead of its own (stb_image): tinygltf hands a loader
// the bytes its bufferView names without checking that they lie inside the buffer,
// and stb_image read past them (the glb fuzz target's finding, kept in
// tests/fuzz/findings/glb/). Here the range is checked against the model being read
// (its buffers and views are read before its images), and the picture decoded as
// every other input image is (io::decodeColor), into 8-bit RGBA.
bool loadImage(tinygltf::Image* image, int index, std::string* err, std::string*, int, int, const unsigned char* bytes,
               int size, void* model) {
  const auto& m = *static_cast<const tinygltf::Model*>(model);
  const std::string name = "image " + std::to_string(index);
  auto refuse = [&](const std::string& why) {
    if (err) *err += name + ": " + why;
    return false;
  };
  if (size <= 0) return refuse("holds no bytes");
  if (image->bufferView >= 0) {
    // tinygltf found the view and its buffer (it refuses the file otherwise).
    const tinygltf::BufferView& view = m.bufferViews.at(static_cast<size_t>(image->bufferView));
    const size_t length = m.buffers.at(static_cast<size_t>(view.buffer)).data.size();
    if (view.byteOffset > length || view.byteLength > length - view.byteOffset)
      return refuse("its bufferView reaches beyond its buffer");
  }
  try {
    const ImageRGBA rgba = io::decodeColor({reinterpret_cast<const char*>(bytes), static_cast<size_t>(size)}, name);
    image->width = rgba.width;
    image->height = rgba.height;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.assign(rgba.data.begin(), rgba.data.end());
  } catch (const InputError& e) {
    if (err) *err += e.what();
    return false;
  }
  return true;
}

// The texture as loadImage decoded it (every image with data went through it): 8-bit
// RGBA; empty for an image tinygltf found no data for.
ImageRGBA toRgba(const tinygltf::Image& image) {
  if (image.bits != 8 || image.component != 4 || image.width <= 0 || image.height <= 0 ||
      image.image.size() != static_cast<size_t>(image.width) * image.height * 4)
    return {};
  ImageRGBA out;
  out.width = image.width;
  out.height = image.height;
  out.data = image.image;
  return out;
}

// Parts and feature points are taken only when they are valid for this mesh (a part
// code we know, a vertex that exists): a file's extras are not trusted further.
// A tinygltf value as JSON: the extras of files written before they were one JSON text.
nlohmann::json toJson(const tinygltf::Value& v) {
  if (v.IsBool()) return v.Get<bool>();
  if (v.IsInt()) return v.Get<int>();
  if (v.IsNumber()) return v.GetNumberAsDouble();
  if (v.IsString()) return v.Get<std::string>();
  if (v.IsArray()) {
    nlohmann::json out = nlohmann::json::array();
    for (size_t i = 0; i < v.ArrayLen(); ++i) out.push_back(toJson(v.Get(int(i))));
    return out;
  }
  if (v.IsObject()) {
    nlohmann::json out = nlohmann::json::object();
    for (const std::string& key : v.Keys()) out[key] = toJson(v.Get(key));
    return out;
  }
  return nullptr;
}

// The target names and our extras; returns why the face's parts are missing, or
// empty when they are there.
std::string readExtras(const tinygltf::Value& extras, face::FaceMesh& mesh, std::vector<MorphTarget>& targets,
                       const Reader& reader) {
  if (!extras.IsObject()) return "the mesh has no extras";
  const tinygltf::Value& names = extras.Get("targetNames");
  if (names.IsArray())
    for (size_t i = 0; i < names.ArrayLen() && i < targets.size(); ++i)
      if (names.Get(int(i)).IsString()) targets[i].name = names.Get(int(i)).Get<std::string>();
  const tinygltf::Value& stored = extras.Get("facsimile");
  // One JSON text (what facsimile writes, and what Blender keeps), or an object (what
  // it wrote before; Blender turns one into Python's own text of it, which is no JSON).
  nlohmann::json ours;
  if (stored.IsString()) {
    ours = nlohmann::json::parse(stored.Get<std::string>(), nullptr, /*allow_exceptions=*/false);
    if (ours.is_discarded()) return "its extras.facsimile is text but no JSON (an older file re-exported by Blender?)";
  } else if (stored.IsObject()) {
    ours = toJson(stored);
  } else {
    return "its mesh has no extras.facsimile (not written by facsimile)";
  }
  const nlohmann::json& parts = ours.contains("parts") ? ours["parts"] : nlohmann::json();
  if (!parts.is_array() || parts.size() != mesh.vertexCount())
    return "its extras.facsimile has no part for each of its " + std::to_string(mesh.vertexCount()) + " vertices";
  for (size_t i = 0; i < parts.size(); ++i) {
    const int code = parts[i].is_number_integer() ? parts[i].get<int>() : -1;
    if (code < 0 || code > static_cast<int>(face::Part::Nose)) reader.fail("extras: unknown part code at vertex " + std::to_string(i));
    mesh.parts[i] = static_cast<face::Part>(code);
  }
  if (ours.contains("features") && ours["features"].is_array())
    for (const nlohmann::json& f : ours["features"]) {
      if (!f.is_array() || f.size() != 2 || !f[0].is_string() || !f[1].is_number_integer()) continue;
      const long long vertex = f[1].get<long long>();
      if (vertex < 0 || static_cast<size_t>(vertex) >= mesh.vertexCount())
        reader.fail("extras: feature point '" + f[0].get<std::string>() + "' names vertex " + std::to_string(vertex) +
                    " of " + std::to_string(mesh.vertexCount()));
      mesh.features.push_back({f[0].get<std::string>(), static_cast<uint32_t>(vertex)});
    }
  return "";
}

}  // namespace

GlbFace readGlb(const std::string& path) { return parseGlb(io::readInputFile(path, "a .glb file"), path); }

GlbFace parseGlb(const std::string& bytes, const std::string& name) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(loadImage, &model);
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size()), ""))
    throw InputError("'" + name + "': not a glTF binary tinygltf can read (" + err + ")");
  const Reader r(model, name);
  if (model.meshes.size() != 1 || model.meshes[0].primitives.size() != 1) r.fail("expected one mesh with one primitive");
  const tinygltf::Mesh& m = model.meshes[0];
  const tinygltf::Primitive& p = m.primitives[0];
  if (p.mode != TINYGLTF_MODE_TRIANGLES) r.fail("the mesh is not made of triangles");
  auto attribute = [&](const std::map<std::string, int>& attributes, const std::string& name) {
    const auto it = attributes.find(name);
    if (it == attributes.end()) r.fail("the mesh has no " + name);
    return it->second;
  };

  GlbFace face;
  face.mesh.positions = r.vec3s(attribute(p.attributes, "POSITION"));
  const size_t n = face.mesh.vertexCount();
  if (n == 0) r.fail("the mesh has no vertices");
  const std::vector<float> uv = r.floats(attribute(p.attributes, "TEXCOORD_0"), 2);
  if (uv.size() != 2 * n) r.fail("TEXCOORD_0 and POSITION differ in length");
  face.mesh.uvs.resize(n);
  std::memcpy(face.mesh.uvs.data(), uv.data(), uv.size() * sizeof(float));
  if (p.attributes.count("NORMAL")) face.normals = r.vec3s(p.attributes.at("NORMAL"));
  if (p.indices < 0) r.fail("the mesh has no indices");
  face.mesh.indices = r.indices(p.indices);
  for (uint32_t i : face.mesh.indices)
    if (i >= n) r.fail("a triangle index is beyond the vertices");
  face.mesh.parts.assign(n, face::Part::Skin);

  for (size_t t = 0; t < p.targets.size(); ++t) {
    MorphTarget target{"target_" + std::to_string(t), r.vec3s(attribute(p.targets[t], "POSITION"))};
    if (target.positions.size() != n) r.fail("morph target " + std::to_string(t) + " differs in length from POSITION");
    face.targets.push_back(std::move(target));
  }
  face.partsMissing = readExtras(m.extras, face.mesh, face.targets, r);
  for (double w : m.weights) face.weights.push_back(static_cast<float>(w));

  if (p.material >= 0 && p.material < static_cast<int>(model.materials.size())) {
    const int t = model.materials[p.material].pbrMetallicRoughness.baseColorTexture.index;
    if (t >= 0 && t < static_cast<int>(model.textures.size())) {
      const int source = model.textures[t].source;
      if (source >= 0 && source < static_cast<int>(model.images.size())) face.texture = toRgba(model.images[source]);
    }
  }

  for (const tinygltf::Animation& a : model.animations)
    for (const tinygltf::AnimationChannel& c : a.channels) {
      if (c.target_path != "weights" || c.sampler < 0 || c.sampler >= static_cast<int>(a.samplers.size())) continue;
      const std::vector<float> times = r.floats(a.samplers[c.sampler].input, 1);
      const std::vector<float> values = r.floats(a.samplers[c.sampler].output, 1);
      const size_t width = face.targets.size();
      if (times.empty() || width == 0 || values.size() != times.size() * width) r.fail("the weight animation's sizes do not match");
      face.animation.name = a.name;
      face.animation.fps = times.size() > 1 ? (times.size() - 1) / double(times.back() - times.front()) : 0.0;
      for (size_t f = 0; f < times.size(); ++f)
        face.animation.weightsPerFrame.emplace_back(values.begin() + f * width, values.begin() + (f + 1) * width);
      return face;
    }
  return face;
}

}  // namespace facsimile::gltf
