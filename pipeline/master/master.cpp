#include "vitrine/pipeline/master/master.h"

#include "vitrine/atomic_file.h"
#include "vitrine/gltf_writer.h"
#include "vitrine/ply_writer.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/base_colour.h"
#include "vitrine/pipeline/master/surface_sample.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <chrono>
#include <cmath>

namespace vitrine::pipeline::master {

Result<MasterResult> buildMaster(const std::filesystem::path& scan, const MasterSettings& s, const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    auto report = [&](const char* stage, double f) { if (progress) progress(stage, f); };
    MasterResult r;
    r.sourcePath = scan.string();
    auto scene = readScene(scan, s.read);
    if (!scene) return scene.error();
    r.scanTextured = hasSampledBaseColourTexture(*scene);
    report("read", 1.0);
    auto mesh = meshFromScene(*scene);
    if (!mesh) return mesh.error();
    r.readVertices = mesh->positions.size();
    r.readFaces = mesh->faces.size();
    TriMesh m = std::move(*mesh);

    auto rep = repairMesh(m, s.repair);
    if (!rep) return makeError(scan.string() + ": " + rep.message());
    r.repair = *rep;
    report("repair", 1.0);

    ScaleSettings scale = s.scale;
    TriMesh reference;
    if (!s.referencePath.empty()) {
        auto ref = readScene(s.referencePath);
        if (!ref) return ref.error();
        auto refMesh = meshFromScene(*ref);
        if (!refMesh) return refMesh.error();
        reference = std::move(*refMesh);
        scale.reference = &reference;
    }
    auto sc = scaleAndAlign(m, scale);
    if (!sc) return makeError(scan.string() + ": " + sc.message());
    r.scale = *sc;
    report("scale", 1.0);

    // Units sanity: the size after reading and scaling must be an artefact's (units_check.h).
    {
        Box box;
        for (const auto& p : m.positions) box.extend(p);
        SizeCheckInput in;
        in.scan = scan.string();
        in.diagonalMm = box.diagonal();
        in.unitToMm = s.read.unitToMm;
        in.scaleStepFactor = r.scale.total.scale;
        std::string ext = scan.extension().string();
        for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
        in.gltf = ext == ".gltf" || ext == ".glb";
        in.unitsExplicit = s.unitsExplicit;
        const SizeCheck size = checkArtefactSize(in);
        if (size.refuse) return makeError(size.message);
        if (!size.message.empty()) r.warnings.push_back(size.message);
    }

    r.classification = classify(m, s.classify);
    report("classify", 1.0);

    r.input = m;
    if (s.remeshEnabled) {
        RemeshSettings rs = s.remesh;
        if (!(rs.targetEdge > 0)) rs.targetEdge = r.classification.targetEdge;
        if (rs.maxDistance < 0) rs.maxDistance = r.classification.maxDistance;
        auto out = remesh(m, rs, &r.remesh);
        if (!out) return makeError(scan.string() + ": " + out.message());
        r.master = std::move(*out);
        r.remeshed = true;
    } else {
        r.master = m;
    }
    report("remesh", 1.0);
    // The figures the report promises: measured on the final master against the prepared input.
    const AabbTree inTree(r.input), masterTree(r.master);
    r.inputToMaster = distanceToSurface(r.input, masterTree);
    r.masterToInput = distanceToSurface(r.master, inTree);
    // The dense figures the bound is judged by (surface_sample.h). The remesh measured them on these
    // same two meshes (its input is r.input, its output r.master); without a remesh they are measured here.
    if (r.remeshed) {
        r.inputToMasterDense = r.remesh.inputToOutputDense;
        r.masterToInputDense = r.remesh.outputToInputDense;
    } else {
        DenseDistanceSettings ds;
        ds.samples = s.remesh.verifySamples;
        r.inputToMasterDense = denseDistanceToSurface(r.input, masterTree, 0.0, ds);
        ds.seed ^= 0x9e3779b97f4a7c15ull;
        r.masterToInputDense = denseDistanceToSurface(r.master, inTree, 0.0, ds);
    }
    r.masterClassification = classify(r.master, s.classify);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

namespace {
using json = nlohmann::json;
json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }
json classificationJson(const Classification& c) {
    json j;
    j["bbox_min_mm"] = vec(c.box.min);
    j["bbox_max_mm"] = vec(c.box.max);
    j["bbox_size_mm"] = vec(c.box.size());
    j["diagonal_mm"] = c.diagonal;
    j["mean_edge_mm"] = c.meanEdge;
    j["diagonal_over_mean_edge"] = c.resolutionRatio;
    j["distribution"] = c.distribution;
    j["e2_over_e1"] = c.e2OverE1;
    j["e3_over_e1"] = c.e3OverE1;
    j["vertices"] = c.vertices;
    j["edges"] = c.edges;
    j["faces"] = c.faces;
    j["components"] = c.components;
    j["boundary_loops"] = c.boundaryLoops;
    j["euler_characteristic"] = c.eulerCharacteristic;
    j["genus"] = c.genus;
    j["closed"] = c.closed;
    j["area_mm2"] = c.area;
    j["volume_mm3"] = c.closed ? json(c.volume) : json(nullptr);
    j["cavity_ratio"] = c.cavityRatio ? json(*c.cavityRatio) : json(nullptr);
    j["score"] = c.score;
    j["recommendations"] = {{"target_edge_mm", c.targetEdge},
                            {"max_distance_mm", c.maxDistance},
                            {"mid_triangles", c.midTriangles},
                            {"low_triangles", c.lowTriangles},
                            {"normal_map_exponent", c.normalMapExponent},
                            {"normal_map_size", c.normalMapSize}};
    return j;
}
json similarityJson(const Similarity& t) {
    json rot = json::array();
    for (int r = 0; r < 3; ++r) rot.push_back({t.rotation[0][r], t.rotation[1][r], t.rotation[2][r]});
    return {{"scale", t.scale}, {"rotation", rot}, {"translation_mm", vec(t.translation)}};
}
json distanceJson(const DistanceStats& d) { return {{"max_mm", d.max}, {"mean_mm", d.mean}, {"rms_mm", d.rms}, {"samples", d.samples}}; }
json denseJson(const DenseDistanceStats& d, bool bounded) {
    return {{"max_mm", d.max}, {"mean_mm", d.mean}, {"rms_mm", d.rms},
            {"area_fraction_beyond_bound", bounded ? json(d.fractionBeyond) : json(nullptr)},
            {"samples", d.samples}, {"vertex_samples", d.vertexSamples}};
}
} // namespace

std::string masterReportJson(const MasterResult& r, const MasterSettings& s) {
    json j;
    j["stage"] = "master";
    j["units"] = "mm";
    j["source"] = r.sourcePath;
    j["unit_to_mm"] = s.read.unitToMm;
    j["read"] = {{"vertices", r.readVertices}, {"faces", r.readFaces}};
    if (!r.colourSource.empty()) j["colour_source"] = r.colourSource;
    const RepairReport& p = r.repair;
    j["repair"] = {{"input_vertices", p.inputVertices}, {"input_faces", p.inputFaces}, {"welded_vertices", p.weldedVertices},
                   {"degenerate_faces", p.degenerateFaces}, {"duplicate_faces", p.duplicateFaces},
                   {"non_manifold_edges", p.nonManifoldEdges}, {"non_manifold_vertex_splits", p.nonManifoldVertexSplits},
                   {"flipped_faces", p.flippedFaces}, {"components", p.componentsFound},
                   {"floating_components_removed", p.floatingComponentsRemoved}, {"floating_faces_removed", p.floatingFacesRemoved},
                   {"holes_found", p.holesFound}, {"holes_filled", p.holesFilled}, {"hole_faces_added", p.holeFacesAdded},
                   {"holes_left_open", p.holesLeftOpen}, {"output_vertices", p.outputVertices}, {"output_faces", p.outputFaces},
                   {"settings", {{"weld_tolerance_mm", s.repair.weldTolerance}, {"floater_fraction", s.repair.floaterFraction},
                                 {"max_hole_edges", s.repair.maxHoleEdges}, {"max_hole_fraction", s.repair.maxHoleFraction}}}};
    json sc;
    sc["marker_scale"] = r.scale.markerScale;
    sc["markers"] = json::array();
    for (auto& m : r.scale.markers) sc["markers"].push_back({{"measured_mm", m.measuredMm}, {"known_mm", m.knownMm}, {"residual_mm", m.residualMm}});
    sc["targets_used"] = r.scale.targetsUsed;
    if (r.scale.targetsUsed) {
        sc["target_transform"] = similarityJson(r.scale.targetTransform);
        sc["targets"] = json::array();
        for (auto& t : r.scale.targets) sc["targets"].push_back({{"id", t.id}, {"residual_mm", t.residualMm}});
        sc["target_rms_mm"] = r.scale.targetRms;
    }
    sc["icp_used"] = r.scale.icpUsed;
    if (r.scale.icpUsed)
        sc["icp"] = {{"iterations", r.scale.icp.iterations}, {"pairs", r.scale.icp.pairs}, {"rms_before_mm", r.scale.icp.rmsBefore},
                     {"rms_after_mm", r.scale.icp.rmsAfter}, {"reference", s.referencePath.string()}};
    sc["total_transform"] = similarityJson(r.scale.total);
    j["scale"] = sc;
    j["classification"] = classificationJson(r.classification);
    json rm;
    rm["enabled"] = r.remeshed;
    if (r.remeshed) {
        const RemeshReport& q = r.remesh;
        rm["target_edge_mm"] = s.remesh.targetEdge > 0 ? s.remesh.targetEdge : r.classification.targetEdge;
        rm["adaptive"] = s.remesh.adaptive;
        rm["max_distance_mm"] = q.maxDistance;
        rm["iterations"] = s.remesh.iterations;
        rm["feature_angle_deg"] = s.remesh.featureAngleDeg;
        rm["splits"] = q.splits;
        rm["collapses"] = q.collapses;
        rm["flips"] = q.flips;
        rm["collapses_refused"] = q.collapsesRefused;
        rm["flips_refused"] = q.flipsRefused;
        rm["refinement_splits"] = q.refinementSplits;
        rm["refinement_rounds"] = q.refinementRounds;
        rm["feature_edges"] = q.featureEdges;
        rm["boundary_edges"] = q.boundaryEdges;
        rm["edge_length_mm"] = {{"mean", q.edges.mean}, {"stddev", q.edges.stddev}, {"min", q.edges.min}, {"max", q.edges.max},
                                {"relative_stddev", q.edges.relStddev}};
        rm["bound_met"] = q.boundMet;
        rm["stencil_bound_met"] = q.stencilBoundMet;
        rm["seconds"] = q.seconds;
    }
    j["remesh"] = rm;
    j["master"] = {{"vertices", r.master.positions.size()}, {"faces", r.master.faces.size()}, {"has_colors", r.master.hasColors()},
                   {"classification", classificationJson(r.masterClassification)}};
    // bound_met follows the dense figures (issue 16); the vertex/centroid check is kept beside them.
    const double bound = r.remesh.maxDistance;
    const bool bounded = r.remeshed && bound > 0;
    j["distance"] = {{"input_to_master", distanceJson(r.inputToMaster)}, {"master_to_input", distanceJson(r.masterToInput)},
                     {"input_to_master_dense", denseJson(r.inputToMasterDense, bounded)},
                     {"master_to_input_dense", denseJson(r.masterToInputDense, bounded)},
                     {"bound_mm", r.remeshed ? json(bound) : json(nullptr)},
                     {"vertex_centroid_bound_met", r.remeshed ? json(!bounded || (r.inputToMaster.max <= bound && r.masterToInput.max <= bound))
                                                              : json(nullptr)},
                     {"bound_met", r.remeshed ? json(!bounded || (r.inputToMasterDense.max <= bound && r.masterToInputDense.max <= bound))
                                              : json(nullptr)}};
    j["warnings"] = r.warnings;
    j["outputs"] = {"master.glb", "master.ply", "report.json"};
    j["seconds"] = r.seconds;
    return j.dump(2) + "\n";
}

Result<void> writeMasterPackage(const std::filesystem::path& dir, const MasterResult& r, const MasterSettings& s) {
    // Each file is written atomically; a whole package is made atomic by its caller's output folder
    // (package/output_folder.h: `vitrine master` and `vitrine process` write into its staging folder).
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return makeError(dir.string() + ": cannot create the output folder: " + ec.message());
    asset::Primitive prim = toPrimitive(r.master);
    // The glb's normals are split at the remesher's feature angle, so the creases it kept shade sharp; the PLY
    // (the scholars' full-precision copy) keeps one vertex per position.
    asset::Scene scene = asset::sceneFromPrimitive(toPrimitive(r.master, s.remesh.featureAngleDeg), "master", r.sourcePath);
    scene.materials.push_back(scanMaterial("master", r.master.hasColors()));
    scene.meshes[0].primitives[0].material = 0;
    if (auto w = writeGlb(dir / "master.glb", scene); !w) return w.error();
    PlyWriteOptions po;
    po.doublePositions = true; // full precision
    po.comment = "vitrine master, units mm";
    if (auto w = writePly(dir / "master.ply", prim, po, &r.master.positions); !w) return w.error();
    return writeFileAtomically(dir / "report.json", std::string_view(masterReportJson(r, s)));
}

} // namespace vitrine::pipeline::master
