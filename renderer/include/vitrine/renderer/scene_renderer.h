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

struct FrameStats {
    size_t drawCalls = 0;
    size_t triangles = 0;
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
