// The photos and their pinhole cameras: reading a reconstruction's dense workspace (sparse/ and images/),
// projecting world points, and sampling the pixels in linear light.
#include "texture_internal.h"
#include "vitrine/colour.h"
#include "vitrine/pipeline/colour/camera_image.h"
#include "vitrine/pipeline/reconstruct/workspace.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace vitrine::pipeline::texture {
namespace detail {

float decodeSrgb8(std::uint8_t v) {
    static const std::array<float, 256> lut = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[size_t(i)] = float(vitrine::colour::srgbDecode(i / 255.0));
        return t;
    }();
    return lut[v];
}

bool project(const PhotoView& v, const glm::dvec3& X, glm::dvec2& px, double& z) {
    const glm::dvec3 c = v.R * X + v.t;
    if (!(c.z > 1e-9)) return false;
    z = c.z;
    px = {v.fx * c.x / c.z + v.cx, v.fy * c.y / c.z + v.cy};
    return true;
}

bool inside(const PhotoView& v, const glm::dvec2& px, double m) {
    return px.x >= m && px.y >= m && px.x <= v.width - m && px.y <= v.height - m;
}

glm::vec3 sample(const PhotoView& v, const glm::dvec2& px) {
    // Pixel centres sit at (i + 0.5, j + 0.5).
    const double x = std::clamp(px.x - 0.5, 0.0, double(v.width - 1)), y = std::clamp(px.y - 0.5, 0.0, double(v.height - 1));
    const int x0 = std::min(int(x), v.width - 1), y0 = std::min(int(y), v.height - 1);
    const int x1 = std::min(x0 + 1, v.width - 1), y1 = std::min(y0 + 1, v.height - 1);
    const float fx = float(x - x0), fy = float(y - y0);
    auto at = [&](int xx, int yy) {
        const std::uint8_t* p = v.srgb.data() + (size_t(yy) * size_t(v.width) + size_t(xx)) * 3;
        return glm::vec3(decodeSrgb8(p[0]), decodeSrgb8(p[1]), decodeSrgb8(p[2]));
    };
    return (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) + (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
}

} // namespace detail

Result<std::vector<PhotoView>> loadWorkspaceViews(const std::filesystem::path& workspace, const master::Similarity& toMaster) {
    namespace rc = reconstruct;
    auto model = rc::readTextModel(workspace / "sparse");
    if (!model) return makeError("texture: " + model.message());
    if (model->images.empty()) return makeError("texture: " + (workspace / "sparse").string() + ": no registered photos");
    if (!(toMaster.scale > 0) || !std::isfinite(toMaster.scale)) return makeError("texture: the master's transform has a bad scale");
    // x_master = s Q x + T, so x_cam = R x + t = R Q^T (x_master - T) / s + t; the camera frame scaled by s
    // projects the same: R' = R Q^T, t' = s t - R' T.
    const glm::dmat3 Qt = glm::transpose(toMaster.rotation);
    std::vector<PhotoView> views;
    views.reserve(model->images.size());
    for (const auto& im : model->images) {
        const auto* cam = model->camera(im.cameraId);
        const auto file = workspace / "images" / im.name;
        if (!cam) return makeError("texture: " + im.name + ": camera " + std::to_string(im.cameraId) + " missing from sparse/cameras.txt");
        if (cam->model != "PINHOLE" && cam->model != "SIMPLE_PINHOLE")
            return makeError("texture: " + (workspace / "sparse" / "cameras.txt").string() + ": camera " + std::to_string(cam->id) + " is " +
                             cam->model + "; the photos must be undistorted (PINHOLE), as image_undistorter writes them");
        PhotoView v;
        v.name = im.name;
        v.width = cam->width, v.height = cam->height;
        v.fx = cam->fx(), v.fy = cam->fy(), v.cx = cam->cx(), v.cy = cam->cy();
        v.R = im.R * Qt;
        v.t = toMaster.scale * im.t - v.R * toMaster.translation;
        auto img = pipeline::colour::readCameraImage(file);
        if (!img) return makeError("texture: " + img.message());
        if (img->image.width != v.width || img->image.height != v.height)
            return makeError("texture: " + file.string() + ": " + std::to_string(img->image.width) + "x" + std::to_string(img->image.height) +
                             " pixels, but its camera in sparse/cameras.txt is " + std::to_string(v.width) + "x" + std::to_string(v.height));
        v.srgb.resize(img->image.rgb.size());
        for (size_t i = 0; i < v.srgb.size(); ++i)
            v.srgb[i] = std::uint8_t(std::lround(255.0 * vitrine::colour::srgbEncode(std::clamp(double(img->image.rgb[i]), 0.0, 1.0))));
        views.push_back(std::move(v));
    }
    return views;
}

} // namespace vitrine::pipeline::texture
