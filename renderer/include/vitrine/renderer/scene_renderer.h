#pragma once
// The one render path, used by `vitrine render` (offscreen) and `vitrine view` (swapchain): a scene
// uploaded once, then frames of  sky -> opaque meshes -> blended meshes  into an HDR target, and an
// output pass (exposure, tone mapping, exact sRGB encoding) into the display-format target.
#include "vitrine/asset.h"
#include "vitrine/image.h"
#include "vitrine/renderer/camera.h"
#include "vitrine/renderer/context.h"
#include "vitrine/renderer/environment.h"
#include "vitrine/renderer/render_settings.h"
#include "vitrine/renderer/resources.h"

#include <memory>

namespace vitrine::render {

// What the mesh pass writes (the viewer's channel views; shared_types.h kView*): the shaded colour, or
// one material input as a linear value through the usual output pass, or lit triangle edges only.
enum class ChannelView { Shaded = 0, BaseColor = 1, Normal = 2, Height = 3, Gloss = 4, Wireframe = 5 };

struct FrameStats {
    size_t drawCalls = 0;
    size_t triangles = 0;
    // Optional GPU timing (bench/frame): when set, recordFrame writes four timestamps into queries
    // firstQuery .. firstQuery + 3 (frame start, after the shadow pass, after the scene pass, after the
    // output pass); the caller resets them beforehand and reads them after the submission.
    VkQueryPool timestamps = VK_NULL_HANDLE;
    uint32_t firstQuery = 0;
};

// The colour image a frame's output pass writes: renderToImage's readback image or a swapchain image.
// The frame takes it from UNDEFINED (its old contents are discarded) after `srcStage` (for a swapchain
// image: the stage at which the submit waits for the acquire semaphore) and leaves it in `finalLayout`,
// with its writes made visible to `dstStage`/`dstAccess`. Formats: R8G8B8A8_UNORM or B8G8R8A8_UNORM
// (png8 and the swapchain: the shader writes the exact sRGB encoding, so both hold the same bytes),
// R16G16B16A16_UNORM (png16), R32G32B32A32_SFLOAT (exr). Usage must include COLOR_ATTACHMENT.
struct RenderTarget {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    VkExtent2D extent{};
    VkPipelineStageFlags2 srcStage = VK_PIPELINE_STAGE_2_NONE;
    VkImageLayout finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    VkPipelineStageFlags2 dstStage = VK_PIPELINE_STAGE_2_COPY_BIT;
    VkAccessFlags2 dstAccess = VK_ACCESS_2_TRANSFER_READ_BIT;
};

// The working images of one frame in flight at one size (HDR radiance, its MSAA source, depth) and
// the output pass's descriptor set. Made by SceneRenderer::createFrame; one per frame in flight, since
// a frame's images are in use until its fence signals. Destroy only when the GPU is done with it.
class FrameResources {
public:
    ~FrameResources();
    VkExtent2D extent() const;
    struct Impl;
    explicit FrameResources(std::unique_ptr<Impl> impl);

private:
    friend class SceneRenderer;
    std::unique_ptr<Impl> m_impl;
};

class SceneRenderer {
public:
    // Uploads the scene and the environment. Errors: bad environment file, Vulkan failures.
    static Result<std::unique_ptr<SceneRenderer>> create(vk::Context& ctx, const asset::Scene& scene,
                                                         const RenderSettings& settings);
    ~SceneRenderer();

    // Renders one frame with `settings` at its width x height and reads it back: RGB, U8 (png8), U16
    // (png16) or F32 linear (exr).
    Result<ImageData> renderToImage(const RenderSettings& settings, FrameStats* stats = nullptr);

    // Working images for frames of `extent` (each side 1..kMaxRenderSide). Errors: size, Vulkan.
    Result<std::unique_ptr<FrameResources>> createFrame(VkExtent2D extent);

    // Records one whole frame into `cmd` (outside any render pass): frame uniforms (vkCmdUpdateBuffer,
    // so frames in flight share the scene's one uniform buffer safely on one queue), shadows, scene,
    // output pass into `target`. The camera comes from settings.camera at the target's aspect;
    // settings.width/height are not used (the target's extent is). `frame` must have the target's
    // extent and no earlier submission using it may still be running. Errors (before anything is
    // recorded): extent mismatch, a camera the scene does not have. renderToImage is this plus a
    // readback, so the viewer and `vitrine render` share every pass but the final target.
    Result<void> recordFrame(VkCommandBuffer cmd, FrameResources& frame, const RenderTarget& target,
                             const RenderSettings& settings, FrameStats* stats = nullptr);

    // The environment's intensity and rotation (degrees about +Y) for the next recorded frames (the
    // viewer's panel); the map itself is fixed at create(). Non-finite or negative intensity: ignored.
    void setEnvironmentTransform(float intensity, float rotationDeg);
    // For the next recorded frames (renderToImage too). Returns false, leaving the view as it was, for
    // Wireframe on a device without fillModeNonSolid.
    bool setChannelView(ChannelView view);

    const SceneFraming& framing() const;

    struct Impl;

private:
    explicit SceneRenderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

// Creates a context (validation as ContextSettings documents), renders, and returns the image.
// validationMessages receives the number of validation warnings and errors (0 without validation).
Result<ImageData> renderOffscreen(const asset::Scene& scene, const RenderSettings& settings,
                                  int* validationMessages = nullptr, std::string* deviceName = nullptr);

} // namespace vitrine::render
