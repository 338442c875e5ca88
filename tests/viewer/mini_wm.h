#pragma once
// A minimal X11 window manager for the viewer's minimise test (Xvfb runs none, and without one
// glfwIconifyWindow has no effect): it maps windows on request, applies their configure requests
// (resizes), and honours ICCCM §4.1.4 iconify requests (WM_CHANGE_STATE IconicState: set WM_STATE to
// IconicState and unmap), so GLFW sees a real iconified window and a real restore (map request).
// Runs on its own thread and X connection until destroyed.
#include <atomic>
#include <string>
#include <thread>

namespace vitrine::test {

class MiniWindowManager {
public:
    explicit MiniWindowManager(const std::string& display); // ":N"
    ~MiniWindowManager();
    bool running() const { return m_running.load(); } // got SubstructureRedirect on the root window
    int iconified() const { return m_iconified.load(); }
    int restored() const { return m_restored.load(); }

private:
    void loop(std::string display);
    std::atomic<bool> m_stop{false}, m_running{false}, m_ready{false};
    std::atomic<int> m_iconified{0}, m_restored{0};
    std::thread m_thread;
};

} // namespace vitrine::test
