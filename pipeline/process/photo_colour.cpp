// The diffuse maps' colour from the photographs (process_internal.h, projectedColour): the reconstruction's
// undistorted, colour-corrected photos projected onto the master (texture/projective.h; Waechter, Moehrle and
// Goesele 2014). The cameras are in the reconstruction's frame; the master stage may have moved the scan
// (its ScaleReport::total), so the views are moved the same way.
#include "process_internal.h"

#ifndef VITRINE_PROCESS_PROJECTIVE
#define VITRINE_PROCESS_PROJECTIVE 0
#endif
#if VITRINE_PROCESS_PROJECTIVE
#include "vitrine/pipeline/texture/projective.h"
#endif

namespace vitrine::pipeline::process {

bool projectionBuiltIn() { return VITRINE_PROCESS_PROJECTIVE + 0 != 0; }

namespace detail {

Result<std::shared_ptr<const bake::SurfaceColour>> projectedColour(const std::filesystem::path& workspace, const master::MasterResult& master,
                                                                   std::string* reportJson, const ProgressFn& progress) {
#if VITRINE_PROCESS_PROJECTIVE
    auto views = texture::loadWorkspaceViews(workspace, master.scale.total);
    if (!views) return views.error();
    const size_t n = views->size();
    auto projected = texture::projectPhotos(master.master, std::move(*views), {}, progress);
    if (!projected) return projected.error();
    const texture::ProjectReport& r = (*projected)->report();
    if (reportJson)
        *reportJson = format(R"({"source": "photos", "views": %zu, "views_given": %zu, "faces": %zu, "faces_seen": %zu, "labels_used": %zu, "rejected": %zu, "seam_edges": %zu, "seam_log_before": %.5f, "seam_log_after": %.5f, "seconds": {"visibility": %.3f, "selection": %.3f, "levelling": %.3f, "total": %.3f}})",
                             r.views, n, r.faces, r.facesSeen, r.labelsUsed, r.rejected, r.seamEdges, r.seamLogBefore, r.seamLogAfter,
                             r.secondsVisibility, r.secondsSelection, r.secondsLevelling, r.secondsTotal);
    return std::shared_ptr<const bake::SurfaceColour>(*projected);
#else
    (void)master, (void)reportJson, (void)progress;
    return makeError(workspace.string() + ": the diffuse maps from the photos are not built into this vitrine "
                                          "(configure with -DVITRINE_PROCESS_PROJECTIVE=ON once pipeline/texture's projection is in)");
#endif
}

} // namespace detail
} // namespace vitrine::pipeline::process
