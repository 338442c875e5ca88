// Dear ImGui panel and overlay (see ui_panel.h).
#include "vitrine/renderer/ui_panel.h"

#include "vitrine/renderer/vk_check.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vitrine::render {
namespace {
void checkImGuiVk(VkResult r) {
    if (r < 0) std::fprintf(stderr, "vitrine view: ImGui Vulkan backend: %s\n", vk::resultName(r));
}

// A light-direction widget: the visible hemisphere of a sphere in camera space; dragging puts the
// light where the cursor is on the sphere (the light shines from there towards the object).
bool lightSphere(glm::vec3& travelWorld, const glm::mat3& camToWorld, float size) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##lightsphere", ImVec2(size, size));
    const float r = 0.5f * size;
    const ImVec2 c(p0.x + r, p0.y + r);
    dl->AddCircleFilled(c, r, IM_COL32(60, 60, 70, 255), 48);
    dl->AddCircle(c, r, IM_COL32(200, 200, 200, 255), 48);
    bool changed = false;
    if (ImGui::IsItemActive()) {
        const ImVec2 m = ImGui::GetIO().MousePos;
        glm::vec2 d((m.x - c.x) / r, -(m.y - c.y) / r);
        if (glm::length(d) > 0.999f) d = glm::normalize(d) * 0.999f;
        const glm::vec3 fromCam(d.x, d.y, std::sqrt(std::max(0.0f, 1.0f - glm::dot(d, d))));
        travelWorld = -glm::normalize(camToWorld * fromCam);
        changed = true;
    }
    const glm::vec3 fromCam = glm::transpose(camToWorld) * -travelWorld; // world -> camera
    const ImVec2 dot(c.x + fromCam.x * r, c.y - fromCam.y * r);
    dl->AddCircleFilled(dot, 5.0f, fromCam.z >= 0 ? IM_COL32(255, 220, 120, 255) : IM_COL32(120, 100, 60, 255));
    return changed;
}
} // namespace

Result<std::unique_ptr<UiPanel>> UiPanel::create(vk::Context& ctx, Window& window, const Swapchain& swapchain) {
    std::unique_ptr<UiPanel> ui(new UiPanel());
    ui->m_ctx = &ctx;
    try {
        VkAttachmentDescription att{};
        att.format = swapchain.format();
        att.samples = VK_SAMPLE_COUNT_1_BIT;
        att.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
        att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        att.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        att.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        att.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        att.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkSubpassDescription sub{};
        sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sub.colorAttachmentCount = 1;
        sub.pColorAttachments = &ref;
        VkSubpassDependency dep{};
        dep.srcSubpass = VK_SUBPASS_EXTERNAL;
        dep.dstSubpass = 0;
        dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT; // the output pass's writes
        dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        dep.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
        rp.attachmentCount = 1;
        rp.pAttachments = &att;
        rp.subpassCount = 1;
        rp.pSubpasses = &sub;
        rp.dependencyCount = 1;
        rp.pDependencies = &dep;
        VK_CHECK(vkCreateRenderPass(ctx.device(), &rp, nullptr, &ui->m_renderPass));

        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
        VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        pci.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
        pci.maxSets = 4;
        pci.poolSizeCount = 1;
        pci.pPoolSizes = &size;
        VkDescriptorPool pool;
        VK_CHECK(vkCreateDescriptorPool(ctx.device(), &pci, nullptr, &pool));
        ui->m_pool = vk::UniqueDescriptorPool(ctx.device(), pool);

        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ui->m_imguiContext = true;
        ImGui::GetIO().IniFilename = nullptr; // no imgui.ini beside the visitor's working directory
        ImGui::StyleColorsDark();
        ImGui::GetStyle().ScaleAllSizes(window.contentScale());
        ImGui::GetIO().FontGlobalScale = window.contentScale();
        ImGui_ImplGlfw_InitForVulkan(window.handle(), true); // chains to Window's callbacks
        ui->m_glfw = true;
        ImGui_ImplVulkan_InitInfo ii{};
        ii.Instance = ctx.instance();
        ii.PhysicalDevice = ctx.physicalDevice();
        ii.Device = ctx.device();
        ii.QueueFamily = ctx.queueFamily();
        ii.Queue = ctx.queue();
        ii.DescriptorPool = ui->m_pool;
        ii.MinImageCount = uint32_t(std::max<size_t>(2, swapchain.imageCount()));
        ii.ImageCount = uint32_t(std::max<size_t>(2, swapchain.imageCount()));
        ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
        ii.CheckVkResultFn = &checkImGuiVk;
        if (!ImGui_ImplVulkan_Init(&ii, ui->m_renderPass)) return makeError("ImGui: the Vulkan backend failed to initialise");
        ui->m_vulkan = true;
        ctx.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
        ImGui_ImplVulkan_DestroyFontUploadObjects();
        if (auto r = ui->setSwapchain(swapchain); !r) return r.error();
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("ImGui panel: ") + e.what());
    }
    return ui;
}

void UiPanel::destroyFramebuffers() {
    for (VkFramebuffer f : m_framebuffers) vkDestroyFramebuffer(m_ctx->device(), f, nullptr);
    m_framebuffers.clear();
}

UiPanel::~UiPanel() {
    vkDeviceWaitIdle(m_ctx->device());
    if (m_vulkan) ImGui_ImplVulkan_Shutdown();
    if (m_glfw) ImGui_ImplGlfw_Shutdown();
    if (m_imguiContext) ImGui::DestroyContext();
    destroyFramebuffers();
    if (m_renderPass) vkDestroyRenderPass(m_ctx->device(), m_renderPass, nullptr);
}

Result<void> UiPanel::setSwapchain(const Swapchain& sc) {
    destroyFramebuffers();
    m_extent = sc.extent();
    try {
        for (size_t i = 0; i < sc.imageCount(); ++i) {
            VkImageView v = sc.view(i);
            VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
            fi.renderPass = m_renderPass;
            fi.attachmentCount = 1;
            fi.pAttachments = &v;
            fi.width = m_extent.width;
            fi.height = m_extent.height;
            fi.layers = 1;
            VkFramebuffer f;
            VK_CHECK(vkCreateFramebuffer(m_ctx->device(), &fi, nullptr, &f));
            m_framebuffers.push_back(f);
        }
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("ImGui panel: ") + e.what());
    }
    ImGui_ImplVulkan_SetMinImageCount(uint32_t(std::max<size_t>(2, sc.imageCount())));
    return {};
}

bool UiPanel::wantsMouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool UiPanel::wantsKeyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

void UiPanel::build(PanelState& s, const glm::mat3& camToWorld) {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const float scale = ImGui::GetIO().FontGlobalScale;
    if (s.overlayVisible) {
        ImGui::SetNextWindowPos(ImVec2(float(m_extent.width) - 10.0f, float(m_extent.height) - 10.0f), ImGuiCond_Always, ImVec2(1.0f, 1.0f));
        ImGui::SetNextWindowBgAlpha(0.5f);
        ImGui::Begin("##overlay", nullptr,
                     ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                         ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoFocusOnAppearing);
        ImGui::Text("CPU %.2f ms", s.cpuMs);
        if (s.gpuMs >= 0) ImGui::Text("GPU %.2f ms", s.gpuMs);
        else ImGui::TextUnformatted("GPU: no timestamps");
        ImGui::Text("%s, %zu triangles", lodName(Lod(s.lod)), s.triangles);
        if (!s.notice.empty()) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s", s.notice.c_str());
        ImGui::End();
    }
    if (s.panelVisible) {
        ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(std::min(320.0f * scale, 0.45f * float(m_extent.width)), 0), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowCollapsed(m_extent.width < 800, ImGuiCond_FirstUseEver); // small windows: the model first
        ImGui::Begin("Vitrine (Tab hides)");
        if (ImGui::CollapsingHeader("Light", ImGuiTreeNodeFlags_DefaultOpen)) {
            ImGui::Checkbox("custom key light", &s.customLight);
            if (s.customLight) {
                lightSphere(s.lightDirection, camToWorld, 120.0f * scale);
                ImGui::SliderFloat("illuminance (lux)", &s.lux, 0.0f, 50.0f, "%.2f");
                ImGui::Checkbox("colour temperature", &s.useKelvin);
                if (s.useKelvin) ImGui::SliderFloat("(K)", &s.kelvin, 1000.0f, 20000.0f, "%.0f K");
            } else {
                ImGui::TextWrapped("default: pi lux from the camera's upper left (or the file's lights)");
            }
        }
        if (ImGui::CollapsingHeader("Environment", ImGuiTreeNodeFlags_DefaultOpen)) {
            const char* envs[] = {"as started", "studio (built-in)", "uniform grey", "none (black)"};
            ImGui::Combo("environment", &s.environment, envs, 4);
            ImGui::SliderFloat("intensity", &s.envIntensity, 0.0f, 4.0f);
            ImGui::SliderFloat("rotation (deg)", &s.envRotationDeg, -180.0f, 180.0f);
        }
        if (ImGui::CollapsingHeader("Output", ImGuiTreeNodeFlags_DefaultOpen)) {
            ImGui::SliderFloat("exposure (EV)", &s.exposureStops, -6.0f, 6.0f, "%.2f");
            const char* tones[] = {"calibrated (exact sRGB)", "Khronos PBR Neutral", "ACES (Hill)"};
            ImGui::Combo("tone mapping", &s.toneMapping, tones, 3);
        }
        if (ImGui::CollapsingHeader("Model", ImGuiTreeNodeFlags_DefaultOpen)) {
            for (int l = 0; l < kLodCount; ++l) {
                if (!s.lodAvailable[size_t(l)]) continue;
                char label[64];
                if (s.lodTriangles[size_t(l)]) std::snprintf(label, sizeof label, "%s (%zu triangles)", lodName(Lod(l)), s.lodTriangles[size_t(l)]);
                else std::snprintf(label, sizeof label, "%s", lodName(Lod(l)));
                ImGui::RadioButton(label, &s.lod, l);
            }
            if (s.deviationAvailable) ImGui::Checkbox("deviation colours", &s.deviation);
            if (s.deviation && s.deviationRangeMm > 0) { // the scale, as the report states it (mm)
                ImGui::TextColored(ImVec4(0.45f, 0.6f, 1.0f, 1.0f), "blue: %.3g mm inside the master", double(s.deviationRangeMm));
                ImGui::Text("white: on it");
                ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.45f, 1.0f), "red: %.3g mm outside", double(s.deviationRangeMm));
            }
            const char* channels[] = {"shaded", "base colour", "normal", "height", "gloss", "wireframe"};
            ImGui::Combo("channel", &s.channel, channels, 6);
        }
        if (ImGui::CollapsingHeader("Screenshot")) {
            ImGui::InputInt("width", &s.shotWidth);
            ImGui::InputInt("height", &s.shotHeight);
            s.shotWidth = std::clamp(s.shotWidth, 1, 16384);
            s.shotHeight = std::clamp(s.shotHeight, 1, 16384);
            static char path[512];
            if (path[0] == 0) std::snprintf(path, sizeof path, "%s", s.shotPath.c_str());
            ImGui::InputText("file (.png)", path, sizeof path);
            s.shotPath = path;
            if (ImGui::Button("Render screenshot")) s.shotRequested = true;
        }
        if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
        ImGui::End();
    }
    ImGui::Render();
}

void UiPanel::record(VkCommandBuffer cmd, size_t index) {
    VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    bi.renderPass = m_renderPass;
    bi.framebuffer = m_framebuffers[index];
    bi.renderArea = {{0, 0}, m_extent};
    vkCmdBeginRenderPass(cmd, &bi, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
}

} // namespace vitrine::render
