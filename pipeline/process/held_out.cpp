// The held-out photos' evidence (issue 15 part 4; process_internal.h): photos that took no part in the
// texturing are compared with the textured lightest level rendered from their own cameras, under the
// capture lighting the projection estimated. What they show that the render does not is what the model
// gets wrong: geometry, colour, the lighting estimate. Compared over the pixels where the master is seen,
// two pixels in from its silhouette, where a pose error of a pixel would otherwise compare background
// with object.
#include "process_internal.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/bake/master_rays.h"
#include "vitrine/pipeline/report/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vitrine::pipeline::process::detail {
namespace {

namespace fs = std::filesystem;

// Where the master is seen from the camera, eroded by `erode` pixels (4-neighbourhood).
std::vector<std::uint8_t> masterMask(const texture::PhotoView& v, const bake::MasterRays& rays, int erode) {
    std::vector<std::uint8_t> m(size_t(v.width) * size_t(v.height), 0);
    const glm::dmat3 Rt = glm::transpose(v.R);
    const glm::dvec3 C = v.centre();
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) {
            const glm::dvec3 d = glm::normalize(Rt * glm::dvec3((x + 0.5 - v.cx) / v.fx, (y + 0.5 - v.cy) / v.fy, 1.0));
            m[size_t(y) * size_t(v.width) + size_t(x)] = rays.intersect(C, glm::vec3(d), 1e8f).hit ? 1 : 0;
        }
    for (int k = 0; k < erode; ++k) {
        const auto prev = m;
        for (int y = 0; y < v.height; ++y)
            for (int x = 0; x < v.width; ++x) {
                auto at = [&](int xx, int yy) { return xx < 0 || yy < 0 || xx >= v.width || yy >= v.height ? 0 : prev[size_t(yy) * size_t(v.width) + size_t(xx)]; };
                if (!at(x - 1, y) || !at(x + 1, y) || !at(x, y - 1) || !at(x, y + 1)) m[size_t(y) * size_t(v.width) + size_t(x)] = 0;
            }
    }
    return m;
}

} // namespace

Result<std::string> heldOutEvidence(const fs::path& stage, const fs::path& lodGlb, const ProjectionState& state,
                                    PictureRenderer& renderer, std::vector<report::Picture>& pictures, ProcessResult& result) {
    auto scene = readScene(lodGlb);
    if (!scene) return scene.error();
    // As in the evidence: the renderer computes no ambient occlusion, and the capture lighting's fit has its
    // own occlusion share; the baked occlusion map would count twice.
    for (auto& m : scene->materials) m.occlusionTexture = {};
    auto rays = bake::MasterRays::build(state.master);
    if (!rays) return rays.error();
    const texture::LightingEstimate& L = state.projection->report().lighting;
    // E = ambient + key cos in the projection's relative units, the colour of a white surface facing the key
    // being 1: a uniform environment of radiance `ambient` and a key light of pi * key lux reproduce it.
    CaptureLighting lighting;
    if (L.estimated) lighting.ambient = float(L.ambient), lighting.keyLux = float(std::numbers::pi * L.key), lighting.keyTravel = -glm::vec3(L.keyDirection);
    std::string entries;
    double sumPsnr = 0, sumDe = 0;
    size_t n = 0;
    for (const auto& v : state.heldOut) {
        ViewCamera cam{v.width, v.height, v.fx, v.fy, v.cx, v.cy, v.R, v.t};
        const std::string file = "heldout_" + fs::path(v.name).stem().string() + ".png";
        auto image = renderer.renderView(*scene, lodGlb.string() + " from " + v.name, stage / "pictures" / file, cam, lighting);
        if (!image) return image.error();
        ImageData photo(v.width, v.height, 3, PixelType::U8);
        photo.bytes = v.srgb;
        const auto mask = masterMask(v, **rays, 2);
        auto c = report::compareMasked(photo, *image, mask);
        if (!c) return makeError(v.name + ": held-out comparison: " + c.message());
        pictures.push_back({"pictures/" + file,
                            format("held-out photo %s (not used for the texture): the textured model from its camera under the estimated lighting, "
                                   "PSNR %.2f dB, mean dE00 %.2f",
                                   v.name.c_str(), c->psnrDb, c->meanDeltaE00),
                            "Held-out photos"});
        pictures.push_back({"reconstruction/images/" + v.name, "held-out photo " + v.name + " (colour-corrected, undistorted)", "Held-out photos"});
        entries += format(R"(%s{"photo": "%s", "render": "pictures/%s", "psnr_db": %.3f, "mean_delta_e00": %.4f, "p95_delta_e00": %.4f, "pixels": %zu})",
                          n ? ", " : "", v.name.c_str(), file.c_str(), std::min(c->psnrDb, 999.0), c->meanDeltaE00, c->p95DeltaE00, c->pixels);
        sumPsnr += std::min(c->psnrDb, 999.0), sumDe += c->meanDeltaE00, ++n;
    }
    if (n == 0) return std::string();
    result.lines.push_back(format("held-out photos (%zu): the textured model from their cameras, mean PSNR %.2f dB, mean dE00 %.3f", n, sumPsnr / double(n),
                                  sumDe / double(n)));
    return format(R"({"photos": [%s], "mean_psnr_db": %.3f, "mean_delta_e00": %.4f, "lighting": {"ambient_radiance": %.4f, "key_lux": %.4f, "key_travel": [%.5f, %.5f, %.5f]}, "metric": "pixels where the master is seen from the photo's camera, 2 px in from its silhouette; PSNR on sRGB-encoded RGB; CIEDE2000 on CIELAB D65"})",
                  entries.c_str(), sumPsnr / double(n), sumDe / double(n), lighting.ambient, lighting.keyLux, lighting.keyTravel.x, lighting.keyTravel.y,
                  lighting.keyTravel.z);
}

} // namespace vitrine::pipeline::process::detail
