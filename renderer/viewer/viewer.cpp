// The viewer's frame loop (see viewer.h).
#include "vitrine/renderer/viewer.h"

#include "vitrine/colour.h"
#include "vitrine/image.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/renderer/orbit_controller.h"
#include "vitrine/renderer/pick.h"
#include "vitrine/renderer/scene_renderer.h"
#include "vitrine/renderer/swapchain.h"
#include "vitrine/renderer/touch_x11.h"
#include "vitrine/renderer/ui_panel.h"
#include "vitrine/renderer/vk_check.h"
#include "vitrine/renderer/window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>

namespace vitrine::render {
namespace {

constexpr int kFramesInFlight = 2;

struct PerFrame {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    vk::UniqueFence fence;        // signalled when this slot's last submission finished
    vk::UniqueSemaphore acquired; // the swapchain image is ready to be written
    bool timed = false;           // its timestamps hold a finished frame's values
};

class Viewer {
public:
    explicit Viewer(const ViewerOptions& o) : m_o(o), m_settings(o.settings) {}
    ~Viewer() { // also on error paths: the GPU may still use what the members own
        if (!m_ctx) return;
        vkDeviceWaitIdle(m_ctx->device());
        if (m_queries) vkDestroyQueryPool(m_ctx->device(), m_queries, nullptr);
    }
    Viewer(const Viewer&) = delete;
    Viewer& operator=(const Viewer&) = delete;
    Result<ViewerReport> run();

private:
    Result<void> init();
    Result<void> loadLevel(Lod lod, bool deviation);
    Result<void> recreateSwapchain();
    Result<void> drawFrame(bool screenshotFrame);
    void handleKeys(bool& quit);
    void applyGestures(double now, double dt);
    void applyPanel();
    void scriptStep();
    RenderSettings frameSettings() const;
    RenderSettings rendererSettings() const; // what SceneRenderer::create is given
    glm::vec3 defaultKeyDirection() const;
    void autoLod(double frameMs);
    Result<void> writeSwapchainShot();

    ViewerOptions m_o;
    RenderSettings m_settings; // the options' settings; lights/env/exposure edited by the panel
    LodSet m_lods;
    Lod m_lod = Lod::Master;
    bool m_deviation = false;
    bool m_customLightLoaded = false; // the renderer was created with the panel's light
    int m_environmentLoaded = 0;      // the panel's environment choice the renderer was created with

    std::unique_ptr<Window> m_window;
    std::unique_ptr<vk::Context> m_ctx;
    std::unique_ptr<Swapchain> m_swapchain;
    std::unique_ptr<SceneRenderer> m_renderer;
    std::unique_ptr<ScenePicker> m_picker;
    std::array<std::unique_ptr<FrameResources>, kFramesInFlight> m_frameRes;
    std::array<PerFrame, kFramesInFlight> m_frames;
    vk::UniqueCommandPool m_pool;
    VkQueryPool m_queries = VK_NULL_HANDLE;
    double m_timestampNs = 0.0; // ns per tick; 0: no timestamps
    std::unique_ptr<UiPanel> m_ui;
    std::unique_ptr<TouchInput> m_touch;
    GestureRecognizer m_gestures;
    std::optional<OrbitController> m_orbit;
    Kiosk m_kiosk;
    PanelState m_panel;
    PanelState m_applied; // the panel state the renderer reflects
    size_t m_triangles = 0;
    int m_slot = 0;
    bool m_needRecreate = false;
    bool m_autoLod = true;
    int m_slowFrames = 0;
    double m_gpuSum = 0.0;
    int m_gpuCount = 0;
    double m_cpuSum = 0.0;
    int m_iconifyAt = -1;
    int m_turnsSinceIconify = 0;
    bool m_scriptInputDone = false;
    vk::Buffer m_shot; // swapchain readback of the screenshot frame
    ViewerReport m_report;
};

// ---- set-up ---------------------------------------------------------------------------------

Result<void> Viewer::init() {
    auto lods = findLods(m_o.model);
    if (!lods) return lods.error();
    m_lods = *lods;
    m_lod = m_o.lod;
    if (!m_lods.has(m_lod))
        return makeError(m_o.model.string() + ": has no '" + lodName(m_lod) + "' level (expected derived/" + lodName(m_lod) +
                         ".glb beside master.glb)");
    if (m_o.deviation && m_lods.deviation[size_t(m_lod)].empty())
        return makeError(m_o.model.string() + ": level '" + std::string(lodName(m_lod)) + "' has no deviation map (expected " +
                         (m_lod == Lod::Master ? std::string("master_deviation.glb") : "derived/" + std::string(lodName(m_lod)) + "_deviation.glb") +
                         ")");
    m_autoLod = m_o.autoLodMs > 0.0;

    WindowSettings ws;
    ws.width = m_o.settings.width;
    ws.height = m_o.settings.height;
    ws.fullscreen = m_o.fullscreen || m_o.kiosk;
    ws.fitWorkArea = m_o.fitScreen;
    ws.title = "vitrine - " + m_o.model.filename().string();
    auto window = Window::create(ws);
    if (!window) return window.error();
    m_window = std::move(*window);

    vk::ContextSettings cs;
    cs.instanceExtensions = Window::requiredInstanceExtensions();
    cs.swapchain = true;
    Window* w = m_window.get();
    cs.createSurface = [w](VkInstance instance) { return w->createSurface(instance); };
    auto ctx = vk::Context::create(cs);
    if (!ctx) return ctx.error();
    m_ctx = std::move(*ctx);
    if (!m_ctx->surface()) return makeError("cannot create a Vulkan surface for the window");
    m_report.device = m_ctx->deviceName();

    try {
        VkDevice d = m_ctx->device();
        VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pci.queueFamilyIndex = m_ctx->queueFamily();
        VkCommandPool pool;
        VK_CHECK(vkCreateCommandPool(d, &pci, nullptr, &pool));
        m_pool = vk::UniqueCommandPool(d, pool);
        for (PerFrame& f : m_frames) {
            VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
            ai.commandPool = m_pool;
            ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
            ai.commandBufferCount = 1;
            VK_CHECK(vkAllocateCommandBuffers(d, &ai, &f.cmd));
            VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
            fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
            VkFence fence;
            VK_CHECK(vkCreateFence(d, &fci, nullptr, &fence));
            f.fence = vk::UniqueFence(d, fence);
            VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
            VkSemaphore s;
            VK_CHECK(vkCreateSemaphore(d, &sci, nullptr, &s));
            f.acquired = vk::UniqueSemaphore(d, s);
        }
        // GPU timestamps where the queue has them (Vulkan spec §18.5 "Timestamp Queries").
        uint32_t qn = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(m_ctx->physicalDevice(), &qn, nullptr);
        std::vector<VkQueueFamilyProperties> qf(qn);
        vkGetPhysicalDeviceQueueFamilyProperties(m_ctx->physicalDevice(), &qn, qf.data());
        if (qf[m_ctx->queueFamily()].timestampValidBits > 0 && m_ctx->properties().limits.timestampPeriod > 0) {
            VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
            qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
            qi.queryCount = 2 * kFramesInFlight;
            VK_CHECK(vkCreateQueryPool(d, &qi, nullptr, &m_queries));
            m_timestampNs = m_ctx->properties().limits.timestampPeriod;
        }
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("viewer: ") + e.what());
    }

    // Touch: XInput 2.2 on a second X connection; the mouse alone without it.
    std::string why;
    m_touch = TouchInput::open(m_window->x11Display(), m_window->x11Window(), &why);
    m_report.touchAvailable = m_touch && m_touch->touchDevices() > 0;
    m_report.touchNote = !m_touch ? why
                         : m_touch->touchDevices() > 0 ? std::to_string(m_touch->touchDevices()) + " touch device(s)"
                                                       : "XInput 2.2 present but no touch device: mouse only";

    GestureSettings gs;
    gs.contentScale = m_window->contentScale();
    m_gestures = GestureRecognizer(gs);
    m_kiosk = Kiosk(m_o.kioskSettings, m_window->time());

    m_panel.panelVisible = m_o.ui && !m_o.kiosk;
    m_panel.overlayVisible = m_o.ui && !m_o.kiosk;
    m_panel.envIntensity = m_settings.environment.intensity;
    m_panel.envRotationDeg = m_settings.environment.rotationDeg;
    m_panel.exposureStops = m_settings.exposureStops;
    m_panel.toneMapping = int(m_settings.toneMapping);
    m_panel.lod = int(m_lod);
    m_panel.channel = m_o.channel;
    for (int l = 0; l < kLodCount; ++l) m_panel.lodAvailable[size_t(l)] = m_lods.has(Lod(l));

    if (auto r = loadLevel(m_lod, m_o.deviation); !r) return r;
    if (auto r = recreateSwapchain(); !r) return r;
    if (m_o.ui && !m_o.kiosk) {
        auto ui = UiPanel::create(*m_ctx, *m_window, *m_swapchain);
        if (!ui) return ui.error();
        m_ui = std::move(*ui);
    }
    UiPanel* ui = m_ui.get();
    m_window->setGestureSink(&m_gestures, [ui] { return ui && ui->wantsMouse(); });
    m_applied = m_panel;
    return {};
}

RenderSettings Viewer::rendererSettings() const {
    RenderSettings s = m_settings;
    switch (m_panel.environment) {
    case 1: s.environment.kind = EnvironmentSpec::Kind::Studio; break;
    case 2: s.environment.kind = EnvironmentSpec::Kind::Uniform, s.environment.radiance = glm::vec3(kDefaultAmbient); break;
    case 3: s.environment.kind = EnvironmentSpec::Kind::None; break;
    default: break;
    }
    if (m_panel.customLight) {
        // The panel's key light replaces the camera-relative default; keep the default's dim
        // uniform environment so that switching to a custom light changes only the light.
        if (s.environment.kind == EnvironmentSpec::Kind::Default && s.lights.empty()) {
            s.environment.kind = EnvironmentSpec::Kind::Uniform;
            s.environment.radiance = glm::vec3(kDefaultAmbient);
        }
        s.lights.push_back({});
    }
    return s;
}

Result<void> Viewer::loadLevel(Lod lod, bool deviation) {
    const std::filesystem::path file = deviation ? m_lods.deviation[size_t(lod)] : m_lods.files[size_t(lod)];
    if (file.empty()) return makeError(std::string("no ") + (deviation ? "deviation map" : "model") + " for level " + lodName(lod));
    MeshReadOptions ro;
    ro.unitToMm = m_o.unitToMm;
    auto scene = readScene(file, ro);
    if (!scene) return scene.error();
    for (const auto& w : scene->warnings) std::fprintf(stderr, "vitrine view: warning: %s\n", w.c_str());
    if (m_ctx) vkDeviceWaitIdle(m_ctx->device());
    for (auto& f : m_frameRes) f.reset();
    m_renderer.reset();
    RenderSettings rs = rendererSettings();
    if (m_panel.customLight) rs.lights.back() = {m_panel.lightDirection, m_panel.lux, glm::vec3(1.0f)};
    auto renderer = SceneRenderer::create(*m_ctx, *scene, rs);
    if (!renderer) return makeError(file.string() + ": " + renderer.message());
    m_renderer = std::move(*renderer);
    m_customLightLoaded = m_panel.customLight;
    m_environmentLoaded = m_panel.environment;
    m_renderer->setEnvironmentTransform(m_panel.envIntensity, m_panel.envRotationDeg);
    if (!m_renderer->setChannelView(ChannelView(m_panel.channel))) m_panel.channel = 0;
    m_picker = std::make_unique<ScenePicker>(*scene);
    m_triangles = m_picker->triangleCount();
    m_panel.lodTriangles[size_t(lod)] = deviation ? m_panel.lodTriangles[size_t(lod)] : m_triangles;
    m_panel.deviationAvailable = !m_lods.deviation[size_t(lod)].empty();
    m_lod = lod;
    m_deviation = deviation;
    m_panel.lod = int(lod);
    m_panel.deviation = deviation;
    m_panel.deviationRangeMm = deviation ? scene->deviationRangeMm.value_or(0.0f) : 0.0f;
    if (!m_orbit) { // the controller keeps its pose across levels (same object, same bounds to within mm)
        OrbitSettings os;
        if (m_settings.camera.kind == CameraSpec::Kind::Orbit) {
            os.homeAzimuthDeg = m_settings.camera.azimuthDeg;
            os.homeElevationDeg = m_settings.camera.elevationDeg;
            os.yfovDeg = m_settings.camera.yfovDeg;
        }
        auto orbit = OrbitController::create(m_renderer->framing().bounds, os);
        if (!orbit) return makeError(file.string() + ": " + orbit.message());
        m_orbit = std::move(*orbit);
        m_orbit->resetToHome(false);
    }
    if (m_swapchain)
        for (auto& f : m_frameRes) {
            auto fr = m_renderer->createFrame(m_swapchain->extent());
            if (!fr) return fr.error();
            f = std::move(*fr);
        }
    return {};
}

Result<void> Viewer::recreateSwapchain() {
    vkDeviceWaitIdle(m_ctx->device());
    for (auto& f : m_frameRes) f.reset();
    auto sc = Swapchain::create(*m_ctx, m_window->framebufferSize(), m_o.vsync, m_swapchain.get());
    if (!sc) return sc.error();
    m_swapchain = std::move(*sc);
    m_report.swapchainCreations++;
    m_report.presentMode = presentModeName(m_swapchain->presentMode());
    for (auto& f : m_frameRes) {
        auto fr = m_renderer->createFrame(m_swapchain->extent());
        if (!fr) return fr.error();
        f = std::move(*fr);
    }
    if (m_ui)
        if (auto r = m_ui->setSwapchain(*m_swapchain); !r) return r;
    if (m_orbit) m_orbit->setViewport(int(m_swapchain->extent().width), int(m_swapchain->extent().height));
    m_needRecreate = false;
    return {};
}

// ---- per frame ------------------------------------------------------------------------------

glm::vec3 Viewer::defaultKeyDirection() const {
    // scene_renderer.cpp's default key: camera-space (0.5, -0.6, -1), from the upper left.
    auto cam = resolveCamera(m_renderer->framing(), m_orbit->cameraSpec(), 1.0f);
    if (!cam) return glm::normalize(glm::vec3(0.3f, -0.6f, -0.7f));
    return glm::normalize(glm::transpose(glm::mat3(cam->view)) * glm::vec3(0.5f, -0.6f, -1.0f));
}

RenderSettings Viewer::frameSettings() const {
    RenderSettings s = rendererSettings();
    if (m_panel.customLight) {
        const auto rgb = m_panel.useKelvin ? colour::cctToLinearSrgb(m_panel.kelvin) : colour::Vec3{1.0, 1.0, 1.0};
        s.lights.back() = {m_panel.lightDirection, m_panel.lux, glm::vec3(float(rgb[0]), float(rgb[1]), float(rgb[2]))};
    }
    s.exposureStops = m_panel.exposureStops;
    s.toneMapping = ToneMapping(m_panel.toneMapping);
    s.camera = m_orbit->cameraSpec();
    s.width = int(m_swapchain->extent().width);
    s.height = int(m_swapchain->extent().height);
    return s;
}

void Viewer::handleKeys(bool& quit) {
    const bool uiKeys = m_ui && m_ui->wantsKeyboard();
    for (const KeyStroke& k : m_window->takeKeys()) {
        ViewerAction a = ViewerAction::Gesture;
        const bool ctrlAlt = (k.mods & GLFW_MOD_CONTROL) && (k.mods & GLFW_MOD_ALT);
        if (k.key == GLFW_KEY_Q && ctrlAlt) a = ViewerAction::OperatorQuit;
        else if (k.key == GLFW_KEY_ESCAPE) a = ViewerAction::Quit;
        else if (uiKeys) continue;
        else if (k.key == GLFW_KEY_TAB) a = ViewerAction::ShowPanel;
        else if (k.key == GLFW_KEY_F11) a = ViewerAction::LeaveFullscreen;
        else if (k.key == GLFW_KEY_R) a = ViewerAction::ResetView;
        if (m_o.kiosk && !kioskPermits(a)) continue;
        switch (a) {
        case ViewerAction::OperatorQuit:
        case ViewerAction::Quit: quit = true; break;
        case ViewerAction::ShowPanel: m_panel.panelVisible = m_ui && !m_panel.panelVisible; break;
        case ViewerAction::LeaveFullscreen: {
            GLFWwindow* h = m_window->handle();
            if (GLFWmonitor* mon = glfwGetWindowMonitor(h)) {
                (void)mon;
                glfwSetWindowMonitor(h, nullptr, 50, 50, m_o.settings.width, m_o.settings.height, GLFW_DONT_CARE);
            } else if (GLFWmonitor* p = glfwGetPrimaryMonitor()) {
                const GLFWvidmode* mode = glfwGetVideoMode(p);
                glfwSetWindowMonitor(h, p, 0, 0, mode->width, mode->height, mode->refreshRate);
            }
            break;
        }
        case ViewerAction::ResetView: m_orbit->resetToHome(true); break;
        default:
            if (k.key >= GLFW_KEY_1 && k.key < GLFW_KEY_1 + kLodCount && m_lods.has(Lod(k.key - GLFW_KEY_1))) {
                m_panel.lod = k.key - GLFW_KEY_1;
            } else if (k.key == GLFW_KEY_O && m_ui) {
                m_panel.overlayVisible = !m_panel.overlayVisible;
            }
        }
    }
}

void Viewer::applyGestures(double now, double dt) {
    GestureOutput g = m_gestures.take();
    const bool input = m_window->anyInputSinceLastCall() || g.anyInput;
    if (input) m_kiosk.noteInput(now);
    m_orbit->apply(g);
    if (g.frameAtPx) {
        const OrbitController::Ray ray = m_orbit->rayThrough(*g.frameAtPx);
        const auto hit = m_picker->pick(ray.originMm, ray.direction);
        m_orbit->framePoint(hit ? *hit : m_orbit->pointOnTargetPlane(*g.frameAtPx));
    }
    if (g.lightRotationDeg != 0.0f && std::isfinite(g.lightRotationDeg)) {
        if (!m_panel.customLight) {
            m_panel.customLight = true;
            m_panel.lightDirection = defaultKeyDirection();
        }
        // Counter-clockwise on screen turns the light counter-clockwise seen from above (+Y).
        const glm::mat4 rot = glm::rotate(glm::mat4(1.0f), glm::radians(g.lightRotationDeg), glm::vec3(0, 1, 0));
        m_panel.lightDirection = glm::normalize(glm::vec3(rot * glm::vec4(m_panel.lightDirection, 0.0f)));
    }
    if (m_o.kiosk) {
        const KioskOutput k = m_kiosk.update(now);
        if (k.returnHome) m_orbit->resetToHome(true);
        if (k.azimuthDeltaDeg != 0.0f) m_orbit->orbit(k.azimuthDeltaDeg, 0.0f);
    }
    m_orbit->update(dt);
}

void Viewer::applyPanel() {
    PanelState& p = m_panel;
    if (p.lod != m_applied.lod) m_autoLod = false; // the operator's choice wins over the automatic switch
    const bool reload = p.lod != int(m_lod) || p.deviation != m_deviation || p.customLight != m_customLightLoaded ||
                        p.environment != m_environmentLoaded;
    if (reload) {
        const Lod lod = Lod(p.lod);
        const bool dev = p.deviation && !m_lods.deviation[size_t(lod)].empty();
        if (auto r = loadLevel(lod, dev); !r) {
            p.message = r.message();
            p.lod = int(m_lod);
            p.deviation = m_deviation;
            p.customLight = m_customLightLoaded;
            p.environment = m_environmentLoaded;
        }
    }
    if (p.envIntensity != m_applied.envIntensity || p.envRotationDeg != m_applied.envRotationDeg)
        m_renderer->setEnvironmentTransform(p.envIntensity, p.envRotationDeg);
    if (p.channel != m_applied.channel && !m_renderer->setChannelView(ChannelView(p.channel))) {
        p.message = "wireframe needs the fillModeNonSolid device feature";
        p.channel = m_applied.channel;
    }
    if (p.shotRequested) {
        p.shotRequested = false;
        RenderSettings s = frameSettings();
        s.width = p.shotWidth;
        s.height = p.shotHeight;
        vkDeviceWaitIdle(m_ctx->device());
        auto img = m_renderer->renderToImage(s);
        if (!img) p.message = "screenshot: " + img.message();
        else if (auto w = writeImage(p.shotPath, *img); !w) p.message = "screenshot: " + w.message();
        else p.message = "wrote " + p.shotPath + " (" + std::to_string(s.width) + "x" + std::to_string(s.height) + ")";
        std::fprintf(stderr, "vitrine view: %s\n", p.message.c_str());
    }
    m_applied = p;
}

void Viewer::autoLod(double frameMs) {
    if (!m_autoLod) return;
    m_slowFrames = frameMs > m_o.autoLodMs ? m_slowFrames + 1 : 0;
    if (m_slowFrames < m_o.autoLodFrames) return;
    m_slowFrames = 0;
    const auto next = m_lods.lighter(m_lod);
    if (!next) return;
    const Lod from = m_lod;
    const size_t fromTris = m_triangles;
    if (auto r = loadLevel(*next, false); !r) {
        std::fprintf(stderr, "vitrine view: automatic LoD switch failed: %s\n", r.message().c_str());
        m_autoLod = false;
        return;
    }
    char msg[256];
    std::snprintf(msg, sizeof msg, "%s (%zu triangles) took %.1f ms per frame (over %.1f ms for %d frames): switched to %s (%zu triangles)",
                  lodName(from), fromTris, frameMs, m_o.autoLodMs, m_o.autoLodFrames, lodName(*next), m_triangles);
    std::fprintf(stderr, "vitrine view: %s\n", msg);
    m_panel.notice = msg;
    m_applied.lod = m_panel.lod;
    m_report.lodSwitches.push_back(msg);
}

void Viewer::scriptStep() {
    const int n = m_report.frames;
    if (n == 1 && m_scriptInputDone == false) {
        m_scriptInputDone = true;
        const VkExtent2D e = m_swapchain->extent();
        const glm::vec2 c(0.5f * float(e.width), 0.5f * float(e.height));
        const double t = m_window->time();
        if (m_o.testScript.find("drag") != std::string::npos) {
            m_gestures.mouseButton(MouseButton::Left, true, c, t);
            for (int i = 1; i <= 5; ++i) m_gestures.mouseMove(c + glm::vec2(20.0f * float(i), 0.0f), t + 0.01 * i);
            m_gestures.mouseButton(MouseButton::Left, false, c + glm::vec2(100.0f, 0.0f), t + 0.45);
        }
        if (m_o.testScript.find("wheel") != std::string::npos) m_gestures.wheel(2.0f, c, t + 0.5);
        if (m_o.testScript.find("twist") != std::string::npos) { // two fingers turning 30 deg counter-clockwise
            auto at = [&](float deg) {
                const float r = glm::radians(deg);
                const glm::vec2 e{60.0f * std::cos(r), -60.0f * std::sin(r)};
                return std::array<glm::vec2, 2>{c - e, c + e};
            };
            for (int f = 0; f < 2; ++f) m_gestures.touch({f + 1, TouchPhase::Down, at(0.0f)[size_t(f)], t});
            for (int i = 1; i <= 6; ++i)
                for (int f = 0; f < 2; ++f) m_gestures.touch({f + 1, TouchPhase::Move, at(5.0f * float(i))[size_t(f)], t + 0.05 * i});
            for (int f = 0; f < 2; ++f) m_gestures.touch({f + 1, TouchPhase::Up, at(30.0f)[size_t(f)], t + 0.6});
        }
        if (m_o.testScript.find("panelshot") != std::string::npos && !m_o.screenshot.empty()) { // the panel's button
            m_panel.shotRequested = true;
            m_panel.shotWidth = int(2 * e.width);
            m_panel.shotHeight = int(2 * e.height);
            m_panel.shotPath = (m_o.screenshot.parent_path() / (m_o.screenshot.stem().string() + "_panel.png")).string();
        }
        if (m_o.testScript.find("studio") != std::string::npos) m_panel.environment = 1; // the panel's environment choice
        if (m_o.testScript.find("esc") != std::string::npos) m_window->injectKey({GLFW_KEY_ESCAPE, 0});
        if (m_o.testScript.find("chord") != std::string::npos) m_window->injectKey({GLFW_KEY_Q, GLFW_MOD_CONTROL | GLFW_MOD_ALT});
        if (m_o.testScript.find("dblclick") != std::string::npos)
            for (double dt : {0.6, 0.7}) {
                m_gestures.mouseButton(MouseButton::Left, true, c, t + dt);
                m_gestures.mouseButton(MouseButton::Left, false, c, t + dt + 0.05);
            }
    }
    const int quarter = std::max(1, m_o.frames / 4), half = std::max(2, m_o.frames / 2);
    if (m_o.testScript.find("resize") != std::string::npos) {
        if (n == quarter) m_window->setSize(std::max(1, m_o.settings.width * 3 / 4), std::max(1, m_o.settings.height * 2 / 3));
        if (n == half) m_window->setSize(m_o.settings.width, m_o.settings.height);
    }
    if (m_o.testScript.find("minimise") != std::string::npos) {
        if (n == quarter + 1 && m_iconifyAt < 0) {
            m_window->iconify();
            m_iconifyAt = n;
        }
        // Restore after 6 loop turns, rendered or not (with a window manager an iconified window
        // renders nothing, so frames do not advance meanwhile).
        if (m_iconifyAt >= 0 && ++m_turnsSinceIconify >= 6) {
            m_window->restore();
            m_iconifyAt = -2;
        }
    }
}

Result<void> Viewer::drawFrame(bool screenshotFrame) {
    VkDevice d = m_ctx->device();
    PerFrame& f = m_frames[size_t(m_slot)];
    try {
        VkFence fence = f.fence;
        VK_CHECK(vkWaitForFences(d, 1, &fence, VK_TRUE, UINT64_MAX));
        if (f.timed && m_queries) {
            uint64_t ts[2];
            if (vkGetQueryPoolResults(d, m_queries, uint32_t(2 * m_slot), 2, sizeof ts, ts, sizeof(uint64_t),
                                      VK_QUERY_RESULT_64_BIT) == VK_SUCCESS) {
                m_panel.gpuMs = double(ts[1] - ts[0]) * m_timestampNs * 1e-6;
                m_gpuSum += m_panel.gpuMs;
                m_gpuCount++;
            }
        }
        uint32_t index = 0;
        VkResult acq = vkAcquireNextImageKHR(d, m_swapchain->handle(), UINT64_MAX, f.acquired, VK_NULL_HANDLE, &index);
        if (acq == VK_ERROR_OUT_OF_DATE_KHR) {
            m_needRecreate = true;
            return {};
        }
        if (acq != VK_SUBOPTIMAL_KHR) VK_CHECK(acq);
        const double cpu0 = m_window->time();
        const RenderSettings s = frameSettings();
        if (m_ui) {
            auto cam = resolveCamera(m_renderer->framing(), s.camera, float(s.width) / float(s.height));
            m_panel.triangles = m_triangles;
            m_ui->build(m_panel, cam ? glm::transpose(glm::mat3(cam->view)) : glm::mat3(1.0f));
        }
        VK_CHECK(vkResetFences(d, 1, &fence));
        VK_CHECK(vkResetCommandBuffer(f.cmd, 0));
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        VK_CHECK(vkBeginCommandBuffer(f.cmd, &bi));
        if (m_queries) {
            vkCmdResetQueryPool(f.cmd, m_queries, uint32_t(2 * m_slot), 2);
            vkCmdWriteTimestamp2(f.cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, m_queries, uint32_t(2 * m_slot));
        }
        RenderTarget t;
        t.image = m_swapchain->image(index);
        t.view = m_swapchain->view(index);
        t.format = m_swapchain->format();
        t.extent = m_swapchain->extent();
        t.srcStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT; // where the submit waits for the acquire
        if (m_ui) { // the UI pass continues from the attachment and ends in PRESENT_SRC
            t.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            t.dstStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
            t.dstAccess = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
        } else {
            t.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
            t.dstStage = VK_PIPELINE_STAGE_2_NONE;
            t.dstAccess = VK_ACCESS_2_NONE;
        }
        if (auto r = m_renderer->recordFrame(f.cmd, *m_frameRes[size_t(m_slot)], t, s); !r) {
            VK_CHECK(vkEndCommandBuffer(f.cmd));
            return r;
        }
        if (m_ui) m_ui->record(f.cmd, index);
        if (screenshotFrame && m_swapchain->readable()) {
            const VkExtent2D e = m_swapchain->extent();
            m_shot = vk::createBuffer(*m_ctx, VkDeviceSize(e.width) * e.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
            vk::imageBarrier(f.cmd, t.image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                             VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
            VkBufferImageCopy copy{};
            copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            copy.imageExtent = {e.width, e.height, 1};
            vkCmdCopyImageToBuffer(f.cmd, t.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, m_shot.buffer, 1, &copy);
            vk::imageBarrier(f.cmd, t.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                             VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE);
            VkMemoryBarrier2 hb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
            hb.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
            hb.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
            hb.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
            hb.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
            VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
            dep.memoryBarrierCount = 1;
            dep.pMemoryBarriers = &hb;
            vkCmdPipelineBarrier2(f.cmd, &dep);
        }
        if (m_queries) vkCmdWriteTimestamp2(f.cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, m_queries, uint32_t(2 * m_slot + 1));
        VK_CHECK(vkEndCommandBuffer(f.cmd));

        VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
        wait.semaphore = f.acquired;
        wait.stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
        VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
        signal.semaphore = m_swapchain->renderDone(index);
        signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
        cbi.commandBuffer = f.cmd;
        VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
        si.waitSemaphoreInfoCount = 1;
        si.pWaitSemaphoreInfos = &wait;
        si.commandBufferInfoCount = 1;
        si.pCommandBufferInfos = &cbi;
        si.signalSemaphoreInfoCount = 1;
        si.pSignalSemaphoreInfos = &signal;
        VK_CHECK(vkQueueSubmit2(m_ctx->queue(), 1, &si, fence));
        f.timed = m_queries != VK_NULL_HANDLE;
        // CPU time: building the UI, recording and submitting (not the present, which on lavapipe
        // waits for the software rendering to finish).
        m_panel.cpuMs = (m_window->time() - cpu0) * 1e3;
        m_cpuSum += m_panel.cpuMs;

        VkSemaphore done = m_swapchain->renderDone(index);
        VkSwapchainKHR sc = m_swapchain->handle();
        VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
        pi.waitSemaphoreCount = 1;
        pi.pWaitSemaphores = &done;
        pi.swapchainCount = 1;
        pi.pSwapchains = &sc;
        pi.pImageIndices = &index;
        const VkResult pres = vkQueuePresentKHR(m_ctx->queue(), &pi);
        if (pres == VK_ERROR_OUT_OF_DATE_KHR || pres == VK_SUBOPTIMAL_KHR || acq == VK_SUBOPTIMAL_KHR) m_needRecreate = true;
        else VK_CHECK(pres);
        m_report.frames++;
        m_report.lastExtent = m_swapchain->extent();
        m_slot = (m_slot + 1) % kFramesInFlight;
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("viewer: ") + e.what());
    }
    return {};
}

Result<void> Viewer::writeSwapchainShot() {
    vkDeviceWaitIdle(m_ctx->device());
    const VkExtent2D e = m_report.lastExtent;
    ImageData img(int(e.width), int(e.height), 3, PixelType::U8);
    const auto* src = static_cast<const uint8_t*>(m_shot.mapped);
    const bool bgra = m_swapchain->format() == VK_FORMAT_B8G8R8A8_UNORM;
    for (size_t i = 0, n = size_t(e.width) * e.height; i < n; ++i)
        for (int c = 0; c < 3; ++c) img.bytes[i * 3 + size_t(c)] = src[i * 4 + size_t(bgra ? 2 - c : c)];
    if (auto w = writeImage(m_o.screenshot, img); !w) return w.error();
    return {};
}

Result<ViewerReport> Viewer::run() {
    if (auto r = init(); !r) return r.error();
    double last = m_window->time();
    bool quit = false;
    while (!quit) {
        glfwPollEvents();
        if (m_touch) m_touch->poll(m_gestures, m_window->time());
        handleKeys(quit);
        if (m_window->closeRequested()) {
            if (m_o.kiosk) m_window->cancelClose(); // kioskPermits(Quit) is false: the close button is refused
            else quit = true;
        }
        if (quit) break;
        if (m_o.frames > 0) scriptStep();
        const VkExtent2D fb = m_window->framebufferSize();
        // Minimised: render nothing, wait for events. On X11 an iconified window keeps its size (the
        // window manager only unmaps it), so the iconified state is checked as well as a 0x0 framebuffer.
        if (fb.width == 0 || fb.height == 0 || m_window->iconified()) {
            m_report.minimisedFrames++;
            glfwWaitEventsTimeout(0.05);
            if (m_o.frames > 0 && m_report.minimisedFrames > 200) return makeError("the window stayed minimised");
            continue;
        }
        const VkExtent2D se = m_swapchain->extent();
        if (m_needRecreate || fb.width != se.width || fb.height != se.height)
            if (auto r = recreateSwapchain(); !r) return r.error();
        // Scripted runs advance the animation clock by kScriptDt per frame, so that eased moves end
        // the same way on a 60 Hz GPU and on lavapipe.
        constexpr double kScriptDt = 0.1;
        const bool scripted = m_o.frames > 0 && !m_o.testScript.empty();
        const double now = scripted ? last + kScriptDt : m_window->time();
        const double dt = now - last;
        last = now;
        applyGestures(now, dt);
        applyPanel();
        const bool shot = m_o.frames > 0 && !m_o.screenshot.empty() && m_report.frames == m_o.frames - 1;
        const int before = m_report.frames;
        if (auto r = drawFrame(shot); !r) return r.error();
        if (m_report.frames == before) continue; // out of date: recreate and try again
        autoLod(m_panel.gpuMs >= 0 ? m_panel.gpuMs : dt * 1e3);
        if (m_o.frames > 0 && m_report.frames >= m_o.frames) break;
    }
    vkDeviceWaitIdle(m_ctx->device());
    if (!m_o.screenshot.empty()) {
        if (m_shot.mapped) {
            if (auto r = writeSwapchainShot(); !r) return r.error();
        } else { // the surface does not allow TRANSFER_SRC: render the same view headless
            std::fprintf(stderr, "vitrine view: the swapchain cannot be read back; the screenshot is rendered offscreen\n");
            auto img = m_renderer->renderToImage(frameSettings());
            if (!img) return img.error();
            if (auto w = writeImage(m_o.screenshot, *img); !w) return w.error();
        }
    }
    m_report.meanGpuMs = m_gpuCount ? m_gpuSum / m_gpuCount : -1.0;
    m_report.meanCpuMs = m_report.frames ? m_cpuSum / m_report.frames : 0.0;
    m_report.finalLod = m_lod;
    m_report.deviationRangeMm = m_deviation ? m_panel.deviationRangeMm : -1.0f;
    m_report.azimuthDeg = m_orbit->azimuthDeg();
    m_report.elevationDeg = m_orbit->elevationDeg();
    m_report.distanceMm = m_orbit->distanceMm();
    m_report.targetMm = m_orbit->targetMm();
    m_report.customLight = m_panel.customLight;
    m_report.lightDirection = m_panel.lightDirection;
    m_ui.reset();
    m_renderer.reset();
    for (auto& f : m_frameRes) f.reset();
    if (m_queries) vkDestroyQueryPool(m_ctx->device(), m_queries, nullptr);
    m_queries = VK_NULL_HANDLE;
    m_swapchain.reset();
    m_report.validationMessages = m_ctx->validationMessages();
    return m_report;
}

} // namespace

Result<ViewerReport> runViewer(const ViewerOptions& options) {
    Viewer v(options);
    return v.run();
}

} // namespace vitrine::render
