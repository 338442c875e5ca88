#pragma once
// The operator panel and the frame-time overlay of `vitrine view`, drawn with Dear ImGui 1.86
// (Debian libimgui-dev: its GLFW and Vulkan backends are in libimgui.a). ImGui 1.86's Vulkan backend
// needs a VkRenderPass (no dynamic rendering), so the UI is one render pass over the swapchain image
// after the output pass: it loads the image (COLOR_ATTACHMENT_OPTIMAL) and leaves it PRESENT_SRC_KHR.
//
// The panel only edits a PanelState; the viewer applies the changes (lights, environment, exposure,
// tone mapping, level of detail, deviation colours, screenshots through renderToImage).
#include "vitrine/renderer/context.h"
#include "vitrine/renderer/lod_set.h"
#include "vitrine/renderer/swapchain.h"
#include "vitrine/renderer/window.h"

#include <glm/glm.hpp>

#include <array>
#include <memory>
#include <string>

namespace vitrine::render {

struct PanelState {
    // Key light (edited when `customLight`; otherwise the renderer's camera-relative default light).
    bool customLight = false;
    glm::vec3 lightDirection{0.3f, -0.6f, -0.7f}; // world, the direction the light travels
    float lux = 3.14159265f;
    bool useKelvin = false;                        // white (1,1,1) unless a colour temperature is chosen
    float kelvin = 5000.0f;                        // colour via vitrine::colour::cctToLinearSrgb
    // Environment: the choice reloads the renderer (the map is prefiltered at load); intensity and rotation
    // apply at once. 0: as started (--env), 1: the built-in studio, 2: uniform grey (radiance 0.25), 3: none.
    int environment = 0;
    float envIntensity = 1.0f;
    float envRotationDeg = 0.0f;
    // Output.
    float exposureStops = 0.0f;
    int toneMapping = 0; // ToneMapping: 0 calibrated, 1 neutral, 2 aces
    // Level of detail.
    int lod = 0;
    std::array<bool, kLodCount> lodAvailable{};
    std::array<size_t, kLodCount> lodTriangles{}; // 0 until that level was loaded
    int channel = 0;                              // ChannelView: shaded, base colour, normal, height, gloss, wireframe
    bool deviation = false;                       // show the level's *_deviation.glb
    bool deviationAvailable = false;
    float deviationRangeMm = 0;                   // the shown map's scale (its glb's asset.extras), 0: unknown
    // Screenshot through the headless path.
    int shotWidth = 3840, shotHeight = 2880;
    bool shotRequested = false;
    std::string shotPath = "vitrine-screenshot.png";
    // Overlay.
    double cpuMs = 0.0, gpuMs = -1.0; // per frame; gpuMs < 0: no timestamps
    size_t triangles = 0;
    std::string notice;   // e.g. the automatic LoD switch
    std::string message;  // the last action's result
    bool panelVisible = true;
    bool overlayVisible = true;
};

class UiPanel {
public:
    // Errors: Vulkan failures while creating the render pass, descriptor pool or font texture.
    static Result<std::unique_ptr<UiPanel>> create(vk::Context& ctx, Window& window, const Swapchain& swapchain);
    ~UiPanel();
    UiPanel(const UiPanel&) = delete;
    UiPanel& operator=(const UiPanel&) = delete;

    // After every swapchain (re)creation. Errors: Vulkan.
    Result<void> setSwapchain(const Swapchain& swapchain);
    // Builds this frame's widgets. camToWorld: the camera's rotation (for the light sphere).
    void build(PanelState& state, const glm::mat3& camToWorld);
    // Records the UI pass into swapchain image `index` (COLOR_ATTACHMENT_OPTIMAL -> PRESENT_SRC_KHR).
    void record(VkCommandBuffer cmd, size_t index);
    bool wantsMouse() const;
    bool wantsKeyboard() const;

private:
    UiPanel() = default;
    vk::Context* m_ctx = nullptr;
    VkRenderPass m_renderPass = VK_NULL_HANDLE;
    vk::UniqueDescriptorPool m_pool;
    std::vector<VkFramebuffer> m_framebuffers;
    VkExtent2D m_extent{};
    bool m_imguiContext = false, m_glfw = false, m_vulkan = false;
    void destroyFramebuffers();
};

} // namespace vitrine::render
