// Window — a GLFW window with a Vulkan surface, and the input a face viewer needs as
// plain events (keys, mouse drags, scrolling), so that callers never see GLFW.
// WindowSystem is GLFW's own lifetime; with no display it throws NoDisplayError, which
// the CLI turns into one line while headless commands keep working.
#pragma once

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "gpu/context.h"

struct GLFWwindow;

namespace facsimile::render {

// There is no display to open a window on (no DISPLAY/WAYLAND_DISPLAY, or GLFW could
// not connect); what() is the reason.
class NoDisplayError : public Error {
 public:
  explicit NoDisplayError(const std::string& reason) : Error(reason) {}
};

class WindowSystem {
 public:
  WindowSystem();  // throws NoDisplayError, or Error if GLFW finds no Vulkan loader
  ~WindowSystem();
  WindowSystem(const WindowSystem&) = delete;
  WindowSystem& operator=(const WindowSystem&) = delete;

  // What a gpu::Context needs to present to this window system's display.
  [[nodiscard]] gpu::ContextOptions contextOptions(gpu::ContextOptions options = {}) const;
};

enum class Key { Other, One, Two, Three, E, N, Q, Escape, Left, Right, Up, Down, Plus, Minus };

struct InputEvent {
  enum class Kind { Key, Drag, Scroll } kind;
  Key key = Key::Other;   // Kind::Key: a key pressed (or repeated)
  double dx = 0, dy = 0;  // Kind::Drag: pixels moved with the left button held; Kind::Scroll: offset
};

class Window {
 public:
  // Opens a window of `width` x `height` screen units and makes its surface; Error if
  // the context's queue cannot present to it.
  Window(const WindowSystem& system, const gpu::Context& context, int width, int height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  [[nodiscard]] VkSurfaceKHR surface() const { return surface_; }
  // The GLFW window, for a UI library's GLFW backend (the viewer's Dear ImGui), which
  // chains the callbacks above: takeInput() keeps receiving the events.
  [[nodiscard]] GLFWwindow* handle() const { return window_; }
  // The drawable size in pixels (0 x 0 while minimised).
  [[nodiscard]] VkExtent2D framebufferSize() const;
  // Asks the window system for a new size (the framebuffer follows once it has done so).
  void resize(int width, int height);
  [[nodiscard]] bool shouldClose() const;
  void requestClose();

  // Processes pending window-system events (waitEvents blocks until there is one).
  void pollEvents();
  void waitEvents();
  void waitEventsFor(double seconds);
  // The input since the last call, in order.
  std::vector<InputEvent> takeInput();

 private:
  static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods);
  static void onChar(GLFWwindow* window, unsigned int codepoint);
  static void onCursor(GLFWwindow* window, double x, double y);
  static void onButton(GLFWwindow* window, int button, int action, int mods);
  static void onScroll(GLFWwindow* window, double dx, double dy);

  const gpu::Context* context_;
  GLFWwindow* window_ = nullptr;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  std::vector<InputEvent> input_;
  bool dragging_ = false;
  double lastX_ = 0, lastY_ = 0;
};

}  // namespace facsimile::render
