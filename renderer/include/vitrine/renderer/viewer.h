#pragma once
// `vitrine view`: the visitor viewer. A GLFW window with a Vulkan swapchain that shows, through
// SceneRenderer::recordFrame, the same passes `vitrine render` runs offscreen; only the final target
// differs (a swapchain image instead of a readback image), so for the same camera and settings a
// swapchain frame holds the bytes of a png8 render.
//
// Input: mouse (left drag orbits, right/middle drag pans, wheel zooms about the cursor, double click
// frames the point under it) and XInput 2.2 touch (touch_x11.h; the mouse alone where the server has
// no touch device) through GestureRecognizer and OrbitController. A double tap frames the surface
// point under the finger (CPU ray cast, pick.h); a three-finger tap goes home; a two-finger twist
// turns the key light about +Y. Keys: Tab panel, F11 fullscreen, R home, 1-4 master/mid/low/quad,
// O overlay, Esc quit. Kiosk: fullscreen, no panel, turntable after 20 s idle, home after 90 s, no
// quit by touch or Esc; Ctrl+Alt+Q (keyboard only) quits.
// Frames in flight: 2. Present mode: FIFO (vsync) unless vsync is off (MAILBOX, else IMMEDIATE).
// Automatic LoD: when the GPU frame time (else the frame interval) stays above autoLodMs for
// autoLodFrames frames in a row and a lighter level exists, the viewer switches to it and says so
// on stderr and in the overlay. Choosing a level by hand turns the automatic switch off.
#include "vitrine/renderer/kiosk.h"
#include "vitrine/renderer/lod_set.h"
#include "vitrine/renderer/render_settings.h"
#include "vitrine/result.h"

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::render {

struct ViewerOptions {
    std::filesystem::path model;  // a model file, or a package folder (lod_set.h)
    double unitToMm = 1.0;        // PLY/OBJ/STL units
    // Lights, environment, tone mapping, exposure, MSAA as for `vitrine render`; width x height is
    // the window size (screen coordinates). camera: an orbit sets the home azimuth and elevation (the
    // distance is framed); Default is orbit 0,15 (the file's glTF cameras are not used by the viewer).
    RenderSettings settings;
    Lod lod = Lod::Master;
    bool deviation = false;           // open lod's deviation map (derived/<lod>_deviation.glb)
    int channel = 0;                  // ChannelView (scene_renderer.h) to start with
    bool kiosk = false;
    bool fullscreen = false;
    bool fitScreen = false;           // shrink the window to the monitor's work area (the default --size)
    bool vsync = true;
    bool ui = true;                   // the ImGui panel and overlay (never in kiosk mode)
    int frames = 0;                   // > 0: render this many frames, then exit
    std::filesystem::path screenshot; // with frames: the last swapchain image as png8
    // Scripted actions for tests, comma-separated: "resize" (shrink at frames/4, grow back at
    // frames/2), "minimise" (iconify at frames/4 + 1, restore 6 loop turns later), "drag" (at frame 1,
    // synthetic mouse events: a left drag of 100 px to the right that rests 0.4 s before the
    // release, so no fling), "wheel" (at frame 1, two wheel notches at the window's centre) and
    // "dblclick" (at frame 1, a double click at the centre: frames the surface point there) and
    // "twist" (at frame 1, synthetic touches: two fingers turn 30 deg counter-clockwise) and
    // "panelshot" (at frame 1, the panel's screenshot button at twice the window size, written
    // beside `screenshot` as <stem>_panel.png), "esc" and "chord" (at frame 1, the Escape key or
    // Ctrl+Alt+Q, as if typed: kiosk mode ignores Escape). With a
    // script the animation clock advances 0.1 s per frame, whatever the real frame time.
    std::string testScript;
    double autoLodMs = 50.0;          // 0 turns the automatic LoD switch off
    int autoLodFrames = 30;
    KioskSettings kioskSettings;
};

struct ViewerReport {
    int frames = 0;                  // frames presented
    int swapchainCreations = 0;      // the first one included
    int minimisedFrames = 0;         // loop turns skipped while iconified or with a 0x0 framebuffer
    int validationMessages = 0;
    std::string device;
    std::string presentMode;
    VkExtent2D lastExtent{};
    double meanGpuMs = -1.0;         // < 0: no timestamps
    double meanCpuMs = 0.0;          // recording and submission per frame
    bool touchAvailable = false;
    std::string touchNote;           // why touch is not used, or how many touch devices
    std::vector<std::string> lodSwitches; // automatic switches, as printed
    Lod finalLod = Lod::Master;
    float deviationRangeMm = -1;     // >= 0: the last frame showed a deviation map (0: its scale unknown)
    // The orbit camera of the last frame (the CameraSpec conventions; distance and target in mm).
    float azimuthDeg = 0.0f, elevationDeg = 0.0f, distanceMm = 0.0f;
    glm::vec3 targetMm{0.0f};
    bool customLight = false;        // a twist or the panel replaced the default key light
    glm::vec3 lightDirection{0.0f};  // ... travelling along this world direction (pi lux, white unless chosen)
};

// Errors (with the file or the problem named): the model cannot be read, no display, no Vulkan
// device that can present, a screenshot that cannot be written.
Result<ViewerReport> runViewer(const ViewerOptions& options);

} // namespace vitrine::render
