// Package pictures (pictures.h).
#include "pictures.h"

#include "vitrine/renderer/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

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

Result<ImageData> OffscreenPictures::renderView(const asset::Scene& input, const std::string& name, const std::filesystem::path& out,
                                                const ViewCamera& cam, const CaptureLighting& lighting) {
    // The renderer's pixels are square: fx is taken as fy. image_undistorter's cameras differ by the rounding
    // of the undistorted image's size (0.14 % on the tests' sets, 0.3 px at the edge of a 480 px photo); more
    // than 1 % is refused.
    if (cam.width < 1 || cam.height < 1 || !(cam.fy > 0) || !(std::abs(cam.fx - cam.fy) <= 0.01 * cam.fy))
        return makeError(name + ": the view's camera is not a square-pixel pinhole (fx " + std::to_string(cam.fx) + ", fy " + std::to_string(cam.fy) + ")");
    // The renderer's glTF camera has its principal point at the image centre: render an image centred on the
    // photo's principal point, large enough to hold the photo, then crop it (the crop's offset is rounded,
    // half a pixel at most).
    const int W = 2 * int(std::ceil(std::max(cam.cx, cam.width - cam.cx))), H = 2 * int(std::ceil(std::max(cam.cy, cam.height - cam.cy)));
    if (W > render::kMaxRenderSide || H > render::kMaxRenderSide) return makeError(name + ": the view's principal point is too far off centre");
    asset::Scene scene = input;
    for (auto& n : scene.nodes) n.camera = -1;
    scene.cameras.clear();
    asset::Camera gc;
    gc.yfov = float(2.0 * std::atan(0.5 * H / cam.fy));
    gc.aspectRatio = float(W) / float(H);
    gc.znear = 1.0f;
    gc.zfar = 1e6f;
    scene.cameras.push_back(gc);
    // The node looks along its local -Z with +Y up (glTF 2.0 §3.10.1): x = the camera's right, y = up = -down.
    const glm::dmat3 Rt = glm::transpose(cam.R);
    const glm::dvec3 C = -(Rt * cam.t);
    asset::Node node;
    node.camera = 0;
    node.local = glm::mat4(glm::dmat4(glm::dvec4(Rt[0], 0), glm::dvec4(-Rt[1], 0), glm::dvec4(-Rt[2], 0), glm::dvec4(C, 1)));
    scene.nodes.push_back(node);
    scene.roots.push_back(int(scene.nodes.size()) - 1);
    render::RenderSettings s;
    s.width = W, s.height = H;
    s.camera.kind = render::CameraSpec::Kind::Gltf;
    s.camera.gltfIndex = 0;
    s.environment.kind = render::EnvironmentSpec::Kind::Uniform;
    s.environment.radiance = glm::vec3(lighting.ambient);
    s.lights.push_back({lighting.keyTravel, lighting.keyLux, glm::vec3(1.0f)});
    int messages = 0;
    auto image = render::renderOffscreen(scene, s, &messages);
    if (!image) return makeError(name + ": render failed: " + image.message());
    if (messages > 0) return makeError(name + ": the Vulkan validation layer reported " + std::to_string(messages) + " message(s)");
    const int x0 = int(std::lround(0.5 * W - cam.cx)), y0 = int(std::lround(0.5 * H - cam.cy));
    ImageData crop(cam.width, cam.height, image->channels, image->type);
    const size_t px = size_t(image->channels) * bytesPerSample(image->type);
    for (int y = 0; y < cam.height; ++y) {
        const int sy = std::clamp(y + y0, 0, H - 1);
        for (int x = 0; x < cam.width; ++x) {
            const int sx = std::clamp(x + x0, 0, W - 1);
            std::memcpy(crop.bytes.data() + (size_t(y) * size_t(cam.width) + size_t(x)) * px, image->bytes.data() + (size_t(sy) * size_t(W) + size_t(sx)) * px, px);
        }
    }
    if (auto w = writeImage(out, crop); !w) return w.error();
    return crop;
}

} // namespace vitrine::app
