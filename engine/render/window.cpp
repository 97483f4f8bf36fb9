#include "render/window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "gpu/check.h"

namespace facsimile::render {

namespace {

std::string lastGlfwError() {
  const char* description = nullptr;
  const int code = glfwGetError(&description);
  if (code == GLFW_NO_ERROR) return "no error reported";
  return description ? description : "GLFW error " + std::to_string(code);
}

bool hasEnv(const char* name) {
  const char* value = std::getenv(name);
  return value && *value;
}

Key keyOf(int key) {
  switch (key) {
    case GLFW_KEY_1:
    case GLFW_KEY_KP_1:
      return Key::One;
    case GLFW_KEY_2:
    case GLFW_KEY_KP_2:
      return Key::Two;
    case GLFW_KEY_3:
    case GLFW_KEY_KP_3:
      return Key::Three;
    case GLFW_KEY_E:
      return Key::E;
    case GLFW_KEY_N:
      return Key::N;
    case GLFW_KEY_Q:
      return Key::Q;
    case GLFW_KEY_ESCAPE:
      return Key::Escape;
    case GLFW_KEY_LEFT:
      return Key::Left;
    case GLFW_KEY_RIGHT:
      return Key::Right;
    case GLFW_KEY_UP:
      return Key::Up;
    case GLFW_KEY_DOWN:
      return Key::Down;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      return Key::Minus;
    default:
      return Key::Other;
  }
}

}  // namespace

WindowSystem::WindowSystem() {
  if (!hasEnv("DISPLAY") && !hasEnv("WAYLAND_DISPLAY")) throw NoDisplayError("DISPLAY and WAYLAND_DISPLAY are unset");
  if (glfwInit() != GLFW_TRUE) throw NoDisplayError(lastGlfwError());
  if (glfwVulkanSupported() != GLFW_TRUE) {
    glfwTerminate();
    throw Error("GLFW found no Vulkan loader to make a window surface with");
  }
}

WindowSystem::~WindowSystem() {
  glfwTerminate();
}

gpu::ContextOptions WindowSystem::contextOptions(gpu::ContextOptions options) const {
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  if (!names) throw Error("GLFW cannot say which Vulkan extensions a window needs: " + lastGlfwError());
  options.presentation = true;
  options.instanceExtensions.assign(names, names + count);
  options.canPresent = [](VkInstance instance, VkPhysicalDevice device, uint32_t family) {
    return glfwGetPhysicalDevicePresentationSupport(instance, device, family) == GLFW_TRUE;
  };
  return options;
}

Window::Window(const WindowSystem&, const gpu::Context& context, int width, int height, const std::string& title)
    : context_(&context) {
  if (!context.presentationEnabled())
    throw Error("window '" + title + "': the Vulkan context was made without presentation");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) throw NoDisplayError("could not open a window: " + lastGlfwError());
  const VkResult result = glfwCreateWindowSurface(context.instance(), window_, nullptr, &surface_);
  if (result != VK_SUCCESS) {
    glfwDestroyWindow(window_);
    throw Error(std::string("window '") + title + "': no Vulkan surface (" + gpu::resultName(result) + ")");
  }
  VkBool32 supported = VK_FALSE;
  const VkResult support =
      vkGetPhysicalDeviceSurfaceSupportKHR(context.physicalDevice(), context.queueFamily(), surface_, &supported);
  if (support != VK_SUCCESS || !supported) {
    vkDestroySurfaceKHR(context.instance(), surface_, nullptr);
    glfwDestroyWindow(window_);
    throw Error("device '" + context.info().name + "' cannot present to window '" + title + "'");
  }

  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, onKey);
  glfwSetCharCallback(window_, onChar);
  glfwSetCursorPosCallback(window_, onCursor);
  glfwSetMouseButtonCallback(window_, onButton);
  glfwSetScrollCallback(window_, onScroll);
}

Window::~Window() {
  // The swapchain made on the surface has gone already (its owner is destroyed first).
  if (surface_) vkDestroySurfaceKHR(context_->instance(), surface_, nullptr);
  if (window_) glfwDestroyWindow(window_);
}

VkExtent2D Window::framebufferSize() const {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  return {static_cast<uint32_t>(std::max(width, 0)), static_cast<uint32_t>(std::max(height, 0))};
}

void Window::resize(int width, int height) {
  glfwSetWindowSize(window_, width, height);
}

bool Window::shouldClose() const {
  return glfwWindowShouldClose(window_) == GLFW_TRUE;
}
void Window::requestClose() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}
void Window::pollEvents() {
  glfwPollEvents();
}
void Window::waitEvents() {
  glfwWaitEvents();
}
void Window::waitEventsFor(double seconds) {
  glfwWaitEventsTimeout(seconds);
}

std::vector<InputEvent> Window::takeInput() {
  std::vector<InputEvent> events;
  events.swap(input_);
  return events;
}

void Window::onKey(GLFWwindow* window, int key, int, int action, int) {
  if (action == GLFW_RELEASE) return;
  const Key k = keyOf(key);
  // '+' is a character on most layouts (shift and '='), handled by onChar.
  if (k != Key::Other)
    static_cast<Window*>(glfwGetWindowUserPointer(window))->input_.push_back({InputEvent::Kind::Key, k});
}

void Window::onChar(GLFWwindow* window, unsigned int codepoint) {
  if (codepoint == '+')
    static_cast<Window*>(glfwGetWindowUserPointer(window))->input_.push_back({InputEvent::Kind::Key, Key::Plus});
}

void Window::onCursor(GLFWwindow* window, double x, double y) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(window));
  if (self->dragging_) self->input_.push_back({InputEvent::Kind::Drag, Key::Other, x - self->lastX_, y - self->lastY_});
  self->lastX_ = x;
  self->lastY_ = y;
}

void Window::onButton(GLFWwindow* window, int button, int action, int) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(window));
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  self->dragging_ = action == GLFW_PRESS;
  if (self->dragging_) glfwGetCursorPos(window, &self->lastX_, &self->lastY_);
}

void Window::onScroll(GLFWwindow* window, double dx, double dy) {
  static_cast<Window*>(glfwGetWindowUserPointer(window))
      ->input_.push_back({InputEvent::Kind::Scroll, Key::Other, dx, dy});
}

}  // namespace facsimile::render
