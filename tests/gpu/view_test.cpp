// `facsimile view` as a child process under xvfb-run: it plays the built-in
// synthetic sequence with tracking, and its screenshot must show both the video
// panel and a rendered face (each textured, not one colour, not the background),
// the face panel exactly the headless render of what the controls say; the flow
// overlay must change the video panel. Without a display, or with a camera that is
// not there, it says so on one line and exits 1. (Labelled gpu: it renders and
// tracks on lavapipe.) The panels' rectangles come from the viewer's own layout.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/view/frame_composer.h"
#include "app/view/layout.h"
#include "face/action_units.h"
#include "face/expressions.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "render/renderer.h"
#include "render_test_support.h"
#include "support/gpu_test.h"
#include "synth/au_timeline.h"

namespace facsimile::testing {
namespace {

namespace fs = std::filesystem;
using app::view::Rect;

constexpr int kWidth = 1280, kHeight = 720;

// `facsimile view ARGS --size 1280x720` under a virtual X server, with the validation layer on.
ChildResult view(const fs::path& dir, const std::string& args) {
  return shell(dir, std::string(kXvfbRun) + " -a -s '-screen 0 1400x900x24' env FACSIMILE_VALIDATE=1 '" +
                        FACSIMILE_CLI + "' view --size " + std::to_string(kWidth) + "x" + std::to_string(kHeight) +
                        " " + args);
}

app::view::ViewLayout syntheticLayout() {
  return app::view::layoutView(kWidth, kHeight, synth::kFrameWidth, synth::kFrameHeight);
}

ImageRGBA crop(const ImageRGBA& image, const Rect& r) {
  ImageRGBA out(r.width, r.height);
  for (int y = 0; y < r.height; ++y)
    std::copy_n(image.at(r.x, r.y + y), static_cast<size_t>(r.width) * 4, out.at(0, y));
  return out;
}

// What a panel holds: the spread of its luma, how many colours, and how much of it
// is the window's background.
struct PanelStats {
  double lumaStddev = 0.0;
  size_t colours = 0;
  double backgroundShare = 0.0;
};

PanelStats statsOf(const ImageRGBA& panel) {
  const auto& bg = app::view::FrameComposer::kBackground;
  const int background[3] = {static_cast<int>(std::lround(bg[0] * 255)), static_cast<int>(std::lround(bg[1] * 255)),
                             static_cast<int>(std::lround(bg[2] * 255))};
  std::set<uint32_t> colours;
  double sum = 0.0, squares = 0.0;
  size_t atBackground = 0;
  for (size_t i = 0; i < panel.data.size(); i += 4) {
    const uint8_t* p = &panel.data[i];
    colours.insert(p[0] | p[1] << 8 | p[2] << 16);
    const double luma = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    sum += luma;
    squares += luma * luma;
    if (std::abs(p[0] - background[0]) <= 2 && std::abs(p[1] - background[1]) <= 2 &&
        std::abs(p[2] - background[2]) <= 2)
      ++atBackground;
  }
  const double n = static_cast<double>(panel.pixels());
  PanelStats s;
  s.lumaStddev = std::sqrt(std::max(0.0, squares / n - (sum / n) * (sum / n)));
  s.colours = colours.size();
  s.backgroundShare = atBackground / n;
  return s;
}

class View : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    ASSERT_TRUE(fs::exists(kXvfbRun)) << kXvfbRun << " is needed for this test: apt-get install xvfb xauth";
  }
};

// The README's `facsimile view my_video.mp4`: a video file tracked as it plays
// (opencv-doc's Megamind.avi, its regions found by --init auto's detector).
TEST_F(View, PlaysAVideoFile) {
  const fs::path dir = freshDir("view-video");
  const std::string video = std::string(FACSIMILE_TEST_IMAGES) + "/Megamind.avi";
  ASSERT_TRUE(fs::exists(video)) << video << " is missing: scripts/setup.sh installs opencv-doc";
  const ChildResult run = view(dir, "'" + video + "' --frames 4 --screenshot shot.png");
  ASSERT_EQ(run.exitCode, 0) << "stdout: " << run.out << "\nstderr: " << run.err;
  EXPECT_EQ(run.err.find("vulkan validation"), std::string::npos) << run.err;
  const ImageRGBA shot = readPng((dir / "shot.png").string());
  ASSERT_EQ(shot.width, kWidth);
  ASSERT_EQ(shot.height, kHeight);
  const app::view::ViewLayout layout = app::view::layoutView(kWidth, kHeight, 720, 528);
  const PanelStats v = statsOf(crop(shot, layout.video));
  EXPECT_GT(v.lumaStddev, 20.0) << "the video panel should show Megamind";
  EXPECT_GT(v.colours, 1000u);
}

TEST_F(View, ScreenshotShowsTheVideoPanelAndARenderedFace) {
  const fs::path dir = freshDir("view-screenshot");
  const ChildResult run = view(dir, "--frames 6 --screenshot shot.png");
  ASSERT_EQ(run.exitCode, 0) << "stdout: " << run.out << "\nstderr: " << run.err;
  EXPECT_EQ(run.err.find("vulkan validation"), std::string::npos) << run.err;
  const ImageRGBA shot = readPng((dir / "shot.png").string());
  ASSERT_EQ(shot.width, kWidth);
  ASSERT_EQ(shot.height, kHeight);
  const app::view::ViewLayout layout = syntheticLayout();
  const ImageRGBA video = crop(shot, layout.video), face = crop(shot, layout.face);
  const PanelStats v = statsOf(video), f = statsOf(face), c = statsOf(crop(shot, layout.controls));
  std::printf("video panel %dx%d: luma stddev %.1f, %zu colours, %.3f background\n", video.width, video.height,
              v.lumaStddev, v.colours, v.backgroundShare);
  std::printf("face panel %dx%d: luma stddev %.1f, %zu colours, %.3f background\n", face.width, face.height,
              f.lumaStddev, f.colours, f.backgroundShare);
  std::printf("controls %dx%d: luma stddev %.1f, %zu colours, %.3f background\n", layout.controls.width,
              layout.controls.height, c.lumaStddev, c.colours, c.backgroundShare);
  // The synthetic face in grey under the flow's colours: a picture, not a flat fill.
  EXPECT_GT(v.lumaStddev, 20.0);
  EXPECT_GT(v.colours, 1000u);
  EXPECT_LT(v.backgroundShare, 0.05) << "the video panel should be covered by the video";
  // The textured face on the renderer's backdrop.
  EXPECT_GT(f.lumaStddev, 15.0);
  EXPECT_GT(f.colours, 1000u);
  EXPECT_LT(f.backgroundShare, 0.05) << "the face panel should hold the renderer's frame";
  EXPECT_NE(video.data, crop(shot, {layout.face.x, layout.face.y, video.width, video.height}).data);
  // The controls were drawn (text and widgets over the window's colour).
  EXPECT_GT(c.colours, 20u);
  EXPECT_GT(c.lumaStddev, 5.0);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_TRUE(entry.path().filename() == "shot.png" || entry.path().extension() == ".txt")
        << "left behind: " << entry.path();
}

// With an expression set by hand, the face panel is byte for byte the headless
// render of that expression at the panel's size (the composer copies the renderer's
// frame in, and no UI is drawn over it).
TEST_F(View, FacePanelIsTheHeadlessRenderOfTheChosenExpression) {
  const fs::path dir = freshDir("view-expression");
  const ChildResult run = view(dir, "--frames 2 --expression surprise --mode flat --screenshot s.png");
  ASSERT_EQ(run.exitCode, 0) << "stdout: " << run.out << "\nstderr: " << run.err;
  EXPECT_EQ(run.err.find("vulkan validation"), std::string::npos) << run.err;
  const app::view::ViewLayout layout = syntheticLayout();
  const ImageRGBA shot = readPng((dir / "s.png").string());
  ASSERT_EQ(shot.width, kWidth);
  const face::FaceMesh& mesh = face::genericFace();
  render::Renderer renderer(gpuContext());
  renderer.setMesh(mesh);
  renderer.setTexture(face::generateSkinTexture(mesh));
  render::View headless;
  headless.mode = render::RenderMode::Flat;
  headless.width = layout.face.width;
  headless.height = layout.face.height;
  headless.camera = render::Camera::framing(mesh.positions, static_cast<float>(headless.width) / headless.height);
  const auto surprised = face::deform(mesh, face::genericAuBasis(), face::expression("surprise"));
  const ImageRGBA panel = crop(shot, layout.face);
  EXPECT_EQ(panel.data, renderer.render(surprised, headless).data) << "the surprised face, flat";
  EXPECT_NE(panel.data, renderer.render(mesh.positions, headless).data) << "the expression should show";
}

// The flow drawn as colours changes the video panel once the face moves (surprise
// starts rising at frame 9); without overlays it is the plain frame.
TEST_F(View, FlowOverlayChangesTheVideoPanel) {
  const fs::path dir = freshDir("view-overlay");
  const app::view::ViewLayout layout = syntheticLayout();
  const ChildResult plain = view(dir, "--frames 12 --overlay none --no-regions --screenshot plain.png");
  ASSERT_EQ(plain.exitCode, 0) << plain.err;
  const ChildResult coloured = view(dir, "--frames 12 --overlay colour --screenshot colour.png");
  ASSERT_EQ(coloured.exitCode, 0) << coloured.err;
  const ChildResult arrows = view(dir, "--frames 12 --overlay arrows --no-regions --screenshot arrows.png");
  ASSERT_EQ(arrows.exitCode, 0) << arrows.err;
  for (const ChildResult* r : {&plain, &coloured, &arrows})
    EXPECT_EQ(r->err.find("vulkan validation"), std::string::npos) << r->err;
  const ImageRGBA a = crop(readPng((dir / "plain.png").string()), layout.video);
  const ImageRGBA b = crop(readPng((dir / "colour.png").string()), layout.video);
  const ImageRGBA c = crop(readPng((dir / "arrows.png").string()), layout.video);
  auto grey = [](const ImageRGBA& image, size_t i) {
    return image.data[i] == image.data[i + 1] && image.data[i + 1] == image.data[i + 2];
  };
  size_t plainColoured = 0, colouredPixels = 0, arrowPixels = 0;
  for (size_t i = 0; i < a.data.size(); i += 4) {
    plainColoured += !grey(a, i);
    colouredPixels += !grey(b, i);
    arrowPixels += !grey(c, i);
  }
  // The synthetic frames are grey: any pixel with colour is overlay.
  EXPECT_EQ(plainColoured, 0u) << "without overlays the video panel is the grey frame";
  std::printf("video panel %zu px: %zu coloured by the flow overlay, %zu by the arrows\n", a.pixels(), colouredPixels,
              arrowPixels);
  EXPECT_GT(colouredPixels, a.pixels() / 10);
  EXPECT_GT(arrowPixels, 50u);
}

TEST_F(View, NoDisplayIsOneClearLineAndExitOne) {
  const fs::path dir = freshDir("view-nodisplay");
  const ChildResult run = shell(dir, "env -u DISPLAY -u WAYLAND_DISPLAY '" + std::string(FACSIMILE_CLI) + "' view");
  EXPECT_EQ(run.exitCode, 1);
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_EQ(run.err.rfind("facsimile view: no display (", 0), 0u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

// Bad options and inputs are refused on one line before any window opens (so the
// same without a display); a camera that is not there among them.
TEST_F(View, BadOptionsAndAMissingCameraAreRefusedBeforeTheWindow) {
  const fs::path dir = freshDir("view-refusals");
  const std::string cli = "env -u DISPLAY -u WAYLAND_DISPLAY '" + std::string(FACSIMILE_CLI) + "' view ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--camera 7", "--camera 7: no camera there"},
      {"--camera -3", "--camera -3"},
      {"missing.avi", "missing.avi"},
      {"missing.avi --camera 0", "not both"},
      {"--mode solid", "render mode 'solid'"},
      {"--overlay rainbow", "--overlay 'rainbow'"},
      {"--expression glee", "glee"},
      {"--sequence yawn", "yawn"},
      {"--size 300x200", "--size 300x200"},
      {"--frames -2", "--frames -2"},
      {"--frames 1 --screenshot shot.xyz", "shot.xyz"},
      {"--neutral-frames 0", "--neutral-frames"},
  };
  for (const auto& [args, mention] : cases) {
    const ChildResult run = shell(dir, cli + args);
    EXPECT_EQ(run.exitCode, 1) << args << ": " << run.err;
    EXPECT_EQ(run.err.rfind("facsimile: ", 0), 0u) << args << ": " << run.err;
    EXPECT_NE(run.err.find(mention), std::string::npos) << args << ": " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << ": " << run.err;
  }
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().extension(), ".txt") << "left behind: " << entry.path();
}

}  // namespace
}  // namespace facsimile::testing
