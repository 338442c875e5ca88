#pragma once
// Multi-touch from X11 XInput 2.2 (XI_TouchBegin / XI_TouchUpdate / XI_TouchEnd), fed to a
// GestureRecognizer. GLFW 3.3 does not report touches, and its own event loop would drop the XI
// events, so this opens a SECOND connection to the same display and selects the touch events on
// GLFW's window from there (event masks are per client; XI 2.2 lets one client per window select
// touch events, and GLFW selects none). poll() drains that connection once a frame, before or after
// glfwPollEvents. While a client selects touch events, the server does not emulate pointer events
// for those touches, so a finger is not also seen as a mouse by GLFW.
// Coordinates: event_x/event_y are window pixels on X11, which are framebuffer pixels.
// Times: the server's millisecond timestamps, shifted onto the caller's clock at the first event.
#include "vitrine/renderer/gestures.h"

#include <memory>
#include <string>

namespace vitrine::render {

class TouchInput {
public:
    // display: GLFW's X11 Display* (only its name is used); window: the X11 window id.
    // Returns null, with the reason in *why, when there is no X11 display, no XInput 2.2, or the
    // selection is refused; the viewer then runs on the mouse alone.
    static std::unique_ptr<TouchInput> open(void* display, unsigned long window, std::string* why);
    ~TouchInput();

    // Forwards every pending touch event; returns how many. `now` is the caller's clock (s).
    int poll(GestureRecognizer& gestures, double now);
    int touchDevices() const { return m_devices; } // direct-touch devices seen at open()

private:
    TouchInput() = default;
    void* m_display = nullptr; // our own Display*
    int m_opcode = 0;
    int m_devices = 0;
    bool m_clockSet = false;
    double m_clockOffset = 0.0; // caller time - server time
};

} // namespace vitrine::render
