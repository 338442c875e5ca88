// The derived-models stage (derive.h): budgets, decimation, deviation, package and report.
#include "vitrine/pipeline/derive/derive.h"

#include "vitrine/atomic_file.h"
#include "vitrine/gltf_writer.h"
#include "vitrine/obj_writer.h"
#include "vitrine/pipeline/package/output_folder.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

namespace vitrine::pipeline::derive {
namespace {

using nlohmann::json;

std::optional<json> readJson(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
    auto bytes = readFile(path, size_t(64) << 20);
    if (!bytes) return std::nullopt;
    json j = json::parse(bytes->begin(), bytes->end(), nullptr, false);
    if (j.is_discarded() || !j.is_object()) return std::nullopt;
    return j;
}

// master.classification.recommendations (the master's own classification), else the input's.
std::optional<size_t> recommendation(const json& report, const std::string& lod) {
    const std::string key = lod + "_triangles";
    for (const json* c : {report.contains("master") && report["master"].is_object() && report["master"].contains("classification")
                              ? &report["master"]["classification"]
                              : nullptr,
                          report.contains("classification") ? &report["classification"] : nullptr}) {
        if (!c || !c->is_object() || !c->contains("recommendations")) continue;
        const json& r = (*c)["recommendations"];
        if (r.is_object() && r.contains(key) && r[key].is_number_unsigned() && r[key].get<size_t>() > 0) return r[key].get<size_t>();
    }
    return std::nullopt;
}

} // namespace

Result<DeriveResult> deriveModels(const std::filesystem::path& masterPath, const std::filesystem::path& dir, const DeriveSettings& s,
                                  const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    if (s.lods.empty()) return makeError("derive: no level of detail requested");
    auto scene = readScene(masterPath, s.read);
    if (!scene) return scene.error();
    auto mesh = master::meshFromScene(*scene);
    if (!mesh) return makeError(masterPath.string() + ": " + mesh.message());
    // A glb carries copies of a vertex along normal creases; the decimator needs the connected surface.
    master::weldExactDuplicates(*mesh);
    DeriveResult r;
    r.masterPath = masterPath.string();
    r.masterVertices = mesh->positions.size();
    r.masterTriangles = mesh->faces.size();

    // Every level is measured and mapped against the master: its search tree is built once.
    const master::AabbTree masterTree(*mesh);
    std::optional<json> report = readJson(dir / "report.json");
    if (!report) report = readJson(masterPath.parent_path() / "report.json");
    for (size_t i = 0; i < s.lods.size(); ++i) {
        LodResult lod;
        lod.spec = s.lods[i];
        lod.method = lod.spec.name == kQuadLevel ? Method::Quad : s.method;
        // The quad level's default budget: twice the low level's (as glTF triangles: two per quad).
        const std::string budgetOf = lod.spec.name == kQuadLevel ? "low" : lod.spec.name;
        const size_t factor = lod.spec.name == kQuadLevel ? 2 : 1;
        if (lod.spec.triangles > 0) {
            lod.budgetSource = "explicit";
        } else if (auto rec = report ? recommendation(*report, budgetOf) : std::nullopt) {
            lod.spec.triangles = factor * *rec, lod.budgetSource = "recommendation";
        } else if (budgetOf == "mid" || budgetOf == "low") {
            lod.spec.triangles = factor * std::max<size_t>(4, r.masterTriangles / (budgetOf == "mid" ? 10 : 100));
            lod.budgetSource = "fraction";
        } else {
            return makeError("derive: level '" + lod.spec.name + "' needs a triangle count (NAME:N)");
        }
        lod.spec.triangles = std::min(lod.spec.triangles, r.masterTriangles);
        if (progress) progress("derive " + lod.spec.name, 0.0);
        if (lod.method == Method::Quad) {
            // An explicit budget counts faces; a default one counts triangles of the glTF (two per quad).
            lod.targetFaces = lod.budgetSource == "explicit" ? lod.spec.triangles : std::max<size_t>(4, lod.spec.triangles / 2);
            quad::QuadRemeshSettings qs = s.quad;
            qs.targetFaces = lod.targetFaces;
            auto q = quad::quadRemesh(*mesh, qs, &lod.quad);
            if (!q) return makeError(masterPath.string() + ": " + q.message());
            lod.quads = std::move(*q);
            lod.mesh = quad::triangulate(lod.quads);
            const double miss = std::abs(double(lod.quads.faces.size()) / double(lod.targetFaces) - 1.0);
            lod.decimate.reachedBudget = miss <= 0.2;
        } else {
            DecimateSettings ds = s.decimate;
            ds.targetTriangles = lod.spec.triangles;
            auto dec = decimate(*mesh, ds, &lod.decimate);
            if (!dec) return makeError(masterPath.string() + ": " + dec.message());
            lod.mesh = std::move(*dec);
        }
        if (progress) progress("derive " + lod.spec.name, 0.5);
        auto dev = measureDeviation(masterTree, lod.mesh, s.deviation);
        if (!dev) return makeError(masterPath.string() + ": " + dev.message());
        lod.deviation = std::move(*dev);
        lod.colourRangeMm = deviationColourRange(lod.deviation, s.colourRangeMm, s.sigmaClamp);
        r.lods.push_back(std::move(lod));
    }
    // The colour maps once every level is measured, so that they can share one range.
    double common = 0;
    for (const LodResult& l : r.lods) common = std::max(common, l.colourRangeMm);
    for (LodResult& lod : r.lods) {
        if (s.commonColourRange) lod.colourRangeMm = common;
        auto map = deviationColourMap(masterTree, lod.mesh, lod.colourRangeMm);
        if (!map) return makeError(masterPath.string() + ": " + map.message());
        lod.deviationMap = std::move(*map);
        if (progress) progress("derive " + lod.spec.name, 1.0);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

std::string derivedReportJson(const DeriveResult& r, const DeriveSettings& s) {
    json j;
    j["method"] = s.method == Method::Decimate ? "decimate" : "quad";
    j["master"] = {{"path", r.masterPath}, {"vertices", r.masterVertices}, {"triangles", r.masterTriangles}};
    j["deviation_colour"] = {{"file_suffix", "_deviation.glb"}, {"attribute", "COLOR_0"}, {"scale", "blue (-range) / white (0) / red (+range)"},
                             {"range", s.colourRangeMm > 0 ? "fixed" : s.commonColourRange ? "sigma_clamp of the level with the largest sigma, common to every level" : "sigma_clamp of each level"},
                             {"sigma_clamp", s.sigmaClamp}, {"common_to_every_level", s.commonColourRange},
                             {"mesh", "the level subdivided 1-to-4 at edge midpoints to about the master's triangle count; each vertex's own signed distance"}};
    j["settings"] = {{"boundary_weight", s.decimate.boundaryWeight}, {"feature_weight", s.decimate.featureWeight},
                     {"feature_angle_deg", s.decimate.featureAngleDeg}, {"seam_weight", s.decimate.seamWeight},
                     {"seam_delta_e00", s.decimate.seamDeltaE}, {"max_normal_rotation_deg", s.decimate.maxNormalRotationDeg},
                     {"min_triangle_quality", s.decimate.minTriangleQuality}, {"tip_angle_defect_rad", s.decimate.tipAngleDefect},
                     {"deviation_samples_per_surface", s.deviation.samplesPerSurface}, {"deviation_seed", s.deviation.seed}};
    json lods = json::array();
    if (std::any_of(r.lods.begin(), r.lods.end(), [](const LodResult& l) { return l.method == Method::Quad; }))
        j["settings"]["quad"] = {{"feature_angle_deg", s.quad.featureAngleDeg}, {"orientation_iterations", s.quad.orientationIterations},
                                 {"position_iterations", s.quad.positionIterations}, {"fine_iterations", s.quad.fineIterations},
                                 {"curvature_weight", s.quad.curvatureWeight}, {"max_hole_edges", s.quad.maxHoleEdges}};
    for (const LodResult& l : r.lods) {
        const DecimateReport& d = l.decimate;
        json lod = {{"name", l.spec.name},
                        {"method", l.method == Method::Decimate ? "decimate" : "quad"},
                        {"file", "derived/" + l.spec.name + ".glb"},
                        {"deviation_file", "derived/" + l.spec.name + "_deviation.glb"},
                        {"deviation_map_triangles", l.deviationMap.faces.size()},
                        {"target_triangles", l.spec.triangles},
                        {"budget_source", l.budgetSource},
                        {"triangles", l.mesh.faces.size()},
                        {"vertices", l.mesh.positions.size()},
                        {"reached_budget", d.reachedBudget},
                        {"deviation", json::parse(deviationJson(l.deviation))},
                        {"deviation_colour_range_mm", l.colourRangeMm}};
        if (l.method == Method::Quad) {
            const quad::QuadRemeshReport& q = l.quad;
            lod["obj_file"] = "derived/" + l.spec.name + ".obj";
            lod["quad"] = {{"target_faces", l.targetFaces}, {"faces", l.quads.faces.size()}, {"quads", q.quads}, {"triangles", q.triangles},
                           {"quad_fraction", l.quads.quadFraction()}, {"edge_length_mm", q.edgeLength}, {"hierarchy_levels", q.levels},
                           {"feature_vertices", q.featureVertices}, {"corner_vertices", q.cornerVertices},
                           {"boundary_vertices", q.boundaryVertices}, {"holes_filled", q.polygonsSplit}, {"holes_left_open", q.holesLeftOpen},
                           {"removed_vertices", q.removedVertices}, {"passes", q.passes}, {"seconds", q.seconds}};
        } else {
            lod["decimate"] = {{"collapses", d.collapses}, {"refused_link", d.refusedLink}, {"refused_flip", d.refusedFlip},
                               {"boundary_edges", d.boundaryEdges}, {"feature_edges", d.featureEdges}, {"seam_edges", d.seamEdges},
                               {"locked_vertices", d.lockedVertices}, {"seconds", d.seconds}};
        }
        lods.push_back(std::move(lod));
    }
    j["lods"] = lods;
    j["seconds"] = r.seconds;
    return j.dump(2);
}

Result<void> writeModelGlb(const std::filesystem::path& path, const master::TriMesh& mesh, const std::string& name,
                           const std::string& sourcePath, double creaseAngleDeg, double deviationRangeMm) {
    asset::Scene scene = asset::sceneFromPrimitive(master::toPrimitive(mesh, creaseAngleDeg), name, sourcePath);
    // A plain level looks like its master; a deviation map shows its colours on a white base.
    scene.materials.push_back(master::scanMaterial(name, mesh.hasColors()));
    scene.meshes[0].primitives[0].material = 0;
    if (deviationRangeMm > 0) scene.deviationRangeMm = float(deviationRangeMm); // the viewer shows the scale from it
    return writeGlb(path, scene);
}

Result<std::filesystem::path> writeDerivedPackage(const std::filesystem::path& dir, const DeriveResult& r, const DeriveSettings& s) {
    std::error_code ec;
    const auto out = dir / "derived";
    std::filesystem::create_directories(out, ec);
    if (ec) return makeError(out.string() + ": cannot create the output folder: " + ec.message());
    // Normals split at the decimator's feature angle: the sharp edges it kept stay sharp in the shading.
    const double crease = s.decimate.featureAngleDeg;
    for (const LodResult& l : r.lods) {
        if (auto w = writeModelGlb(out / (l.spec.name + ".glb"), l.mesh, l.spec.name, r.masterPath, crease); !w) return w.error();
        if (auto w = writeModelGlb(out / (l.spec.name + "_deviation.glb"), l.deviationMap, l.spec.name + "_deviation", r.masterPath, crease,
                                   l.colourRangeMm);
            !w)
            return w.error();
        if (!l.quads.faces.empty()) {
            std::vector<std::uint32_t> sizes, indices;
            for (const auto& f : l.quads.faces) {
                const std::uint32_t n = f[3] == quad::kNoVertex ? 3 : 4;
                sizes.push_back(n);
                indices.insert(indices.end(), f.begin(), f.begin() + n);
            }
            ObjWriteOptions o;
            o.comment = "vitrine derive --method quad: level " + l.spec.name + ", units mm, " + std::to_string(l.quad.quads) + " quads, " +
                        std::to_string(l.quad.triangles) + " triangles";
            if (auto w = writeObj(out / (l.spec.name + ".obj"), l.quads.positions, l.quads.colors, sizes, indices, o); !w) return w.error();
        }
    }
    json derived = json::parse(derivedReportJson(r, s));
    // A master inside the package is named by its place there: the package may be built in a staging folder
    // (vitrine process) and moved, and its report must not name a folder that is gone.
    if (const std::filesystem::path master = package::resolvedPath(r.masterPath), home = package::resolvedPath(dir); package::isWithin(master, home))
        derived["master"]["path"] = master.lexically_relative(home).generic_string();
    const auto merged = dir / "report.json";
    if (std::filesystem::is_regular_file(merged, ec)) {
        auto existing = readJson(merged);
        if (!existing) return makeError(merged.string() + ": exists but is not a JSON object; not overwritten");
        (*existing)["derived"] = derived;
        if (existing->contains("outputs") && (*existing)["outputs"].is_array())
            for (const LodResult& l : r.lods) {
                std::vector<std::string> files{"derived/" + l.spec.name + ".glb", "derived/" + l.spec.name + "_deviation.glb"};
                if (!l.quads.faces.empty()) files.push_back("derived/" + l.spec.name + ".obj");
                for (const std::string& f : files) {
                    bool present = false;
                    for (const auto& o : (*existing)["outputs"]) present |= o.is_string() && o.get<std::string>() == f;
                    if (!present) (*existing)["outputs"].push_back(f);
                }
            }
        if (auto w = writeFileAtomically(merged, std::string_view(existing->dump(2) + "\n")); !w) return w.error();
        return merged;
    }
    const auto own = out / "report.json";
    json j{{"stage", "derive"}, {"units", "mm"}, {"derived", derived}};
    if (auto w = writeFileAtomically(own, std::string_view(j.dump(2) + "\n")); !w) return w.error();
    return own;
}

} // namespace vitrine::pipeline::derive
