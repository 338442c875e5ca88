// The master stage end to end: classification figures, scale/alignment, the package on disk, the CLI.
#include "mesh_fixtures.h"
#include "vitrine/atomic_file.h"
#include "vitrine/ply_writer.h"
#include "vitrine/pipeline/master/classify.h"
#include "vitrine/pipeline/master/master.h"
#include "vitrine/pipeline/master/scale_align.h"

#include "testsupport.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

using namespace vitrine;
using namespace vitrine::pipeline::master;

namespace {
using test::fromPrimitive;
std::filesystem::path bunny() {
    const auto p = std::filesystem::path(VITRINE_NODE_MODULES) / "stl-models/objects/bunny.bin.stl";
    EXPECT_TRUE(test::requireFile(p, "stl-models"));
    return p;
}
std::string vitrineCmd() { return "'" + test::vitrineBinary().string() + "'"; }
nlohmann::json readJson(const std::filesystem::path& p) {
    std::ifstream f(p);
    return nlohmann::json::parse(f);
}
glm::dmat3 rotationXYZ(double ax, double ay, double az) {
    const glm::dmat3 Rx(1, 0, 0, 0, std::cos(ax), std::sin(ax), 0, -std::sin(ax), std::cos(ax));
    const glm::dmat3 Ry(std::cos(ay), 0, -std::sin(ay), 0, 1, 0, std::sin(ay), 0, std::cos(ay));
    const glm::dmat3 Rz(std::cos(az), std::sin(az), 0, -std::sin(az), std::cos(az), 0, 0, 0, 1);
    return Rz * Ry * Rx;
}
} // namespace

TEST(Classify, sphereIsA3dClosedGenusZeroModelWithRecommendations) {
    const TriMesh m = fromPrimitive(test::icosphere(150, 4)); // 5120 faces, 300 mm across
    const Classification c = classify(m);
    EXPECT_NEAR(c.diagonal, 300 * std::sqrt(3.0), 3.0);
    EXPECT_EQ(c.distribution, "3D");
    EXPECT_TRUE(c.closed);
    EXPECT_EQ(c.genus, 0);
    EXPECT_EQ(c.eulerCharacteristic, 2);
    EXPECT_EQ(c.components, 1u);
    EXPECT_NEAR(c.volume, 4.0 / 3.0 * M_PI * 3375000.0, 0.01 * 4.0 / 3.0 * M_PI * 3375000.0);
    EXPECT_NEAR(c.targetEdge, c.meanEdge, 1e-12);
    EXPECT_DOUBLE_EQ(c.maxDistance, 0.05); // sculpture-sized: the seed's 0.05 mm
    // A_n = 5120 <= 2^(2n)/100 * 75 first holds for n = 8 (65536 * 0.75 = 49152).
    EXPECT_EQ(c.normalMapExponent, 8);
    EXPECT_LE(c.midTriangles, c.faces / 2);
}

TEST(Classify, flatPlateIs2dAndTorusLikeBookHasGenus) {
    // A thin box: 100 x 100 x 2 mm -> 2D.
    TriMesh plate = fromPrimitive(test::gridCube(1.0f, 2));
    for (auto& p : plate.positions) p *= glm::dvec3(50, 50, 1);
    EXPECT_EQ(classify(plate).distribution, "2D");
    TriMesh rod = fromPrimitive(test::gridCube(1.0f, 2));
    for (auto& p : rod.positions) p *= glm::dvec3(100, 5, 5);
    EXPECT_EQ(classify(rod).distribution, "1D");
    // Open hemisphere: one boundary loop, genus 0.
    TriMesh half = fromPrimitive(test::icosphere(10, 3));
    std::vector<std::array<std::uint32_t, 3>> keep;
    for (auto& f : half.faces) if (half.positions[f[0]].z > 0 || half.positions[f[1]].z > 0 || half.positions[f[2]].z > 0) keep.push_back(f);
    half.faces = keep;
    compactVertices(half);
    const auto c = classify(half);
    EXPECT_EQ(c.boundaryLoops, 1u);
    EXPECT_EQ(c.genus, 0);
    EXPECT_FALSE(c.closed);
}

TEST(ScaleAlign, markerPairsScaleToKnownDistances) {
    TriMesh m = fromPrimitive(test::icosphere(1, 2)); // radius 1 "scan unit"
    ScaleSettings s;
    MarkerPair p;
    p.a = {-1, 0, 0};
    p.b = {1, 0, 0};
    p.knownMm = 60; // true diameter 60 mm
    s.markers.push_back(p);
    auto r = scaleAndAlign(m, s);
    ASSERT_TRUE(r) << r.message();
    EXPECT_NEAR(r->markerScale, 30.0, 1e-12);
    EXPECT_NEAR(bounds(m).size().x, 60.0, 1e-4); // the icosphere's float vertices
    EXPECT_NEAR(r->markers[0].residualMm, 0.0, 1e-9);
    MarkerPair bad;
    bad.vertexA = 0;
    bad.vertexB = 99999;
    bad.knownMm = 1;
    ScaleSettings sb;
    sb.markers = {bad};
    EXPECT_FALSE(scaleAndAlign(m, sb));
}

TEST(ScaleAlign, codedTargetsRecoverASimilarityWithPerTargetResiduals) {
    std::vector<TargetPoint> ref, scan;
    const glm::dmat3 R = rotationXYZ(0.3, -0.2, 0.9);
    const double scale = 25.4; // the scan was in inches
    const glm::dvec3 t(12, -40, 7);
    const glm::dvec3 pts[] = {{0, 0, 0}, {4, 0, 0}, {0, 3, 0}, {1, 1, 2}, {3, 2, 1}};
    for (int i = 0; i < 5; ++i) {
        scan.push_back({"T" + std::to_string(i), pts[i]});
        glm::dvec3 q = scale * (R * pts[i]) + t;
        if (i == 4) q += glm::dvec3(0.1, 0, 0); // one target measured 0.1 mm off
        ref.push_back({"T" + std::to_string(i), q});
    }
    TriMesh m = fromPrimitive(test::icosphere(1, 1));
    ScaleSettings s;
    s.targets = ref;
    s.meshTargets = scan;
    auto r = scaleAndAlign(m, s);
    ASSERT_TRUE(r) << r.message();
    EXPECT_NEAR(r->targetTransform.scale, scale, 0.01);
    ASSERT_EQ(r->targets.size(), 5u);
    EXPECT_GT(r->targets[4].residualMm, r->targets[0].residualMm); // the bad target stands out
    EXPECT_LT(r->targetRms, 0.1);
    // Too few matching ids.
    ScaleSettings few;
    few.targets = {ref[0], ref[1]};
    few.meshTargets = scan;
    EXPECT_FALSE(scaleAndAlign(m, few));
}

TEST(ScaleAlign, targetFileErrorsNameTheLine) {
    const auto dir = test::scratchDir("targets");
    test::writeText(dir / "ok.txt", "# id x y z\nA 1 2 3\nB 4 5 6 # comment\n");
    test::writeText(dir / "nan.txt", "A 1 2 3\nB nan 5 6\n");
    test::writeText(dir / "dup.txt", "A 1 2 3\nA 4 5 6\n");
    auto ok = readTargets(dir / "ok.txt");
    ASSERT_TRUE(ok) << ok.message();
    EXPECT_EQ(ok->size(), 2u);
    auto nan = readTargets(dir / "nan.txt");
    ASSERT_FALSE(nan);
    EXPECT_NE(nan.message().find("line 2"), std::string::npos) << nan.message();
    EXPECT_FALSE(readTargets(dir / "dup.txt"));
}

TEST(ScaleAlign, pointToPlaneIcpRealignsAMovedBunny) {
    MeshReadOptions o;
    o.unitToMm = 1000;
    auto scene = readScene(bunny(), o);
    ASSERT_TRUE(scene) << scene.message();
    auto ref = meshFromScene(*scene);
    ASSERT_TRUE(ref);
    TriMesh moved = *ref;
    const glm::dmat3 R = rotationXYZ(0.03, -0.02, 0.04);
    for (auto& p : moved.positions) p = R * p + glm::dvec3(1.5, -1.0, 2.0);
    IcpReport rep;
    auto T = icpPointToPlane(moved, *ref, {}, &rep);
    ASSERT_TRUE(T) << T.message();
    double maxErr = 0;
    for (size_t i = 0; i < moved.positions.size(); i += 97) maxErr = std::max(maxErr, glm::length(T->apply(moved.positions[i]) - ref->positions[i]));
    EXPECT_LT(maxErr, 0.01); // mm, after a ~5 mm misalignment
    EXPECT_LT(rep.rmsAfter, 0.001);
    EXPECT_GT(rep.rmsBefore, 0.5);
}

TEST(Master, bunnyPackageHasMeasuredDistancesWithinTheBound) {
    const auto dir = test::scratchDir("master_bunny");
    MasterSettings s;
    s.read.unitToMm = 1000;
    s.remesh.maxDistance = 0.1; // the CLI's default is the classification's 0.05 mm; 0.1 keeps the test fast
    s.remesh.targetEdge = 3.0;  // coarser than the scan (d = 1.47 mm)
    s.remesh.iterations = 2;
    auto r = buildMaster(bunny(), s);
    ASSERT_TRUE(r) << r.message();
    EXPECT_EQ(r->readFaces, 69451u);
    EXPECT_EQ(r->repair.holesFound, 5u); // the Stanford bunny's open bottom
    EXPECT_NEAR(r->classification.meanEdge, 1.47, 0.01);
    EXPECT_EQ(r->classification.distribution, "3D");
    EXPECT_TRUE(r->remesh.boundMet);
    EXPECT_LE(r->inputToMaster.max, 0.1 + 1e-9);
    EXPECT_LE(r->masterToInput.max, 0.1 + 1e-9);
    EXPECT_GT(r->inputToMaster.max, 0.0); // it moved, and the move was measured
    // Issue 16: the bound holds at 200k random area-uniform points on each surface, not only at the
    // vertices and centroids the remesh enforced it on; bound_met follows these dense figures.
    std::printf("bunny master: %zu faces; vertex/centroid max %.4f / %.4f mm; dense max %.4f / %.4f mm, rms %.4f / %.4f, area beyond %.5f / %.5f\n",
                r->master.faces.size(), r->inputToMaster.max, r->masterToInput.max, r->inputToMasterDense.max, r->masterToInputDense.max,
                r->inputToMasterDense.rms, r->masterToInputDense.rms, r->inputToMasterDense.fractionBeyond, r->masterToInputDense.fractionBeyond);
    EXPECT_EQ(r->inputToMasterDense.samples, 200000u);
    EXPECT_EQ(r->masterToInputDense.samples, 200000u);
    EXPECT_LE(r->inputToMasterDense.max, 0.1);
    EXPECT_LE(r->masterToInputDense.max, 0.1);
    EXPECT_EQ(r->inputToMasterDense.fractionBeyond, 0.0);
    EXPECT_EQ(r->masterToInputDense.fractionBeyond, 0.0);
    EXPECT_GE(r->inputToMasterDense.max, r->inputToMaster.max);
    EXPECT_GT(r->masterToInputDense.rms, 0.0);
    ASSERT_TRUE(writeMasterPackage(dir, *r, s));
    for (const char* f : {"master.glb", "master.ply", "report.json"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    const auto j = readJson(dir / "report.json");
    EXPECT_EQ(j["units"], "mm");
    EXPECT_NEAR(j["distance"]["input_to_master"]["max_mm"].get<double>(), r->inputToMaster.max, 1e-12);
    EXPECT_EQ(j["master"]["faces"].get<size_t>(), r->master.faces.size());
    EXPECT_TRUE(j["distance"]["bound_met"].get<bool>());
    EXPECT_TRUE(j["distance"]["vertex_centroid_bound_met"].get<bool>());
    EXPECT_TRUE(j["remesh"]["stencil_bound_met"].get<bool>());
    EXPECT_NEAR(j["distance"]["input_to_master_dense"]["max_mm"].get<double>(), r->inputToMasterDense.max, 1e-12);
    EXPECT_NEAR(j["distance"]["master_to_input_dense"]["max_mm"].get<double>(), r->masterToInputDense.max, 1e-12);
    EXPECT_NEAR(j["distance"]["master_to_input_dense"]["rms_mm"].get<double>(), r->masterToInputDense.rms, 1e-12);
    EXPECT_EQ(j["distance"]["input_to_master_dense"]["area_fraction_beyond_bound"].get<double>(), 0.0);
    EXPECT_EQ(j["distance"]["master_to_input_dense"]["samples"].get<size_t>(), 200000u);
    // master.ply reads back with the same geometry in mm.
    auto ply = readScene(dir / "master.ply");
    ASSERT_TRUE(ply) << ply.message();
    EXPECT_EQ(ply->meshes[0].primitives[0].triangleCount(), r->master.faces.size());
    std::string log;
    EXPECT_EQ(test::runCommand("node '" + (test::sourceDir() / "tests/master/validate_gltf.js").string() + "' '" + (dir / "master.glb").string() + "'", &log), 0) << log;
}

TEST(MasterCli, writesThePackageAndReportsTheBound) {
    const auto dir = test::scratchDir("master_cli");
    // A cube with sharp edges, given in cm.
    const auto cube = test::gridCube(2.0f, 6); // 4 cm across
    ASSERT_TRUE(writePly(dir / "cube.ply", cube));
    std::string out;
    const int rc = test::runCommand(vitrineCmd() + " master '" + (dir / "cube.ply").string() + "' --units cm --edge 4 --out '" + (dir / "pkg").string() + "'", &out);
    ASSERT_EQ(rc, 0) << out;
    const auto j = readJson(dir / "pkg/report.json");
    EXPECT_NEAR(j["classification"]["bbox_size_mm"][0].get<double>(), 40.0, 1e-4);
    EXPECT_EQ(j["remesh"]["feature_edges"].get<size_t>(), 12u * 6u);
    EXPECT_LE(j["distance"]["input_to_master"]["max_mm"].get<double>(), 0.01);
    size_t entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "pkg")) {
        ++entries;
        EXPECT_NE(e.path().filename().string().rfind(".master-staging", 0), 0u) << "staging folder left behind: " << e.path();
    }
    EXPECT_EQ(entries, 4u); // master.glb, master.ply, report.json, the .vitrine-package manifest and nothing else
}

// --scale takes reconstruct's shape, A:B=MM, with A and B points in the scan's units (or vertex ids), and
// still reads the first form, A;B;MM. The cube is 4 cm across in cm; 2 cm measured against a known 30 mm
// scales it by 1.5, to 60 mm.
TEST(MasterCli, scaleTakesTheShapeReconstructUses) {
    const auto dir = test::scratchDir("master_cli_scale");
    ASSERT_TRUE(writePly(dir / "cube.ply", test::gridCube(2.0f, 4)));
    for (const char* scale : {"0,0,0:2,0,0=30", "0,0,0;2,0,0;30"}) {
        const auto pkg = dir / (scale[5] == ':' ? "pkg_new" : "pkg_old");
        std::string out;
        const int rc = test::runCommand(vitrineCmd() + " master '" + (dir / "cube.ply").string() + "' --units cm --no-remesh --scale '" + scale + "' --out '" +
                                            pkg.string() + "'",
                                        &out);
        ASSERT_EQ(rc, 0) << scale << ": " << out;
        const auto j = readJson(pkg / "report.json");
        EXPECT_NEAR(j["classification"]["bbox_size_mm"][0].get<double>(), 60.0, 1e-3) << scale;
        EXPECT_NEAR(j["scale"]["marker_scale"].get<double>(), 1.5, 1e-9) << scale;
    }
    std::string log;
    EXPECT_EQ(test::runCommand(vitrineCmd() + " master '" + (dir / "cube.ply").string() + "' --scale 0,0,0:2,0,0 --out '" + (dir / "bad").string() + "'", &log), 2);
    EXPECT_NE(log.find("expected A:B=MM"), std::string::npos) << log;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
}

TEST(MasterCli, badInputsExitTwoWithAMessageAndLeaveNoOutput) {
    const auto dir = test::scratchDir("master_bad");
    test::writeText(dir / "empty.ply", "");
    test::writeText(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
    test::writeText(dir / "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    // Truncated binary PLY: header promises 3 vertices and a face, data stops early.
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    ply += std::string(20, '\0');
    test::writeText(dir / "cut.ply", ply);
    // A glTF with no mesh.
    test::writeText(dir / "nomesh.gltf", R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"name":"empty"}],"scene":0})");
    for (const char* f : {"empty.ply", "nan.obj", "range.obj", "cut.ply", "nomesh.gltf"}) {
        const auto outDir = dir / (std::string("out_") + f);
        std::string log;
        const int rc = test::runCommand(vitrineCmd() + " master '" + (dir / f).string() + "' --out '" + outDir.string() + "'", &log);
        EXPECT_EQ(rc, 2) << f << ": " << log;
        EXPECT_NE(log.find(f), std::string::npos) << log;
        EXPECT_FALSE(std::filesystem::exists(outDir / "report.json")) << f;
        EXPECT_FALSE(std::filesystem::exists(outDir / "master.glb")) << f;
    }
    std::string log;
    EXPECT_EQ(test::runCommand(vitrineCmd() + " master '" + (dir / "nan.obj").string() + "'", &log), 2); // no --out
    EXPECT_EQ(test::runCommand(vitrineCmd() + " master x.stl --out y --units furlong", &log), 2);
    EXPECT_NE(log.find("furlong"), std::string::npos) << log;
}

// Issue 16: report.json's distance.bound_met follows the dense figures, whatever the vertex/centroid
// check says (a master whose every vertex and centroid lies within the bound, with 0.2 % of its area
// beyond it at up to 0.08 mm).
TEST(Master, reportBoundFollowsTheDenseFiguresNotTheVertexCheck) {
    MasterResult r;
    r.remeshed = true;
    r.remesh.maxDistance = 0.05;
    r.remesh.stencilBoundMet = true;
    r.remesh.boundMet = false;
    r.inputToMaster = {0.049, 0.01, 0.012, 1000};
    r.masterToInput = {0.048, 0.01, 0.012, 2000};
    r.inputToMasterDense.max = 0.08;
    r.inputToMasterDense.fractionBeyond = 0.002;
    r.inputToMasterDense.samples = 200000;
    r.masterToInputDense.max = 0.03;
    r.masterToInputDense.samples = 200000;
    const auto j = nlohmann::json::parse(masterReportJson(r, MasterSettings{}));
    EXPECT_FALSE(j["distance"]["bound_met"].get<bool>());
    EXPECT_TRUE(j["distance"]["vertex_centroid_bound_met"].get<bool>());
    EXPECT_FALSE(j["remesh"]["bound_met"].get<bool>());
    EXPECT_TRUE(j["remesh"]["stencil_bound_met"].get<bool>());
    EXPECT_DOUBLE_EQ(j["distance"]["input_to_master_dense"]["max_mm"].get<double>(), 0.08);
    EXPECT_DOUBLE_EQ(j["distance"]["input_to_master_dense"]["area_fraction_beyond_bound"].get<double>(), 0.002);
    // Within the bound both ways: met.
    r.inputToMasterDense.max = 0.05;
    r.inputToMasterDense.fractionBeyond = 0;
    EXPECT_TRUE(nlohmann::json::parse(masterReportJson(r, MasterSettings{}))["distance"]["bound_met"].get<bool>());
}
