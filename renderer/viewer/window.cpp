// GLFW window and mouse/keyboard input for the viewer (see window.h).
#include "vitrine/renderer/window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace vitrine::render {
namespace {
std::string g_glfwError;
void onGlfwError(int code, const char* message) {
    g_glfwError = std::string(message ? message : "") + " (GLFW error " + std::to_string(code) + ")";
}

// The title bar and frame a window manager adds around the client area (GLFW sizes the client area).
constexpr int kDecorationPx = 48;

void fitToWorkArea(int& width, int& height) {
    GLFWmonitor* monitor = glfwGetPrimaryMonitor();
    if (!monitor) return;
    int x = 0, y = 0, w = 0, h = 0;
    glfwGetMonitorWorkarea(monitor, &x, &y, &w, &h);
    // GLFW_SCALE_TO_MONITOR multiplies the size by the content scale: fit the scaled window.
    float sx = 1, sy = 1;
    glfwGetMonitorContentScale(monitor, &sx, &sy);
    if (w <= 0 || h <= 0 || sx <= 0 || sy <= 0) return;
    const auto fit = fitInside({width, height}, {int(float(w) / sx), int(float(h - kDecorationPx) / sy)});
    width = fit.first;
    height = fit.second;
}
} // namespace

std::pair<int, int> fitInside(std::pair<int, int> size, std::pair<int, int> area) {
    if (area.first < 1 || area.second < 1 || (size.first <= area.first && size.second <= area.second)) return size;
    const double s = std::min(double(area.first) / size.first, double(area.second) / size.second);
    return {std::max(1, int(size.first * s)), std::max(1, int(size.second * s))};
}

Result<std::unique_ptr<Window>> Window::create(const WindowSettings& settings) {
    glfwSetErrorCallback(&onGlfwError);
    if (!glfwInit())
        return makeError("cannot open a window: " + (g_glfwError.empty() ? std::string("GLFW failed to initialise") : g_glfwError) +
                         "; is DISPLAY set to a running X server (for tests: xvfb-run -a)?");
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        return makeError("cannot open a window: GLFW finds no Vulkan loader");
    }
    if (settings.width < 1 || settings.height < 1) {
        glfwTerminate();
        return makeError("window size " + std::to_string(settings.width) + "x" + std::to_string(settings.height) + " is not positive");
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE); // high-DPI: the window grows with the content scale
    std::unique_ptr<Window> w(new Window());
    GLFWmonitor* monitor = nullptr;
    int width = settings.width, height = settings.height;
    if (settings.fullscreen) {
        monitor = glfwGetPrimaryMonitor();
        if (const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr) {
            width = mode->width;
            height = mode->height;
        }
    } else if (settings.fitWorkArea) {
        fitToWorkArea(width, height);
    }
    w->m_window = glfwCreateWindow(width, height, settings.title.c_str(), monitor, nullptr);
    if (!w->m_window) {
        glfwTerminate();
        return makeError("cannot create a window: " + g_glfwError);
    }
    glfwSetWindowUserPointer(w->m_window, w.get());
    // Installed before ImGui's, which chain to these (imgui_impl_glfw "install_callbacks").
    glfwSetMouseButtonCallback(w->m_window, &Window::onMouseButton);
    glfwSetCursorPosCallback(w->m_window, &Window::onCursor);
    glfwSetScrollCallback(w->m_window, &Window::onScroll);
    glfwSetKeyCallback(w->m_window, &Window::onKey);
    return w;
}

Window::~Window() {
    if (m_window) glfwDestroyWindow(m_window);
    glfwTerminate();
}

std::vector<const char*> Window::requiredInstanceExtensions() {
    uint32_t n = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&n);
    return std::vector<const char*>(names, names + n);
}

VkSurfaceKHR Window::createSurface(VkInstance instance) const {
    VkSurfaceKHR s = VK_NULL_HANDLE;
    if (glfwCreateWindowSurface(instance, m_window, nullptr, &s) != VK_SUCCESS) return VK_NULL_HANDLE;
    return s;
}

VkExtent2D Window::framebufferSize() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(m_window, &w, &h);
    return {uint32_t(w > 0 ? w : 0), uint32_t(h > 0 ? h : 0)};
}

float Window::contentScale() const {
    float x = 1.0f, y = 1.0f;
    glfwGetWindowContentScale(m_window, &x, &y);
    return x > 0.0f ? x : 1.0f;
}

double Window::time() const { return glfwGetTime(); }

void Window::setGestureSink(GestureRecognizer* g, std::function<bool()> blocked) {
    m_gestures = g;
    m_blocked = std::move(blocked);
}

std::vector<KeyStroke> Window::takeKeys() { return std::exchange(m_keys, {}); }
bool Window::anyInputSinceLastCall() { return std::exchange(m_input, false); }
bool Window::closeRequested() const { return glfwWindowShouldClose(m_window); }
void Window::cancelClose() { glfwSetWindowShouldClose(m_window, GLFW_FALSE); }
void Window::setSize(int width, int height) { glfwSetWindowSize(m_window, width, height); }
void Window::iconify() { glfwIconifyWindow(m_window); }
void Window::restore() { glfwRestoreWindow(m_window); }
bool Window::iconified() const { return glfwGetWindowAttrib(m_window, GLFW_ICONIFIED); }

// Debian's GLFW 3.3 is built for X11 only (3.3 has no runtime platform choice).
void* Window::x11Display() const { return glfwGetX11Display(); }
unsigned long Window::x11Window() const { return glfwGetX11Window(m_window); }

glm::vec2 Window::toFramebuffer(double x, double y) const {
    int ww = 1, wh = 1, fw = 1, fh = 1;
    glfwGetWindowSize(m_window, &ww, &wh);
    glfwGetFramebufferSize(m_window, &fw, &fh);
    const float sx = ww > 0 ? float(fw) / float(ww) : 1.0f, sy = wh > 0 ? float(fh) / float(wh) : 1.0f;
    return {float(x) * sx, float(y) * sy};
}

void Window::onMouseButton(GLFWwindow* handle, int button, int action, int) {
    auto* w = static_cast<Window*>(glfwGetWindowUserPointer(handle));
    w->m_input = true;
    if (w->mouseBlocked() && action == GLFW_PRESS) return; // a release always goes through
    if (!w->m_gestures) return;
    double x, y;
    glfwGetCursorPos(handle, &x, &y);
    const MouseButton b = button == GLFW_MOUSE_BUTTON_RIGHT ? MouseButton::Right
                          : button == GLFW_MOUSE_BUTTON_MIDDLE ? MouseButton::Middle
                                                               : MouseButton::Left;
    if (button > GLFW_MOUSE_BUTTON_MIDDLE) return;
    w->m_gestures->mouseButton(b, action == GLFW_PRESS, w->toFramebuffer(x, y), glfwGetTime());
}

void Window::onCursor(GLFWwindow* handle, double x, double y) {
    auto* w = static_cast<Window*>(glfwGetWindowUserPointer(handle));
    w->m_input = true;
    if (w->m_gestures && (!w->mouseBlocked() || w->m_gestures->active()))
        w->m_gestures->mouseMove(w->toFramebuffer(x, y), glfwGetTime());
}

void Window::onScroll(GLFWwindow* handle, double, double dy) {
    auto* w = static_cast<Window*>(glfwGetWindowUserPointer(handle));
    w->m_input = true;
    if (w->mouseBlocked()) return;
    double x, y;
    glfwGetCursorPos(handle, &x, &y);
    w->m_gestures->wheel(float(dy), w->toFramebuffer(x, y), glfwGetTime());
}

void Window::onKey(GLFWwindow* handle, int key, int, int action, int mods) {
    auto* w = static_cast<Window*>(glfwGetWindowUserPointer(handle));
    w->m_input = true;
    if (action == GLFW_PRESS) w->m_keys.push_back({key, mods});
}

} // namespace vitrine::render
