// The scan without its turntable (process_internal.h, cutTurntable). The marker frame puts the turntable's
// top in the plane y = 0 with +Y up (reconstruct/markers.h), so what stands above it is the artefact: the
// faces whose centroid lies under the cut height are removed. The cut leaves the artefact open where it
// stood, which the master's repair closes when the hole is small and leaves open otherwise (the base that
// no photo saw).
#include "process_internal.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/ply_writer.h"

namespace vitrine::pipeline::process::detail {

Result<CutFigures> cutTurntable(const std::filesystem::path& scan, const std::filesystem::path& out, double heightMm) {
    auto scene = readPly(scan);
    if (!scene) return scene.error();
    auto mesh = master::meshFromScene(*scene);
    if (!mesh) return makeError(scan.string() + ": " + mesh.message());
    CutFigures f;
    f.heightMm = heightMm;
    std::vector<std::array<std::uint32_t, 3>> kept;
    kept.reserve(mesh->faces.size());
    for (const auto& t : mesh->faces) {
        const double y = (mesh->positions[t[0]].y + mesh->positions[t[1]].y + mesh->positions[t[2]].y) / 3.0;
        if (y >= heightMm) kept.push_back(t);
    }
    f.kept = kept.size();
    f.removed = mesh->faces.size() - kept.size();
    if (kept.empty())
        return makeError(scan.string() + ": nothing of the scan stands more than " + format("%.3g", heightMm) +
                         " mm above the marker plane: the artefact was not reconstructed (only the turntable)");
    mesh->faces = std::move(kept);
    master::compactVertices(*mesh);
    PlyWriteOptions o;
    o.doublePositions = true;
    o.comment = "vitrine process: the reconstruction above the turntable, units mm, marker frame";
    if (auto w = writePly(out, master::toPrimitive(*mesh), o, &mesh->positions); !w) return w.error();
    return f;
}

} // namespace vitrine::pipeline::process::detail
