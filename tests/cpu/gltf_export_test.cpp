// The .glb export (engine/export/gltf_export.h) read back with tinygltf through
// export/gltf_read.h: vertex and target counts, target names in extras.targetNames,
// the texture at its size and pixels, morph deltas equal to the basis, weights, the
// weight animation, the face's parts and feature points; and failed writes.
#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "core/error.h"
#include "cpu/fit_test_face.h"
#include "export/gltf_export.h"
#include "export/gltf_read.h"

namespace facsimile::gltf {
namespace {

using facsimile::testing::testFace;
namespace fs = std::filesystem;

std::vector<MorphTarget> randomTargets(size_t vertices, const std::vector<std::string>& names) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  std::vector<MorphTarget> targets;
  for (const std::string& name : names) {
    MorphTarget t{name, std::vector<glm::vec3>(vertices)};
    for (glm::vec3& d : t.positions) d = {u(rng), u(rng), u(rng)};
    targets.push_back(std::move(t));
  }
  return targets;
}

ImageRGBA gradient(int w, int h) {
  ImageRGBA image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = image.at(x, y);
      p[0] = uint8_t(x * 255 / (w - 1)), p[1] = uint8_t(y * 255 / (h - 1)), p[2] = uint8_t((x * y) % 256), p[3] = 255;
    }
  return image;
}

struct Scratch {
  fs::path dir = fs::path(::testing::TempDir()) / ("gltf_export_test_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

TEST(GltfExport, RoundTripsMeshTextureTargetsAndAnimation) {
  Scratch scratch;
  const face::FaceMesh mesh = testFace();
  const ImageRGBA texture = gradient(96, 64);
  const std::vector<MorphTarget> targets = randomTargets(mesh.vertexCount(), {"AU01", "AU12", "AU12_L", "AU12_R"});
  GlbOptions options;
  options.weights = {0.0f, 0.5f, 0.25f, 0.0f};
  options.animation.fps = 25.0;
  options.animation.weightsPerFrame = {{0, 0, 0, 0}, {0.1f, 0.2f, 0.3f, 0.4f}, {1, 0.5f, 0, 0.25f}};
  const std::string path = (scratch.dir / "face.glb").string();
  writeGlb(path, mesh, texture, targets, options);

  // The GLB container: magic "glTF", version 2.
  std::ifstream in(path, std::ios::binary);
  char header[8] = {};
  in.read(header, 8);
  EXPECT_EQ(std::string(header, 4), "glTF");
  EXPECT_EQ(header[4], 2);

  const GlbFace face = readGlb(path);
  EXPECT_EQ(face.mesh.vertexCount(), mesh.vertexCount());
  EXPECT_EQ(face.mesh.positions, mesh.positions);
  EXPECT_EQ(face.mesh.uvs, mesh.uvs);
  EXPECT_EQ(face.mesh.indices, mesh.indices);
  EXPECT_EQ(face.mesh.parts, mesh.parts);
  ASSERT_EQ(face.mesh.features.size(), mesh.features.size());
  for (size_t i = 0; i < mesh.features.size(); ++i) {
    EXPECT_EQ(face.mesh.features[i].name, mesh.features[i].name);
    EXPECT_EQ(face.mesh.features[i].vertex, mesh.features[i].vertex);
  }
  ASSERT_EQ(face.normals.size(), mesh.vertexCount());
  EXPECT_NEAR(glm::length(face.normals[mesh.vertex("nose_tip")]), 1.0f, 1e-5f);
  EXPECT_GT(face.normals[mesh.vertex("nose_tip")].z, 0.8f);  // the front faces +z (the tip is on the bump's slope)

  ASSERT_EQ(face.targets.size(), targets.size());
  for (size_t t = 0; t < targets.size(); ++t) {
    EXPECT_EQ(face.targets[t].name, targets[t].name);
    EXPECT_EQ(face.targets[t].positions, targets[t].positions) << targets[t].name;  // bit for bit
  }
  EXPECT_EQ(face.weights, options.weights);
  ASSERT_EQ(face.texture.width, 96);
  ASSERT_EQ(face.texture.height, 64);
  EXPECT_EQ(face.texture.data, texture.data);  // PNG is lossless
  ASSERT_EQ(face.animation.weightsPerFrame.size(), 3u);
  EXPECT_EQ(face.animation.weightsPerFrame[1], options.animation.weightsPerFrame[1]);
  EXPECT_NEAR(face.animation.fps, 25.0, 1e-4);
}

// What Blender and three.js read, straight from tinygltf: extras.targetNames on the
// mesh, one target per name, the image in a buffer view as PNG, the material's
// base-colour texture, min/max on every POSITION accessor, the weights channel.
TEST(GltfExport, FollowsTheConventionsViewersRead) {
  const face::FaceMesh mesh = testFace();
  const std::string bytes = encodeGlb(mesh, gradient(32, 32), randomTargets(mesh.vertexCount(), {"AU01", "AU02"}),
                                      GlbOptions{"face", {}, {"expression", 10.0, {{0, 0}, {1, 1}}}});
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                          static_cast<unsigned int>(bytes.size())))
      << err;
  EXPECT_TRUE(warn.empty()) << warn;
  ASSERT_EQ(model.meshes.size(), 1u);
  const tinygltf::Value& names = model.meshes[0].extras.Get("targetNames");
  ASSERT_TRUE(names.IsArray());
  ASSERT_EQ(names.ArrayLen(), 2u);
  EXPECT_EQ(names.Get(1).Get<std::string>(), "AU02");
  const tinygltf::Primitive& p = model.meshes[0].primitives[0];
  ASSERT_EQ(p.targets.size(), 2u);
  EXPECT_EQ(p.targets[0].count("NORMAL"), 1u);
  EXPECT_EQ(model.meshes[0].weights, std::vector<double>({0.0, 0.0}));
  for (int a : {p.attributes.at("POSITION"), p.targets[0].at("POSITION"), p.targets[1].at("POSITION")}) {
    EXPECT_EQ(model.accessors[a].minValues.size(), 3u);
    EXPECT_EQ(model.accessors[a].maxValues.size(), 3u);
  }
  ASSERT_EQ(model.images.size(), 1u);
  EXPECT_EQ(model.images[0].mimeType, "image/png");
  EXPECT_GE(model.images[0].bufferView, 0);
  EXPECT_EQ(model.materials[p.material].pbrMetallicRoughness.baseColorTexture.index, 0);
  ASSERT_EQ(model.animations.size(), 1u);
  EXPECT_EQ(model.animations[0].channels[0].target_path, "weights");
}

TEST(GltfExport, RefusesInconsistentInput) {
  const face::FaceMesh mesh = testFace();
  const ImageRGBA texture = gradient(8, 8);
  std::vector<MorphTarget> shortTarget = randomTargets(mesh.vertexCount() - 1, {"AU01"});
  EXPECT_THROW((void)encodeGlb(mesh, texture, shortTarget), Error);
  EXPECT_THROW((void)encodeGlb(mesh, texture, randomTargets(mesh.vertexCount(), {"AU01", "AU01"})), Error);
  EXPECT_THROW((void)encodeGlb(mesh, texture, randomTargets(mesh.vertexCount(), {"AU01"}), GlbOptions{"face", {1, 2}, {}}), Error);
  EXPECT_THROW((void)encodeGlb(mesh, ImageRGBA(), {}), Error);
  GlbOptions badFrame;
  badFrame.animation.weightsPerFrame = {{0.0f, 1.0f}};
  EXPECT_THROW((void)encodeGlb(mesh, texture, randomTargets(mesh.vertexCount(), {"AU01"}), badFrame), Error);
}

// Blender imports a glTF's extras as custom properties and exports them back: a value
// it cannot store (a dictionary holding lists of mixed pairs) as its Python text,
// which is no JSON; a text as it was (issue 21: the face's parts were silently lost).
// Our extras are one JSON text, and survive that; a file whose extras did not is read
// all skin, saying so.
void asBlenderWould(const std::string& path, bool oldObjectExtras) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
  tinygltf::Value::Object extras = model.meshes[0].extras.Get<tinygltf::Value::Object>();
  std::string text = extras.at("facsimile").IsString() ? extras.at("facsimile").Get<std::string>() : "";
  if (oldObjectExtras) {
    // The extras as facsimile wrote them before: an object, which Blender turns into
    // Python's text of it (single quotes).
    std::replace(text.begin(), text.end(), '"', '\'');
    extras["facsimile"] = tinygltf::Value(text);
  }
  model.meshes[0].extras = tinygltf::Value(extras);
  ASSERT_TRUE(loader.WriteGltfSceneToFile(&model, path, true, true, false, true));
}

TEST(GltfRead, TheExtrasSurviveABlenderRoundTrip) {
  Scratch scratch;
  const face::FaceMesh mesh = testFace();
  const std::string path = (scratch.dir / "blender.glb").string();
  writeGlb(path, mesh, gradient(16, 16), randomTargets(mesh.vertexCount(), {"AU01", "AU12"}), {});
  asBlenderWould(path, false);
  const GlbFace face = readGlb(path);
  EXPECT_EQ(face.partsMissing, "");
  EXPECT_EQ(face.mesh.parts, mesh.parts);
  ASSERT_EQ(face.mesh.features.size(), mesh.features.size());
  EXPECT_EQ(face.mesh.features.front().name, mesh.features.front().name);
  EXPECT_EQ(face.targets[1].name, "AU12");

  asBlenderWould(path, true);
  const GlbFace lost = readGlb(path);
  EXPECT_NE(lost.partsMissing.find("no JSON"), std::string::npos) << lost.partsMissing;
  EXPECT_TRUE(std::all_of(lost.mesh.parts.begin(), lost.mesh.parts.end(),
                          [](face::Part p) { return p == face::Part::Skin; }));
}

// A vertex that is not a number is refused where the file is read, naming the file
// (issue 21: a NaN vertex rendered a blank face with exit 0).
TEST(GltfRead, RefusesAVertexThatIsNotANumber) {
  Scratch scratch;
  const std::string path = (scratch.dir / "nan.glb").string();
  writeGlb(path, testFace(), gradient(8, 8), {}, {});  // the writer refuses a NaN itself
  // Vertex 3's y in the binary chunk (after the 12-byte header, the JSON chunk and the
  // binary chunk's own 8-byte header) made a NaN.
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
  const tinygltf::Accessor& positions = model.accessors.at(model.meshes[0].primitives[0].attributes.at("POSITION"));
  const tinygltf::BufferView& view = model.bufferViews.at(positions.bufferView);
  std::fstream file(path, std::ios::binary | std::ios::in | std::ios::out);
  uint32_t jsonLength = 0;
  file.seekg(12);
  file.read(reinterpret_cast<char*>(&jsonLength), 4);
  const size_t stride = view.byteStride ? view.byteStride : 12;
  file.seekp(static_cast<std::streamoff>(12 + 8 + jsonLength + 8 + view.byteOffset + positions.byteOffset + 3 * stride + 4));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  file.write(reinterpret_cast<const char*>(&nan), 4);
  file.close();
  try {
    (void)readGlb(path);
    FAIL() << "a NaN vertex was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.glb"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a finite number"), std::string::npos) << e.what();
  }
}

// A texture whose bufferView reaches past its buffer: tinygltf handed those bytes to
// stb_image unchecked, which read past the buffer (the glb fuzz target's finding).
TEST(GltfRead, RefusesATextureBeyondItsBuffer) {
  Scratch scratch;
  const std::string path = (scratch.dir / "texture.glb").string();
  writeGlb(path, testFace(), gradient(8, 8), {}, {});
  EXPECT_EQ(readGlb(path).texture.width, 8) << "the texture is read through the project's decoder";
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
  ASSERT_EQ(model.images.size(), 1u);
  tinygltf::BufferView& view = model.bufferViews.at(model.images[0].bufferView);
  view.byteLength = model.buffers.at(view.buffer).data.size() - view.byteOffset + 64;
  ASSERT_TRUE(loader.WriteGltfSceneToFile(&model, path, true, true, false, true));
  try {
    (void)readGlb(path);
    FAIL() << "a texture past its buffer was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("texture.glb"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("image 0: its bufferView reaches beyond its buffer"), std::string::npos)
        << e.what();
  }
}

TEST(GltfExport, AFailedWriteLeavesNoFile) {
  Scratch scratch;
  const face::FaceMesh mesh = testFace();
  const std::string path = (scratch.dir / "missing-folder" / "face.glb").string();
  try {
    writeGlb(path, mesh, gradient(8, 8), {});
    ADD_FAILURE() << "wrote into a folder that does not exist";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(scratch.dir));
  EXPECT_THROW((void)readGlb((scratch.dir / "none.glb").string()), InputError);
  std::ofstream(scratch.dir / "text.glb") << "not a glb";
  EXPECT_THROW((void)readGlb((scratch.dir / "text.glb").string()), InputError);
}

}  // namespace
}  // namespace facsimile::gltf
