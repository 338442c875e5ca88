// The scan without its turntable (process_internal.h, cutTurntable). The marker frame puts the turntable's
// top in the plane y = 0 with +Y up (reconstruct/markers.h), so what stands above it is the artefact: the
// faces whose centroid lies under the cut height are removed. The cut leaves the artefact open where it
// stood, which the master's repair closes when the hole is small and leaves open otherwise (the base that
// no photo saw). It also leaves scraps of the turntable: where the multi-view stereo puts the plane a few
// mm high (grazing views of the marker margins, measured up to 2.2 x the cut height on the bundled sample),
// islands survive the cut. An island whose highest point stays under scrapFactor x the cut height is such a
// scrap, not a part of the artefact, which stands out of the plane; the master's floater removal cannot be
// relied on for them, since a scrap at the turntable's rim widens the very diagonal it measures against.
#include "process_internal.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/ply_writer.h"

#include <algorithm>

namespace vitrine::pipeline::process::detail {

namespace {

std::uint32_t root(std::vector<std::uint32_t>& parent, std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}

// Removes the faces of every connected island (faces sharing a vertex) whose highest vertex is under
// `topMm`, except the island that rises highest; counts them into f.
void removeScraps(master::TriMesh& mesh, double topMm, CutFigures& f) {
    std::vector<std::uint32_t> parent(mesh.positions.size());
    for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
    for (const auto& t : mesh.faces) {
        const std::uint32_t a = root(parent, t[0]);
        parent[root(parent, t[1])] = a;
        parent[root(parent, t[2])] = a;
    }
    std::vector<double> top(mesh.positions.size(), -1e300);
    for (std::uint32_t v = 0; v < parent.size(); ++v) {
        const std::uint32_t r = root(parent, v);
        top[r] = std::max(top[r], mesh.positions[v].y);
    }
    const double highest = *std::max_element(top.begin(), top.end());
    std::vector<char> counted(mesh.positions.size(), 0);
    std::vector<std::array<std::uint32_t, 3>> kept;
    kept.reserve(mesh.faces.size());
    for (const auto& t : mesh.faces) {
        const std::uint32_t r = root(parent, t[0]);
        if (top[r] >= topMm || top[r] == highest) {
            kept.push_back(t);
            continue;
        }
        ++f.scrapFaces;
        if (!counted[r]) counted[r] = 1, ++f.scraps;
    }
    mesh.faces = std::move(kept);
}

} // namespace

Result<CutFigures> cutTurntable(const std::filesystem::path& scan, const std::filesystem::path& out, double heightMm, double scrapFactor) {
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
    const size_t before = mesh->faces.size();
    if (kept.empty())
        return makeError(scan.string() + ": nothing of the scan stands more than " + format("%.3g", heightMm) +
                         " mm above the marker plane: the artefact was not reconstructed (only the turntable)");
    mesh->faces = std::move(kept);
    if (scrapFactor > 0) removeScraps(*mesh, scrapFactor * heightMm, f);
    f.kept = mesh->faces.size();
    f.removed = before - f.kept;
    master::compactVertices(*mesh);
    PlyWriteOptions o;
    o.doublePositions = true;
    o.comment = "vitrine process: the reconstruction above the turntable, units mm, marker frame";
    if (auto w = writePly(out, master::toPrimitive(*mesh), o, &mesh->positions); !w) return w.error();
    return f;
}

} // namespace vitrine::pipeline::process::detail
