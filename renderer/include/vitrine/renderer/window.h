#pragma once
// The viewer's GLFW window (GLFW_NO_API: Vulkan draws into it through a VK_KHR_*_surface) and its
// input: mouse buttons, cursor and wheel go to a GestureRecognizer (in framebuffer pixels, so that
// high-DPI screens work: window coordinates are scaled by framebuffer size / window size), keys are
// queued for the viewer. Times are glfwGetTime() seconds.
//
// One Window per process (GLFW is initialised in create() and terminated in the destructor).
// Errors: no display (GLFW cannot initialise: is DISPLAY set?), no Vulkan support in GLFW, a window
// that cannot be created.
#include "vitrine/renderer/gestures.h"
#include "vitrine/result.h"

#include <vulkan/vulkan.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

struct GLFWwindow;

namespace vitrine::render {

struct WindowSettings {
    int width = 1280;   // window size in screen coordinates (framebuffer pixels on a 1x screen)
    int height = 960;
    bool fullscreen = false; // on the primary monitor, at its current video mode
    // Shrink width x height (keeping its shape) to fit the primary monitor's work area, title bar
    // included: the default size must fit a laptop's 1280x800 screen. No monitor: as given.
    bool fitWorkArea = false;
    std::string title = "vitrine";
};

// `size` scaled down, keeping its shape, to fit inside `area` (both width, height); unchanged when it
// fits or the area is empty.
std::pair<int, int> fitInside(std::pair<int, int> size, std::pair<int, int> area);

struct KeyStroke {
    int key = 0;  // GLFW_KEY_*
    int mods = 0; // GLFW_MOD_*
};

class Window {
public:
    static Result<std::unique_ptr<Window>> create(const WindowSettings& settings);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* handle() const { return m_window; }
    // The instance extensions GLFW needs for a surface (VK_KHR_surface + the platform's).
    static std::vector<const char*> requiredInstanceExtensions();
    // VK_NULL_HANDLE on failure.
    VkSurfaceKHR createSurface(VkInstance instance) const;

    VkExtent2D framebufferSize() const; // 0x0 while minimised
    float contentScale() const;         // framebuffer px per logical px (1 on a standard screen)
    double time() const;                // s

    // Mouse input goes to `g` unless `blocked()` returns true (the UI has the mouse). Null: nowhere.
    void setGestureSink(GestureRecognizer* g, std::function<bool()> blocked = {});
    std::vector<KeyStroke> takeKeys();
    void injectKey(const KeyStroke& k) { m_keys.push_back(k); m_input = true; } // test scripts
    bool anyInputSinceLastCall(); // any key, button, motion or wheel since the previous call
    bool closeRequested() const;
    void cancelClose();            // the close button was refused (kiosk mode)

    void setSize(int width, int height); // in screen coordinates (test scripts)
    void iconify();
    void restore();
    bool iconified() const;

    // X11 handles for XInput2 (nullptr / 0 when GLFW does not run on X11).
    void* x11Display() const;
    unsigned long x11Window() const;

private:
    Window() = default;
    static void onMouseButton(GLFWwindow*, int, int, int);
    static void onCursor(GLFWwindow*, double, double);
    static void onScroll(GLFWwindow*, double, double);
    static void onKey(GLFWwindow*, int, int, int, int);
    glm::vec2 toFramebuffer(double x, double y) const;
    bool mouseBlocked() const { return !m_gestures || (m_blocked && m_blocked()); }

    GLFWwindow* m_window = nullptr;
    GestureRecognizer* m_gestures = nullptr;
    std::function<bool()> m_blocked;
    std::vector<KeyStroke> m_keys;
    bool m_input = false;
};

} // namespace vitrine::render
