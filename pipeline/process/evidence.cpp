// The evidence of a package (issue 7, "Evidence"; process_internal.h): the lightest level rendered without
// and with its maps, each compared with the master's render from the same camera (PSNR, CIEDE2000 over the
// foreground pixels, report/image_metrics.h).
#include "process_internal.h"

#include <algorithm>

namespace vitrine::pipeline::process::detail {

Result<EvidenceFigures> compareEvidence(const ImageData& master, const ImageData& plain, const ImageData& maps) {
    auto without = report::compareForeground(master, plain);
    auto with = report::compareForeground(master, maps);
    if (!without || !with) return makeError("evidence: " + (!without ? without.message() : with.message()));
    EvidenceFigures e{*without, *with};
    e.closer = with->psnrDb > without->psnrDb && with->meanDeltaE00 <= without->meanDeltaE00;
    // A quality check: maps that make the model look worse than no maps at all (1 dB) mean a bad bake. A
    // low-poly model that already matches (a machined part whose flat faces it keeps) may gain nothing.
    // Above 45 dB both renders are indistinguishable: no loss counts there.
    e.hurt = with->psnrDb < std::min(without->psnrDb, 45.0) - 1.0;
    return e;
}

std::string evidenceJson(const std::string& lod, const PictureCamera& camera, const EvidenceFigures& e, const std::string& reference) {
    auto entry = [&](const std::string& model, const std::string& image, const report::ImageComparison& c) {
        // Identical images have an infinite PSNR, which JSON cannot hold: it is written as 999.
        return format(R"({"model": "%s", "image": "%s", "reference": "%s", "psnr_db": %.3f, "mean_delta_e00": %.4f, "p95_delta_e00": %.4f, "pixels": %zu})",
                      model.c_str(), image.c_str(), reference.c_str(), std::min(c.psnrDb, 999.0), c.meanDeltaE00, c.p95DeltaE00, c.pixels);
    };
    const std::string cam = format(R"({"azimuth_deg": %.1f, "elevation_deg": %.1f, "distance_mm": %.3f, "size_px": %d})", camera.azimuthDeg,
                                   camera.elevationDeg, camera.distanceMm, camera.size);
    return std::string(R"({"lod": ")") + lod + R"(", "camera": )" + cam +
           R"(, "lighting": "default studio: pi-lux key light, uniform environment 0.25", "metric": "foreground pixels (either image differs from the background); PSNR on sRGB-encoded RGB; CIEDE2000 on CIELAB D65", "comparisons": [)" +
           entry(lod + " without maps", "pictures/" + lod + "_nomaps.png", e.without) + ", " +
           entry(lod + " with maps", "pictures/" + lod + "_maps_evidence.png", e.with) + "], \"maps_bring_closer\": " + (e.closer ? "true" : "false") +
           ", \"maps_hurt\": " + (e.hurt ? "true" : "false") +
           ", \"note\": \"the with-maps render leaves out the occlusion map: the master is rendered without ambient occlusion\"}";
}

} // namespace vitrine::pipeline::process::detail
