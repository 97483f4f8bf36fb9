// The offscreen renderer on lavapipe: goldens of a procedural face in the three modes
// and two camera angles, the properties behind them (lighting, culling, depth, texture
// orientation), size refusals before allocation, resource reuse and determinism.
// Goldens: tests/data/golden/; regenerate with FACSIMILE_UPDATE_GOLDEN=1 (see
// render_test_support.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <memory>
#include <vector>

#include "core/error.h"
#include "face/action_units.h"
#include "face/expressions.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "render/camera.h"
#include "face/mesh_normals.h"
#include "render/mesh_geometry.h"
#include "render/renderer.h"
#include "render_test_support.h"
#include "support/gpu_test.h"

namespace facsimile::testing {
namespace {

using render::Camera;
using render::Renderer;
using render::RenderMode;
using render::View;

// One renderer for the whole binary: lavapipe compiles its pipelines once.
class RenderTest : public GpuTest {
 protected:
  static void SetUpTestSuite() {
    if (!renderer_) renderer_ = std::make_unique<Renderer>(gpuContext());
  }
  static void TearDownTestSuite() { renderer_.reset(); }
  static Renderer& renderer() { return *renderer_; }

  static View frontView(RenderMode mode, const face::FaceMesh& mesh, int width = 256, int height = 256) {
    View view;
    view.mode = mode;
    view.width = width;
    view.height = height;
    view.camera = Camera::framing(mesh.positions, static_cast<float>(width) / height);
    return view;
  }

 private:
  static inline std::unique_ptr<Renderer> renderer_;
};

// A unit square facing +z (or, reversed, facing away) at depth z, all one Part.
face::FaceMesh square(float z, face::Part part, bool reversed = false, float half = 0.5f) {
  face::FaceMesh mesh;
  mesh.positions = {{-half, half, z}, {-half, -half, z}, {half, -half, z}, {half, half, z}};
  mesh.uvs = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  mesh.parts.assign(4, part);
  mesh.indices = reversed ? std::vector<uint32_t>{0, 2, 1, 0, 3, 2} : std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
  return mesh;
}

// Two meshes as one (the second's indices shifted).
face::FaceMesh join(face::FaceMesh a, const face::FaceMesh& b) {
  const auto offset = static_cast<uint32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.uvs.insert(a.uvs.end(), b.uvs.begin(), b.uvs.end());
  a.parts.insert(a.parts.end(), b.parts.begin(), b.parts.end());
  for (uint32_t i : b.indices) a.indices.push_back(i + offset);
  return a;
}

View squareView(RenderMode mode) {
  View view;
  view.mode = mode;
  view.width = view.height = 64;
  view.camera.distance = 4.0f;
  return view;
}

glm::vec3 pixel(const ImageRGBA& image, int x, int y) {
  const uint8_t* p = image.at(x, y);
  return {p[0], p[1], p[2]};
}

bool isBackground(const ImageRGBA& image, const glm::vec4& colour) {
  const glm::vec3 expected = glm::vec3(colour) * 255.0f;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (glm::length(pixel(image, x, y) - expected) > 1.5f) return false;
  return true;
}

// --- goldens -------------------------------------------------------------------

TEST_F(RenderTest, ProceduralFaceGoldenInEveryMode) {
  const face::FaceMesh mesh = bumpyFace();
  renderer().setMesh(mesh);
  renderer().setTexture(checkerTexture());
  for (RenderMode mode : {RenderMode::Wire, RenderMode::Flat, RenderMode::Textured}) {
    const ImageRGBA image = renderer().render(mesh.positions, frontView(mode, mesh));
    EXPECT_TRUE(matchesGolden(image, "bumpy_" + std::string(render::renderModeName(mode))));
  }
}

TEST_F(RenderTest, ProceduralFaceGoldenFromTwoAngles) {
  const face::FaceMesh mesh = bumpyFace();
  renderer().setMesh(mesh);
  renderer().setTexture(checkerTexture());
  View side = frontView(RenderMode::Flat, mesh, 320, 240);
  side.camera.orbit(50.0f, 20.0f);
  EXPECT_TRUE(matchesGolden(renderer().render(mesh.positions, side), "bumpy_flat_yaw50_pitch20"));
  View below = frontView(RenderMode::Textured, mesh, 240, 320);
  below.camera.orbit(-35.0f, -15.0f);
  EXPECT_TRUE(matchesGolden(renderer().render(mesh.positions, below), "bumpy_textured_yaw-35_pitch-15"));
}

TEST_F(RenderTest, DeformedPositionsAreDrawnNotTheNeutralOnes) {
  const face::FaceMesh mesh = bumpyFace();
  renderer().setMesh(mesh);
  std::vector<glm::vec3> moved = mesh.positions;
  for (glm::vec3& p : moved) p.x += 0.3f;  // the whole face to the viewer's right
  const View view = frontView(RenderMode::Flat, mesh, 128, 128);
  const ImageRGBA neutral = renderer().render(mesh.positions, view);
  const ImageRGBA shifted = renderer().render(moved, view);
  // The leftmost covered column moves right.
  auto leftmost = [&](const ImageRGBA& image) {
    for (int x = 0; x < image.width; ++x)
      for (int y = 0; y < image.height; ++y)
        if (glm::length(pixel(image, x, y) - glm::vec3(Renderer::kBackdrop) * 255.0f) > 2.0f) return x;
    return image.width;
  };
  EXPECT_GT(leftmost(shifted), leftmost(neutral) + 5);
}

// The generic face (engine/face) with its own skin texture. These goldens change
// whenever the generator does (face::kGenericFaceVersion): regenerate them then.
class GenericFaceRender : public RenderTest {
 protected:
  static const face::FaceMesh& mesh() { return face::genericFace(); }
  void SetUp() override {
    RenderTest::SetUp();
    renderer().setMesh(mesh());
    renderer().setTexture(face::generateSkinTexture(mesh(), 512));
  }
};

TEST_F(GenericFaceRender, GoldenInEveryMode) {
  for (RenderMode mode : {RenderMode::Wire, RenderMode::Flat, RenderMode::Textured}) {
    const ImageRGBA image = renderer().render(mesh().positions, frontView(mode, mesh(), 256, 320));
    EXPECT_TRUE(matchesGolden(image, "generic_" + std::string(render::renderModeName(mode))));
  }
}

TEST_F(GenericFaceRender, GoldenOfAnExpression) {
  // These goldens also change with the Action Unit basis (face/au_catalog.cpp).
  const auto happy = face::deform(mesh(), face::genericAuBasis(), face::expression("happiness"));
  EXPECT_TRUE(
      matchesGolden(renderer().render(happy, frontView(RenderMode::Flat, mesh(), 256, 320)), "generic_flat_happiness"));
  View turned = frontView(RenderMode::Textured, mesh(), 256, 320);
  turned.camera.orbit(25.0f, -10.0f);
  const auto surprised = face::deform(mesh(), face::genericAuBasis(), face::expression("surprise"));
  EXPECT_TRUE(matchesGolden(renderer().render(surprised, turned), "generic_textured_surprise_yaw25_pitch-10"));
}

TEST_F(GenericFaceRender, GoldenFromTwoAngles) {
  View left = frontView(RenderMode::Textured, mesh(), 256, 320);
  left.camera.orbit(-60.0f, 10.0f);
  EXPECT_TRUE(matchesGolden(renderer().render(mesh().positions, left), "generic_textured_yaw-60_pitch10"));
  View above = frontView(RenderMode::Wire, mesh(), 256, 320);
  above.camera.orbit(30.0f, 35.0f);
  EXPECT_TRUE(matchesGolden(renderer().render(mesh().positions, above), "generic_wire_yaw30_pitch35"));
}

// Not a pass/fail benchmark (the machine is shared): prints what a 512x512 textured
// frame of the generic face costs, rendered and read back (the target is 5 ms).
TEST_F(GenericFaceRender, TexturedFrame512IsTimed) {
  const View view = frontView(RenderMode::Textured, mesh(), 512, 512);
  ImageRGBA out;
  renderer().render(mesh().positions, view, out);
  std::vector<double> ms;
  for (int i = 0; i < 50; ++i) {
    const auto start = std::chrono::steady_clock::now();
    renderer().render(mesh().positions, view, out);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("512x512 textured render + readback of the generic face (%zu triangles): median %.2f ms, best %.2f ms\n",
              mesh().triangleCount(), ms[ms.size() / 2], ms.front());
  RecordProperty("median_ms", std::to_string(ms[ms.size() / 2]));
}

// --- properties ------------------------------------------------------------------

TEST_F(RenderTest, FrontFacingSquareIsLitAsLambertSays) {
  const face::FaceMesh mesh = square(0.0f, face::Part::Skin);
  renderer().setMesh(mesh);
  const View view = squareView(RenderMode::Flat);
  const ImageRGBA image = renderer().render(mesh.positions, view);
  const float diffuse = std::max(glm::dot(glm::vec3(0, 0, 1), view.camera.lightDirection()), 0.0f);
  const glm::vec3 skin(0.86f, 0.70f, 0.60f);  // face_flat.frag's skin
  const glm::vec3 expected = 255.0f * skin * (Renderer::kAmbient + (1.0f - Renderer::kAmbient) * diffuse);
  const glm::vec3 centre = pixel(image, 32, 32);
  EXPECT_LT(glm::length(centre - expected), 2.5f)
      << "centre " << centre.x << "," << centre.y << "," << centre.z << " expected " << expected.x << "," << expected.y
      << "," << expected.z;
  // The corners are outside the square (it spans ~0.25 of the frame at this distance).
  EXPECT_LT(glm::length(pixel(image, 1, 1) - glm::vec3(Renderer::kBackdrop) * 255.0f), 1.5f);
}

TEST_F(RenderTest, BackFacesAreCulledButTheirEdgesStillDrawn) {
  const face::FaceMesh mesh = square(0.0f, face::Part::Skin, /*reversed=*/true);
  renderer().setMesh(mesh);
  renderer().setTexture(checkerTexture(16, 2));
  EXPECT_TRUE(isBackground(renderer().render(mesh.positions, squareView(RenderMode::Flat)), Renderer::kBackdrop));
  EXPECT_TRUE(isBackground(renderer().render(mesh.positions, squareView(RenderMode::Textured)), Renderer::kBackdrop));
  EXPECT_FALSE(isBackground(renderer().render(mesh.positions, squareView(RenderMode::Wire)), Renderer::kPaper));
}

TEST_F(RenderTest, NearerSurfaceHidesFartherWhateverTheDrawingOrder) {
  const face::FaceMesh far = square(0.0f, face::Part::Skin, false, 0.6f);
  const face::FaceMesh near = square(0.3f, face::Part::MouthInterior, false, 0.3f);
  for (const face::FaceMesh& mesh : {join(far, near), join(near, far)}) {
    renderer().setMesh(mesh);
    const ImageRGBA image = renderer().render(mesh.positions, squareView(RenderMode::Flat));
    const glm::vec3 centre = pixel(image, 32, 32);
    EXPECT_LT(centre.x, 70.0f) << "the dark mouth interior in front should show at the centre";
    const glm::vec3 edge = pixel(image, 32, 14);  // inside the far square only
    EXPECT_GT(edge.x, 150.0f) << "skin should show outside the near square";
  }
}

TEST_F(RenderTest, WireframeHidesLinesBehindTheSurface) {
  // A big square in front of a small one: the small one's edges must not show, so the
  // pair draws exactly as the big square alone.
  const face::FaceMesh front = square(0.3f, face::Part::Skin, false, 0.6f);
  const face::FaceMesh back = square(0.0f, face::Part::Skin, false, 0.25f);
  const face::FaceMesh both = join(front, back);
  renderer().setMesh(both);
  const ImageRGBA hidden = renderer().render(both.positions, squareView(RenderMode::Wire));
  renderer().setMesh(front);
  const ImageRGBA frontAlone = renderer().render(front.positions, squareView(RenderMode::Wire));
  renderer().setMesh(back);
  const ImageRGBA backAlone = renderer().render(back.positions, squareView(RenderMode::Wire));
  EXPECT_FALSE(isBackground(backAlone, Renderer::kPaper));  // the small square has lines to hide
  EXPECT_EQ(hidden.data, frontAlone.data);
}

TEST_F(RenderTest, TextureIsSampledWithUvOriginAtTheTopLeft) {
  // Four flat quadrants: red top-left, green top-right, blue bottom-left, white bottom-right.
  ImageRGBA texture(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      uint8_t* p = texture.at(x, y);
      const bool right = x >= 4, bottom = y >= 4;
      p[0] = (!right && !bottom) || (right && bottom) ? 255 : 0;
      p[1] = (right && !bottom) || (right && bottom) ? 255 : 0;
      p[2] = (!right && bottom) || (right && bottom) ? 255 : 0;
    }
  const face::FaceMesh mesh = square(0.0f, face::Part::Skin, false, 0.8f);
  renderer().setMesh(mesh);
  renderer().setTexture(texture);
  const ImageRGBA image = renderer().render(mesh.positions, squareView(RenderMode::Textured));
  auto dominant = [&](int x, int y) {
    const glm::vec3 p = pixel(image, x, y);
    if (p.x > 100 && p.y > 100 && p.z > 100) return 'w';
    return p.x > p.y && p.x > p.z ? 'r' : p.y > p.z ? 'g' : 'b';
  };
  EXPECT_EQ(dominant(22, 22), 'r');
  EXPECT_EQ(dominant(42, 22), 'g');
  EXPECT_EQ(dominant(22, 42), 'b');
  EXPECT_EQ(dominant(42, 42), 'w');
}

// --- refusals, reuse -------------------------------------------------------------

TEST_F(RenderTest, SizesTheDeviceCannotRenderAreRefusedBeforeAllocating) {
  const face::FaceMesh mesh = square(0.0f, face::Part::Skin);
  renderer().setMesh(mesh);
  ImageRGBA out = renderer().render(mesh.positions, squareView(RenderMode::Flat));  // a 64x64 target now
  const VkImage target = renderer().target().colour().handle();
  const auto& limits = gpuContext().limits();
  const int beyond = static_cast<int>(std::min(limits.maxImageDimension2D, limits.maxFramebufferWidth)) + 1;
  struct Case {
    int width, height;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases = {
      {0, 512, {"0x512", "at least 1"}},
      {512, 0, {"512x0", "at least 1"}},
      {-4, 16, {"-4x16", "at least 1"}},
      {beyond, 16, {std::to_string(beyond) + "x16", std::to_string(beyond - 1), "max"}},
      {16, beyond, {"16x" + std::to_string(beyond), std::to_string(beyond - 1), "max"}},
      {6000, 6000, {"6000x6000", "36000000 pixels", std::to_string(render::kMaxRenderPixels)}},
  };
  for (const Case& c : cases) {
    View view = squareView(RenderMode::Flat);
    view.width = c.width;
    view.height = c.height;
    try {
      renderer().render(mesh.positions, view, out);
      ADD_FAILURE() << c.width << "x" << c.height << " was rendered";
    } catch (const InputError& e) {
      for (const std::string& m : c.mentions) EXPECT_NE(std::string(e.what()).find(m), std::string::npos) << e.what();
    }
    // Nothing was freed, allocated or written: the old target and image stand.
    EXPECT_EQ(renderer().target().colour().handle(), target);
    EXPECT_EQ(out.width, 64);
    EXPECT_EQ(out.height, 64);
  }
  EXPECT_THROW(render::checkRenderSize(gpuContext(), 0, 0), InputError);
  EXPECT_NO_THROW(render::checkRenderSize(gpuContext(), 1, 1));
}

TEST_F(RenderTest, FramesOfOneSizeReuseTheTargetAndRepeatExactly) {
  const face::FaceMesh mesh = bumpyFace();
  renderer().setMesh(mesh);
  renderer().setTexture(checkerTexture());
  const View view = frontView(RenderMode::Textured, mesh, 96, 80);
  ImageRGBA first = renderer().render(mesh.positions, view);
  const VkImage target = renderer().target().colour().handle();
  const uint8_t* storage = first.data.data();
  ImageRGBA again = first;
  renderer().render(mesh.positions, view, first);
  EXPECT_EQ(first.data.data(), storage) << "the output image's storage is reused";
  EXPECT_EQ(renderer().target().colour().handle(), target);
  EXPECT_EQ(first.data, again.data) << "lavapipe renders the same frame twice identically";
  renderer().setMesh(mesh);  // same topology again
  renderer().render(mesh.positions, view, first);
  EXPECT_EQ(renderer().target().colour().handle(), target);
  EXPECT_EQ(first.data, again.data);
}

TEST_F(RenderTest, MismatchedInputsAreRefused) {
  const face::FaceMesh mesh = bumpyFace(4, 4);
  renderer().setMesh(mesh);
  const std::vector<glm::vec3> tooFew(mesh.positions.begin(), mesh.positions.end() - 1);
  EXPECT_THROW((void)renderer().render(tooFew, squareView(RenderMode::Flat)), InputError);
  face::FaceMesh bad = mesh;
  bad.indices.back() = static_cast<uint32_t>(bad.positions.size());
  EXPECT_THROW(renderer().setMesh(bad), InputError);
  bad = mesh;
  bad.uvs.pop_back();
  EXPECT_THROW(renderer().setMesh(bad), InputError);
  bad = mesh;
  bad.indices.pop_back();
  EXPECT_THROW(renderer().setMesh(bad), InputError);
  EXPECT_THROW(renderer().setTexture(ImageRGBA()), InputError);
  Renderer fresh(gpuContext());  // shares the compiled pipelines
  EXPECT_THROW((void)fresh.render(mesh.positions, squareView(RenderMode::Flat)), Error) << "no mesh yet";
  fresh.setMesh(mesh);
  EXPECT_THROW((void)fresh.render(mesh.positions, squareView(RenderMode::Textured)), Error) << "no texture yet";
  EXPECT_NO_THROW((void)fresh.render(mesh.positions, squareView(RenderMode::Wire)));
  EXPECT_THROW(render::parseRenderMode("solid"), InputError);
  EXPECT_EQ(render::parseRenderMode("wire"), RenderMode::Wire);
}

// --- CPU parts -------------------------------------------------------------------

TEST(RenderGeometry, UniqueEdgesCountEachSharedEdgeOnce) {
  const std::vector<uint32_t> twoTriangles = {0, 1, 2, 0, 2, 3};
  EXPECT_EQ(render::uniqueEdges(twoTriangles), (std::vector<uint32_t>{0, 1, 0, 2, 0, 3, 1, 2, 2, 3}));
  const face::FaceMesh grid = bumpyFace(3, 2);
  // A c x r grid of split quads has c(r+1) + r(c+1) + c r edges.
  EXPECT_EQ(render::uniqueEdges(grid.indices).size(), 2u * (3 * 3 + 2 * 4 + 3 * 2));
}

TEST(RenderGeometry, VertexNormalsFollowTheSurface) {
  face::FaceMesh tilted = square(0.0f, face::Part::Skin);
  for (glm::vec3& p : tilted.positions) p.z = 0.5f * p.x;  // rises to the right: normal leans left
  std::vector<glm::vec3> normals(4);
  face::vertexNormals(tilted.positions, tilted.indices, normals);
  const glm::vec3 expected = glm::normalize(glm::vec3(-0.5f, 0.0f, 1.0f));
  for (const glm::vec3& n : normals) EXPECT_NEAR(glm::dot(n, expected), 1.0f, 1e-5f);
  std::vector<glm::vec3> lone(5);
  std::vector<glm::vec3> positions = tilted.positions;
  positions.emplace_back(9.0f, 9.0f, 9.0f);  // on no triangle
  face::vertexNormals(positions, tilted.indices, lone);
  EXPECT_EQ(lone[4], glm::vec3(0.0f, 0.0f, 1.0f));
}

TEST(RenderCamera, FramingKeepsEveryPointInTheFrameAtAnyAspect) {
  const face::FaceMesh mesh = bumpyFace();
  for (float aspect : {1.0f, 2.0f, 0.5f}) {
    Camera camera = Camera::framing(mesh.positions, aspect);
    for (const auto& [yaw, pitch] : {std::pair{0.0f, 0.0f}, {60.0f, 30.0f}, {-80.0f, -45.0f}}) {
      Camera c = camera;
      c.orbit(yaw, pitch);
      const glm::mat4 m = c.projection(aspect) * c.view();
      float extent = 0.0f;
      for (const glm::vec3& p : mesh.positions) {
        const glm::vec4 clip = m * glm::vec4(p, 1.0f);
        const glm::vec3 ndc = glm::vec3(clip) / clip.w;
        extent = std::max({extent, std::abs(ndc.x), std::abs(ndc.y)});
        EXPECT_GT(ndc.z, 0.0f);
        EXPECT_LT(ndc.z, 1.0f);
      }
      EXPECT_LE(extent, 1.0f) << "aspect " << aspect << " yaw " << yaw << " pitch " << pitch;
      EXPECT_GT(extent, 0.4f) << "the face should fill a good part of the frame";
    }
  }
}

TEST(RenderCamera, OrbitClampsPitchAndZoomKeepsADistance) {
  Camera camera;
  camera.orbit(30.0f, 200.0f);
  EXPECT_EQ(camera.pitch, Camera::kMaxPitch);
  EXPECT_EQ(camera.yaw, 30.0f);
  const glm::vec3 eye = camera.eye();
  EXPECT_GT(eye.y, 0.99f * camera.distance);  // almost overhead
  camera.zoom(1e9f);
  EXPECT_EQ(camera.distance, Camera::kMinDistance);
  Camera front;
  EXPECT_NEAR(front.eye().z, front.distance, 1e-5f);
  front.orbit(90.0f, 0.0f);
  EXPECT_NEAR(front.eye().x, front.distance, 1e-4f) << "positive yaw moves the camera towards +x";
}

}  // namespace
}  // namespace facsimile::testing
