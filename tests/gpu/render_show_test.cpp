// `facsimile show` as a child process: under xvfb-run it opens its window, renders a
// few frames through the swapchain and saves what the window showed; with no display
// it says so on one line and exits 1. (Labelled gpu: the window renders on lavapipe.)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "face/action_units.h"
#include "face/expressions.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "gpu/context.h"
#include "render/presenter.h"
#include "render/renderer.h"
#include "render/window.h"
#include "render_test_support.h"
#include "support/gpu_test.h"

namespace facsimile::testing {
namespace {

namespace fs = std::filesystem;


class RenderShow : public GpuTest {};

TEST_F(RenderShow, ScreenshotUnderXvfbShowsTheFace) {
  ASSERT_TRUE(fs::exists(kXvfbRun)) << kXvfbRun << " is needed for this test: apt-get install xvfb xauth";
  const fs::path dir = freshDir("render-show");
  const std::string cli = FACSIMILE_CLI;
  const ChildResult run =
      shell(dir, std::string(kXvfbRun) + " -a -s '-screen 0 800x600x24' env FACSIMILE_VALIDATE=1 '" + cli +
                     "' show --frames 3 --screenshot shot.png --size 320x240");
  ASSERT_EQ(run.exitCode, 0) << "stdout: " << run.out << "\nstderr: " << run.err;
  EXPECT_EQ(run.err.find("validation error"), std::string::npos) << run.err;
  const ImageRGBA shot = readPng((dir / "shot.png").string());
  ASSERT_FALSE(shot.empty()) << "no screenshot at " << (dir / "shot.png");
  EXPECT_EQ(shot.width, 320);
  EXPECT_EQ(shot.height, 240);
  std::set<uint32_t> colours;
  for (size_t i = 0; i < shot.data.size(); i += 4)
    colours.insert(shot.data[i] | shot.data[i + 1] << 8 | shot.data[i + 2] << 16);
  EXPECT_GT(colours.size(), 50u) << "the screenshot should show a shaded face, not a flat colour";
  // The window shows exactly what the offscreen renderer draws (the presenter copies
  // the frame into the swapchain image, BGRA or not): same face, texture and framing.
  const face::FaceMesh mesh = face::genericFace();
  render::Renderer renderer(gpuContext());
  renderer.setMesh(mesh);
  renderer.setTexture(face::generateSkinTexture(mesh));
  render::View view;
  view.mode = render::RenderMode::Textured;
  view.width = 320;
  view.height = 240;
  view.camera = render::Camera::framing(mesh.positions, 320.0f / 240.0f);
  const ImageRGBA headless = renderer.render(mesh.positions, view);
  EXPECT_EQ(shot.data, headless.data) << "the screenshot differs from the headless render of the same view";
  // No temporary left next to it (written atomically).
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_TRUE(entry.path().filename() == "shot.png" || entry.path().extension() == ".txt") << entry.path();
}

TEST_F(RenderShow, ExpressionAndModeOptionsShowWhatTheRendererDraws) {
  ASSERT_TRUE(fs::exists(kXvfbRun)) << kXvfbRun << " is needed for this test: apt-get install xvfb xauth";
  const fs::path dir = freshDir("render-show-expression");
  const ChildResult run =
      shell(dir, std::string(kXvfbRun) + " -a env FACSIMILE_VALIDATE=1 '" + FACSIMILE_CLI +
                     "' show --frames 2 --screenshot s.png --size 200x260 --mode wire --expression surprise");
  ASSERT_EQ(run.exitCode, 0) << "stdout: " << run.out << "\nstderr: " << run.err;
  const face::FaceMesh& mesh = face::genericFace();
  render::Renderer renderer(gpuContext());
  renderer.setMesh(mesh);
  render::View view;
  view.mode = render::RenderMode::Wire;
  view.width = 200;
  view.height = 260;
  view.camera = render::Camera::framing(mesh.positions, 200.0f / 260.0f);
  const auto surprised = face::deform(mesh, face::genericAuBasis(), face::expression("surprise"));
  const ImageRGBA shot = readPng((dir / "s.png").string());
  EXPECT_EQ(shot.data, renderer.render(surprised, view).data) << "the surprised wireframe";
  EXPECT_NE(shot.data, renderer.render(mesh.positions, view).data) << "the expression should change the picture";
}

// Bad options are refused before any window is opened (so with no display too).
TEST_F(RenderShow, BadOptionsAreRefusedBeforeTheWindow) {
  const fs::path dir = freshDir("render-show-refusals");
  const std::string cli = "env -u DISPLAY -u WAYLAND_DISPLAY '" + std::string(FACSIMILE_CLI) + "' show ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--mode solid", "render mode 'solid'"},
      {"--expression glee", "glee"},
      {"--size 0x100", "--size"},
      {"--frames -2", "--frames -2"},
      {"--frames 1 --screenshot shot.xyz", "shot.xyz"},
  };
  for (const auto& [args, mention] : cases) {
    const ChildResult run = shell(dir, cli + args);
    EXPECT_EQ(run.exitCode, 1) << args << ": " << run.err;
    EXPECT_EQ(run.err.rfind("facsimile: ", 0), 0u) << args << ": " << run.err;
    EXPECT_NE(run.err.find(mention), std::string::npos) << args << ": " << run.err;
  }
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().extension(), ".txt") << "left behind: " << entry.path();
}

TEST_F(RenderShow, NoDisplayIsOneClearLineAndExitOne) {
  const fs::path dir = freshDir("render-show-nodisplay");
  const ChildResult run = shell(dir, "env -u DISPLAY -u WAYLAND_DISPLAY '" + std::string(FACSIMILE_CLI) + "' show");
  EXPECT_EQ(run.exitCode, 1);
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_EQ(run.err.rfind("facsimile show: no display (", 0), 0u) << run.err;
  EXPECT_NE(run.err.find("headless commands such as 'facsimile render' keep working"), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

// The presentation options of gpu::Context, headless: lavapipe stays the device when
// its queue can present, and a device whose queue cannot is refused with the reason.
TEST_F(RenderShow, PresentationContextKeepsLavapipeAndChecksTheQueue) {
  gpu::ContextOptions options;
  options.validation = false;
  options.presentation = true;
  options.instanceExtensions = {"VK_KHR_surface"};
  options.canPresent = [](VkInstance, VkPhysicalDevice, uint32_t) { return true; };
  {
    const gpu::Context context(options);
    EXPECT_TRUE(context.presentationEnabled());
    EXPECT_TRUE(context.info().isLavapipe()) << context.info().name;
  }
  options.canPresent = [](VkInstance, VkPhysicalDevice, uint32_t) { return false; };
  try {
    const gpu::Context context(options);
    ADD_FAILURE() << "a device whose queue cannot present was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("present"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(gpuContext().presentationEnabled()) << "the default context stays headless";
}

// A window resized while shown gets a new swapchain of the new size, and still shows
// exactly the headless frame. Needs a display: the test runs itself under xvfb-run.
TEST_F(RenderShow, ResizedWindowGetsANewSwapchain) {
  const char* inside = std::getenv("FACSIMILE_RENDER_IN_XVFB");
  if (!inside) {
    ASSERT_TRUE(fs::exists(kXvfbRun)) << kXvfbRun << " is needed for this test: apt-get install xvfb xauth";
    const fs::path dir = freshDir("render-resize");
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const ChildResult run =
        shell(dir, std::string(kXvfbRun) + " -a -s '-screen 0 1024x768x24' env FACSIMILE_RENDER_IN_XVFB=1 '" + self +
                       "' --gtest_filter=RenderShow.ResizedWindowGetsANewSwapchain");
    EXPECT_EQ(run.exitCode, 0) << "stdout: " << run.out << "\nstderr: " << run.err;
    EXPECT_NE(run.out.find("[  PASSED  ] 1 test"), std::string::npos) << run.out;
    return;
  }
  render::WindowSystem system;
  gpu::ContextOptions options;
  options.validation = true;
  const gpu::Context context(system.contextOptions(options));
  const face::FaceMesh mesh = face::genericFace();
  render::Renderer renderer(context);
  renderer.setMesh(mesh);
  render::View view;
  view.mode = render::RenderMode::Flat;
  view.camera = render::Camera::framing(mesh.positions);
  {
    render::Window window(system, context, 200, 150, "resize test");
    render::Presenter presenter(context, window);
    for (const auto& [width, height] : {std::pair{200, 150}, std::pair{260, 180}, std::pair{120, 160}}) {
      window.resize(width, height);
      ImageRGBA shot;
      // The window system takes a few events to apply the size; frames in between
      // may be skipped (out of date) or shown at the old size.
      for (int attempt = 0; attempt < 200 && (shot.width != width || shot.height != height); ++attempt) {
        window.pollEvents();
        presenter.present(renderer, mesh.positions, view, &shot);
      }
      ASSERT_EQ(shot.width, width);
      ASSERT_EQ(shot.height, height);
      render::View headlessView = view;
      headlessView.width = width;
      headlessView.height = height;
      EXPECT_EQ(shot.data, renderer.render(mesh.positions, headlessView).data) << width << "x" << height;
    }
    EXPECT_GE(presenter.swapchainsMade(), 3) << "one swapchain per size";
  }
  EXPECT_EQ(context.validation().errors(), 0) << context.validation().lastError();
}

}  // namespace
}  // namespace facsimile::testing
