// The diffuse maps' colour from the photographs (process_internal.h, projectedColour): the reconstruction's
// undistorted, colour-corrected photos projected onto the master (texture/projective.h; Waechter, Moehrle and
// Goesele 2014), the capture's shading divided out. The cameras are in the reconstruction's frame; the master
// stage may have moved the scan (its ScaleReport::total), so the views are moved the same way. The master's
// vertex colours come from the same projection, for the scholars' view of the master.
#include "process_internal.h"

#include "vitrine/pipeline/texture/projective.h"

#include <algorithm>

namespace vitrine::pipeline::process::detail {

Result<std::shared_ptr<const bake::SurfaceColour>> projectedColour(const std::filesystem::path& workspace, master::MasterResult& master,
                                                                   const texture::ProjectSettings& base, int heldOutEvery,
                                                                   std::string* reportJson, const ProgressFn& progress, ProjectionState* state) {
    auto views = texture::loadWorkspaceViews(workspace, master.scale.total);
    if (!views) return views.error();
    const size_t n = views->size();
    texture::ProjectSettings settings = base;
    std::vector<std::string> names;
    for (const auto& v : *views) names.push_back(v.name);
    std::sort(names.begin(), names.end());
    std::vector<std::string> heldOut;
    if (heldOutEvery > 0 && names.size() >= 2 * size_t(heldOutEvery))
        for (size_t i = size_t(heldOutEvery) / 2; i < names.size(); i += size_t(heldOutEvery)) heldOut.push_back(names[i]);
    settings.exclude.insert(settings.exclude.end(), heldOut.begin(), heldOut.end());
    if (state) // kept as read: the evidence needs them once the levels are baked
        for (const auto& v : *views)
            if (std::find(heldOut.begin(), heldOut.end(), v.name) != heldOut.end()) state->heldOut.push_back(v);
    auto projected = texture::projectPhotos(master.master, std::move(*views), settings, progress);
    if (!projected) return projected.error();
    if (state) {
        state->projection = *projected;
        state->master = master.master;
    }
    master.master.colors = (*projected)->vertexColours(master.master.colors);
    const texture::ProjectReport& r = (*projected)->report();
    const texture::LightingEstimate& L = r.lighting;
    if (reportJson)
        *reportJson = format(
            R"({"source": "photos", "views": %zu, "views_given": %zu, "held_out": %zu, "faces": %zu, "faces_seen": %zu, "labels_used": %zu, "rejected": %zu, "seam_edges": %zu, "seam_log_before": %.5f, "seam_log_after": %.5f, "lighting": {"removed": %s, "key_direction": [%.5f, %.5f, %.5f], "ambient": %.4f, "key": %.4f, "occlusion_share": %.3f, "residual": %.5f, "residual_without_key": %.5f, "shadowed_fraction": %.4f, "vertices": %zu}, "seconds": {"visibility": %.3f, "selection": %.3f, "levelling": %.3f, "shading": %.3f, "total": %.3f}})",
            r.views, n, heldOut.size(), r.faces, r.facesSeen, r.labelsUsed, r.rejected, r.seamEdges, r.seamLogBefore, r.seamLogAfter, L.estimated ? "true" : "false",
            L.keyDirection.x, L.keyDirection.y, L.keyDirection.z, L.ambient, L.key, L.occlusionShare, L.residual, L.residualWithoutKey,
            L.shadowedFraction, L.vertices, r.secondsVisibility, r.secondsSelection, r.secondsLevelling, r.secondsShading, r.secondsTotal);
    return std::shared_ptr<const bake::SurfaceColour>(*projected);
}

} // namespace vitrine::pipeline::process::detail
