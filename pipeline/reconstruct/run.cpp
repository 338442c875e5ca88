// The photogrammetry chain in one call (reconstruct/run.h), moved here from app/cmd_reconstruct.cpp so that
// `vitrine process PHOTOS...` runs exactly what `vitrine reconstruct` runs.
#include "vitrine/pipeline/reconstruct/run.h"

#include "vitrine/atomic_file.h"
#include "vitrine/mesh_readers.h"

#include <cstdio>

namespace vitrine::pipeline::reconstruct {

namespace fs = std::filesystem;

RunSettings::RunSettings() {
    sparse.maxImageSize = 1000;
    dense.mvs.maxSourceViews = dense.selection.maxSourceViews = 6;
    fuse.poissonDepth = 10;
}

namespace {

std::string format(const char* fmt, auto... args) {
    char b[1024];
    std::snprintf(b, sizeof b, fmt, args...);
    return b;
}

} // namespace

Result<RunResult> runReconstruction(const std::vector<fs::path>& photos, const fs::path& workdir, const RunSettings& settings,
                                    const ProgressFn& progress) {
    RunResult out;
    auto r = reconstructSparse(photos, workdir, settings.sparse, progress);
    if (!r) return r.error();
    out.sparse = std::move(*r);
    const ReconstructResult& sp = out.sparse;
    double total = 0;
    for (const auto& st : sp.stages) total += st.seconds;
    out.lines.push_back(format("%zu of %zu photos registered, %zu sparse points, mean reprojection error %.3f px, mean track length %.2f, %.1f s",
                               sp.photosRegistered, sp.photosGiven, sp.model.points.size(), sp.model.meanReprojectionError(),
                               sp.model.meanTrackLength(), total));

    // Markers: scale and orientation, applied to the sparse model before the dense stage so that every file
    // of the workspace (sparse/, the depth maps, fused.ply, scan.ply) is in the one marker frame.
    auto markers = scaleFromMarkers(workdir, settings.markers, progress);
    if (markers) {
        transformModel(out.sparse.model, markers->toMarkerFrame);
        if (auto w = writeTextModel(workdir / "sparse", out.sparse.model); !w) return w.error();
        const MarkerResult& m = *markers;
        out.lines.push_back(format("markers: %zu ids in %zu of %zu photos, %zu corners triangulated (%.2f px rms); scale %.6g mm per unit from %s; "
                                   "edge residual rms %.3f %% max %.3f %%; plane rms %.3f mm",
                                   m.markers.size(), m.photosWithMarkers, m.photosSearched, m.cornersTriangulated, m.cornerReprojectionRmsPx, m.scale,
                                   m.scaleSource.c_str(), m.edgeResidualRmsPercent, m.edgeResidualMaxPercent, m.planeRmsMm));
        if (m.sizeScale && m.distanceScale)
            out.lines.push_back(format("markers: the marker size gives %.6g mm per unit, --scale %.6g (%+.3f %%); --scale is used", *m.sizeScale,
                                       *m.distanceScale, 100 * (*m.sizeScale / *m.distanceScale - 1)));
        if (!m.distanceProblem.empty()) out.note = m.distanceProblem + "; the scale is from the marker size";
        out.scaled = m.distanceProblem.empty();
        out.markers = std::move(*markers);
    } else {
        out.note = "the scan keeps the structure from motion's arbitrary unit: " + markers.message();
    }
    const MarkerResult* mr = out.markers ? &*out.markers : nullptr;

    if (settings.sparseOnly) {
        const std::string note = "--sparse-only: no depth maps; the workspace holds the sparse model and the undistorted images" +
                                 (out.note.empty() ? "" : "; " + out.note);
        out.reportJson = reconstructReportJson(out.sparse, settings.sparse, note, nullptr, nullptr, 0, mr);
        if (auto w = writeFileAtomically(workdir / "report.json", std::string_view(out.reportJson)); !w) return w.error();
        return out;
    }

    DenseSettings ds = settings.dense;
    ds.mvs.threads = settings.sparse.colmap.threads > 0 ? settings.sparse.colmap.threads : 0;
    auto dense = estimateDense(workdir, ds, progress);
    if (!dense) return dense.error();
    FuseSettings fs_ = settings.fuse;
    fs_.colmap = settings.sparse.colmap;
    auto fused = fuseAndMesh(workdir, fs_, progress);
    if (!fused) return fused.error();
    out.scanPly = workdir / "scan.ply";
    std::error_code ec;
    fs::rename(fused->meshPly, out.scanPly, ec);
    if (ec) return makeError(out.scanPly.string() + ": cannot move the mesh into place: " + ec.message());
    auto scan = readPly(out.scanPly);
    if (!scan) return scan.error();
    for (const auto& m : scan->meshes)
        for (const auto& p : m.primitives) out.scanFaces += p.indices.size() / 3;
    out.reportJson = reconstructReportJson(out.sparse, settings.sparse, out.note, &*dense, &*fused, out.scanFaces, mr);
    if (auto w = writeFileAtomically(workdir / "report.json", std::string_view(out.reportJson)); !w) return w.error();
    double coverage = 0;
    for (const auto& v : dense->views) coverage += v.coverage / double(dense->views.size());
    out.lines.push_back(format("depth maps: %zu photos, mean coverage %.0f %%, %.1f s; fused %zu points; scan %zu faces", dense->views.size(),
                               100 * coverage, dense->seconds, fused->fusedPoints, out.scanFaces));
    out.dense = std::move(*dense);
    out.fused = std::move(*fused);
    return out;
}

} // namespace vitrine::pipeline::reconstruct
