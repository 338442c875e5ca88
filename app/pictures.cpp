// Package pictures (pictures.h).
#include "pictures.h"

#include "vitrine/renderer/scene_renderer.h"

namespace vitrine::app {

render::RenderSettings pictureSettings(const PictureCamera& camera, PictureStyle style) {
    render::RenderSettings s;
    s.width = s.height = camera.size;
    s.camera.kind = render::CameraSpec::Kind::Orbit;
    s.camera.azimuthDeg = camera.azimuthDeg;
    s.camera.elevationDeg = camera.elevationDeg;
    s.camera.distanceMm = camera.distanceMm;
    s.camera.targetMm = camera.targetMm;
    if (style == PictureStyle::Colours) {
        // Radiance 1 everywhere and no key light: a Lambertian surface shows its albedo (the colour map).
        s.environment.kind = render::EnvironmentSpec::Kind::Uniform;
        s.environment.radiance = glm::vec3(1.0f);
        s.lights.push_back({glm::vec3(0, 0, -1), 0.0f, glm::vec3(1.0f)});
    }
    return s;
}

float OffscreenPictures::orbitFovDeg() const { return render::CameraSpec{}.yfovDeg; }

Result<ImageData> OffscreenPictures::render(const asset::Scene& scene, const std::string& name, const std::filesystem::path& out,
                                            const PictureCamera& camera, PictureStyle style) {
    int messages = 0;
    auto image = render::renderOffscreen(scene, pictureSettings(camera, style), &messages);
    if (!image) return makeError(name + ": render failed: " + image.message());
    if (messages > 0) return makeError(name + ": the Vulkan validation layer reported " + std::to_string(messages) + " message(s)");
    if (auto w = writeImage(out, *image); !w) return w.error();
    return image;
}

} // namespace vitrine::app
