#pragma once
// The pictures of a package (report.html, issue 7 "Evidence"), rendered headless for the pipeline's process
// chain, which has no Vulkan (pipeline/process/process.h, PictureRenderer): every model from ONE camera,
// under the default studio lighting (a pi-lux key light and a uniform environment of radiance 0.25, whose
// uniform background the comparison masks out), or for colour maps a uniform white environment.
#include "vitrine/pipeline/process/process.h"
#include "vitrine/renderer/render_settings.h"

namespace vitrine::app {

using PictureCamera = pipeline::process::PictureCamera;
using PictureStyle = pipeline::process::PictureStyle;
using ViewCamera = pipeline::process::ViewCamera;
using CaptureLighting = pipeline::process::CaptureLighting;

render::RenderSettings pictureSettings(const PictureCamera& camera, PictureStyle style);

// The renderer behind the process chain's pictures: renderOffscreen, then the PNG written atomically. A
// validation-layer message is an error.
class OffscreenPictures final : public pipeline::process::PictureRenderer {
  public:
    float orbitFovDeg() const override;
    Result<ImageData> render(const asset::Scene& scene, const std::string& name, const std::filesystem::path& out, const PictureCamera& camera,
                             PictureStyle style) override;
    Result<ImageData> renderView(const asset::Scene& scene, const std::string& name, const std::filesystem::path& out, const ViewCamera& camera,
                                 const CaptureLighting& lighting) override;
};

} // namespace vitrine::app
