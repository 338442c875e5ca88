// See mini_wm.h. ICCCM 2.0 §4.1.3.1 (WM_STATE), §4.1.4 (changing window state).
#include "mini_wm.h"

#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <chrono>
#include <set>

namespace vitrine::test {
namespace {
int ignoreErrors(Display*, XErrorEvent*) { return 0; } // windows may vanish between events
} // namespace

MiniWindowManager::MiniWindowManager(const std::string& display) : m_thread(&MiniWindowManager::loop, this, display) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!m_ready.load() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

MiniWindowManager::~MiniWindowManager() {
    m_stop = true;
    m_thread.join();
}

void MiniWindowManager::loop(std::string name) {
    Display* d = XOpenDisplay(name.c_str());
    if (!d) {
        m_ready = true;
        return;
    }
    XSetErrorHandler(&ignoreErrors);
    const Window root = DefaultRootWindow(d);
    XSelectInput(d, root, SubstructureRedirectMask | SubstructureNotifyMask);
    XSync(d, False);
    m_running = true; // (another WM would have made the selection fail; none runs on our Xvfb)
    m_ready = true;
    const Atom wmState = XInternAtom(d, "WM_STATE", False), change = XInternAtom(d, "WM_CHANGE_STATE", False);
    std::set<Window> iconic;
    auto setState = [&](Window w, long state) {
        long data[2] = {state, long(None)};
        XChangeProperty(d, w, wmState, wmState, 32, PropModeReplace, reinterpret_cast<unsigned char*>(data), 2);
    };
    while (!m_stop.load()) {
        while (XPending(d) > 0) {
            XEvent e;
            XNextEvent(d, &e);
            if (e.type == MapRequest) {
                const Window w = e.xmaprequest.window;
                if (iconic.erase(w)) m_restored++;
                setState(w, NormalState);
                XMapWindow(d, w);
            } else if (e.type == ConfigureRequest) {
                const XConfigureRequestEvent& r = e.xconfigurerequest;
                XWindowChanges c{r.x, r.y, r.width, r.height, r.border_width, r.above, r.detail};
                XConfigureWindow(d, r.window, unsigned(r.value_mask), &c);
            } else if (e.type == ClientMessage && e.xclient.message_type == change && e.xclient.data.l[0] == IconicState) {
                const Window w = e.xclient.window;
                iconic.insert(w);
                setState(w, IconicState);
                XUnmapWindow(d, w);
                m_iconified++;
            }
        }
        XFlush(d);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    XCloseDisplay(d);
}

} // namespace vitrine::test
