// The built-in skin texture (face/skin_texture.h) on the test face: the same bytes
// every time, brows darker than the forehead, lips redder than the cheeks, and enough
// fine detail on the cheeks for the optical flow to follow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "core/error.h"

#include "cpu/fit_test_face.h"
#include "face/skin_texture.h"

namespace facsimile::face {
namespace {

using facsimile::testing::testFace;

constexpr int kSize = 256;

// The texel under a point given in face units (the test face's uvs are its grid).
glm::ivec2 texel(glm::vec2 p) {
  const float u = (p.x - testing::kGridLeft) / (testing::kGridStep * (testing::kGridColumns - 1));
  const float v = 1.0f - (p.y - testing::kGridBottom) / (testing::kGridStep * (testing::kGridRows - 1));
  return {static_cast<int>(u * kSize), static_cast<int>(v * kSize)};
}

// Mean R, G, B over a (2r+1)² window.
glm::dvec3 mean(const ImageRGBA& image, glm::ivec2 c, int r) {
  glm::dvec3 sum(0.0);
  for (int y = c.y - r; y <= c.y + r; ++y)
    for (int x = c.x - r; x <= c.x + r; ++x) sum += glm::dvec3(image.at(x, y)[0], image.at(x, y)[1], image.at(x, y)[2]);
  return sum / double((2 * r + 1) * (2 * r + 1));
}

double luma(const glm::dvec3& c) { return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b; }
double redness(const glm::dvec3& c) { return c.r / (0.5 * (c.g + c.b)); }

TEST(FitSkinTexture, IsDeterministic) {
  const FaceMesh mesh = testFace();
  const ImageRGBA a = generateSkinTexture(mesh, kSize), b = generateSkinTexture(mesh, kSize);
  EXPECT_EQ(a.width, kSize);
  EXPECT_EQ(a.height, kSize);
  EXPECT_EQ(a.data, b.data);
  EXPECT_THROW((void)generateSkinTexture(mesh, 4), Error);
}

TEST(FitSkinTexture, FeaturesWhereTheMeshSaysAndSkinInBetween) {
  const FaceMesh mesh = testFace();
  const ImageRGBA t = generateSkinTexture(mesh, kSize);
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    const glm::vec2 brow(mesh.point("brow_" + s + "_middle"));
    const double browLuma = luma(mean(t, texel(brow), 1)), foreheadLuma = luma(mean(t, texel(brow + glm::vec2(0, 0.2f)), 2));
    std::printf("brow %s: luma %.1f, forehead %.1f\n", side, browLuma, foreheadLuma);
    EXPECT_LT(browLuma, 0.6 * foreheadLuma);
    const glm::vec2 cheek = 0.5f * (glm::vec2(mesh.point("eye_" + s + "_bottom")) + glm::vec2(mesh.point("mouth_" + s + "_corner"))) +
                            0.3f * (glm::vec2(mesh.point("eye_" + s + "_outer")) - glm::vec2(mesh.point("eye_" + s + "_inner")));
    const glm::dvec3 cheekColour = mean(t, texel(cheek), 3);
    const glm::vec2 upperLip = 0.5f * (glm::vec2(mesh.point("upper_lip_outer")) + glm::vec2(mesh.point("upper_lip_inner")));
    const glm::vec2 lowerLip = 0.5f * (glm::vec2(mesh.point("lower_lip_outer")) + glm::vec2(mesh.point("lower_lip_inner")));
    for (const glm::vec2& lip : {upperLip, lowerLip}) {
      const glm::dvec3 lipColour = mean(t, texel(lip), 1);
      std::printf("lip redness %.2f vs %s cheek %.2f\n", redness(lipColour), side, redness(cheekColour));
      EXPECT_GT(redness(lipColour), 1.25 * redness(cheekColour));
    }
    // The eye's opening is lighter than the lash line above it (the white shows).
    const glm::vec2 inner(mesh.point("eye_" + s + "_inner")), outer(mesh.point("eye_" + s + "_outer"));
    const glm::vec2 white = inner + 0.15f * (outer - inner);
    EXPECT_GT(luma(mean(t, texel(white), 0)), 180.0) << side;
  }
  // The nostrils are dark, the nose's tip is not.
  const glm::vec2 nostril = glm::vec2(mesh.point("nose_left_wing")) + 0.55f * (glm::vec2(mesh.point("nose_base")) - glm::vec2(mesh.point("nose_left_wing"))) +
                            glm::vec2(0, 0.12f * glm::distance(glm::vec2(mesh.point("nose_left_wing")), glm::vec2(mesh.point("nose_base"))));
  EXPECT_LT(luma(mean(t, texel(nostril), 0)), 0.7 * luma(mean(t, texel(mesh.point("nose_tip")), 1)));
}

// Band-pass energy: the RMS of the difference of two box blurs (3×3 minus 9×9) of
// the luma over each cheek, in grey levels. The flow's band-pass (DESIGN §1, σ = 1
// px) needs contrast at this scale; flat skin would give ~0.
TEST(FitSkinTexture, CheeksCarryFineDetail) {
  const FaceMesh mesh = testFace();
  const ImageRGBA t = generateSkinTexture(mesh, 512);
  auto lumaAt = [&](int x, int y) { const uint8_t* p = t.at(x, y); return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; };
  auto box = [&](int x, int y, int r) {
    double s = 0;
    for (int j = -r; j <= r; ++j)
      for (int i = -r; i <= r; ++i) s += lumaAt(x + i, y + j);
    return s / ((2 * r + 1) * (2 * r + 1));
  };
  for (float side : {-1.0f, 1.0f}) {
    const glm::vec2 cheek(0.45f * side, -0.2f);
    const float u = (cheek.x - testing::kGridLeft) / (testing::kGridStep * (testing::kGridColumns - 1));
    const float v = 1.0f - (cheek.y - testing::kGridBottom) / (testing::kGridStep * (testing::kGridRows - 1));
    const int cx = int(u * 512), cy = int(v * 512);
    double energy = 0;
    int n = 0;
    for (int y = cy - 16; y <= cy + 16; ++y)
      for (int x = cx - 16; x <= cx + 16; ++x, ++n) energy += std::pow(box(x, y, 1) - box(x, y, 4), 2);
    const double rms = std::sqrt(energy / n);
    std::printf("cheek %+.0f: band-pass RMS %.2f grey levels\n", side, rms);
    EXPECT_GT(rms, 1.5);
    EXPECT_LT(rms, 12.0);  // detail, not noise that would swamp the features
  }
}

}  // namespace
}  // namespace facsimile::face

#include "face/generic_face.h"
#include "io/color_image.h"

namespace facsimile::face {
namespace {

// On the real generic face, sampled through its own uvs; FACSIMILE_SKIN_PNG=path
// writes the texture to look at.
TEST(FitSkinTexture, GenericFace) {
  const FaceMesh mesh = buildGenericFace();
  const ImageRGBA t = generateSkinTexture(mesh, 512);
  if (const char* path = std::getenv("FACSIMILE_SKIN_PNG")) io::saveColor(path, t);
  auto sample = [&](std::string_view name, glm::vec2 offset = {0, 0}) {
    const glm::vec2 uv = mesh.uvs[mesh.vertex(name)] + offset;
    return mean(t, {int(uv.x * 512), int(uv.y * 512)}, 1);
  };
  EXPECT_LT(luma(sample("brow_left_middle")), 0.6 * luma(sample("brow_left_middle", {0, -0.08f})));
  EXPECT_GT(redness(0.5 * (sample("upper_lip_outer", {0, 0.01f}) + sample("lower_lip_outer", {0, -0.01f}))),
            1.25 * redness(sample("nose_tip", {0.15f, 0.05f})));
}

}  // namespace
}  // namespace facsimile::face
