// XInput 2.2 multi-touch (see touch_x11.h). Protocol: XI2proto.txt §4.4 "Touch device support".
#include "vitrine/renderer/touch_x11.h"

#include <X11/Xlib.h>
#include <X11/extensions/XInput2.h>

#include <cstring>

namespace vitrine::render {

std::unique_ptr<TouchInput> TouchInput::open(void* glfwDisplay, unsigned long window, std::string* why) {
    auto fail = [&](const std::string& w) {
        if (why) *why = w;
        return std::unique_ptr<TouchInput>();
    };
    if (!glfwDisplay || !window) return fail("not running on X11");
    Display* theirs = static_cast<Display*>(glfwDisplay);
    Display* dpy = XOpenDisplay(DisplayString(theirs));
    if (!dpy) return fail(std::string("cannot open a second connection to ") + DisplayString(theirs));
    int opcode = 0, event = 0, error = 0;
    int major = 2, minor = 2;
    if (!XQueryExtension(dpy, "XInputExtension", &opcode, &event, &error) || XIQueryVersion(dpy, &major, &minor) != Success ||
        major < 2 || (major == 2 && minor < 2)) {
        XCloseDisplay(dpy);
        return fail("the X server has no XInput 2.2 (touch events)");
    }
    std::unique_ptr<TouchInput> t(new TouchInput());
    t->m_display = dpy;
    t->m_opcode = opcode;
    int n = 0;
    if (XIDeviceInfo* info = XIQueryDevice(dpy, XIAllDevices, &n)) {
        for (int i = 0; i < n; ++i)
            for (int c = 0; c < info[i].num_classes; ++c)
                if (info[i].classes[c]->type == XITouchClass &&
                    reinterpret_cast<XITouchClassInfo*>(info[i].classes[c])->mode == XIDirectTouch)
                    ++t->m_devices;
        XIFreeDeviceInfo(info);
    }
    unsigned char bits[XIMaskLen(XI_LASTEVENT)];
    std::memset(bits, 0, sizeof bits);
    XISetMask(bits, XI_TouchBegin);
    XISetMask(bits, XI_TouchUpdate);
    XISetMask(bits, XI_TouchEnd);
    XIEventMask mask{XIAllMasterDevices, int(sizeof bits), bits};
    XISelectEvents(dpy, Window(window), &mask, 1);
    XSync(dpy, False);
    return t;
}

TouchInput::~TouchInput() {
    if (m_display) XCloseDisplay(static_cast<Display*>(m_display));
}

int TouchInput::poll(GestureRecognizer& gestures, double now) {
    Display* dpy = static_cast<Display*>(m_display);
    int count = 0;
    while (XPending(dpy) > 0) {
        XEvent ev;
        XNextEvent(dpy, &ev);
        XGenericEventCookie* cookie = &ev.xcookie;
        if (cookie->type != GenericEvent || cookie->extension != m_opcode || !XGetEventData(dpy, cookie)) continue;
        if (cookie->evtype == XI_TouchBegin || cookie->evtype == XI_TouchUpdate || cookie->evtype == XI_TouchEnd) {
            const auto* e = static_cast<const XIDeviceEvent*>(cookie->data);
            const double serverS = double(e->time) / 1000.0;
            if (!m_clockSet) {
                m_clockOffset = now - serverS;
                m_clockSet = true;
            }
            TouchEvent t;
            t.id = e->detail; // the touch id, unique while the touch lasts
            t.phase = cookie->evtype == XI_TouchBegin ? TouchPhase::Down
                      : cookie->evtype == XI_TouchEnd ? TouchPhase::Up
                                                      : TouchPhase::Move;
            t.px = glm::vec2(float(e->event_x), float(e->event_y));
            t.time = serverS + m_clockOffset;
            gestures.touch(t);
            ++count;
        }
        XFreeEventData(dpy, cookie);
    }
    return count;
}

} // namespace vitrine::render
