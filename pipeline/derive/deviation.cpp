// Deviation between two surfaces (see deviation.h): sampling, signed closest-point distances, figures.
#include "vitrine/pipeline/derive/deviation.h"

#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/surface_sample.h"

#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace vitrine::pipeline::derive {
namespace {

using master::TriMesh;

Result<void> validate(const TriMesh& m, const char* what) {
    if (m.faces.empty() || m.positions.empty()) return makeError(std::string(what) + ": the mesh has no triangles");
    for (const auto& p : m.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return makeError(std::string(what) + ": non-finite vertex coordinate");
    for (const auto& f : m.faces)
        for (auto i : f)
            if (i >= m.positions.size()) return makeError(std::string(what) + ": face index out of range");
    return {};
}

// Sample points: every vertex, then `count` points uniform in area (master/surface_sample.h, shared
// with the master's dense bound).
std::vector<glm::dvec3> samplePoints(const TriMesh& m, size_t count, std::uint64_t seed) {
    std::vector<glm::dvec3> pts(m.positions);
    const std::vector<glm::dvec3> area = master::areaUniformSamples(m, count, seed);
    pts.insert(pts.end(), area.begin(), area.end());
    return pts;
}

glm::dvec3 faceNormal(const TriMesh& m, std::uint32_t f) {
    const auto& t = m.faces[f];
    const glm::dvec3 n = glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    const double l = glm::length(n);
    return l > 0 ? n / l : glm::dvec3(0.0);
}

// Signed distances from `pts` to the surface of `tree`; sign from the closest face's normal.
std::vector<double> signedDistances(const std::vector<glm::dvec3>& pts, const master::AabbTree& tree) {
    std::vector<double> d(pts.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pts.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
            const master::ClosestPoint c = tree.closest(pts[i]);
            const double dist = std::sqrt(c.distance2);
            const double side = glm::dot(pts[i] - c.point, faceNormal(tree.mesh(), c.face));
            d[i] = side < 0 ? -dist : dist;
        }
    });
    return d;
}

OneSidedDeviation summarise(const std::vector<double>& d) {
    OneSidedDeviation s;
    s.samples = d.size();
    if (d.empty()) return s;
    double sum = 0, sum2 = 0;
    for (double x : d) sum += x, sum2 += x * x, s.maxAbs = std::max(s.maxAbs, std::abs(x));
    s.mean = sum / double(d.size());
    s.rms = std::sqrt(sum2 / double(d.size()));
    s.stddev = std::sqrt(std::max(0.0, sum2 / double(d.size()) - s.mean * s.mean));
    return s;
}

} // namespace

Result<DeviationReport> measureDeviation(const TriMesh& reference, const TriMesh& test, const DeviationSettings& settings) {
    if (auto v = validate(reference, "reference mesh"); !v) return v.error();
    return measureDeviation(master::AabbTree(reference), test, settings);
}

Result<DeviationReport> measureDeviation(const master::AabbTree& refTree, const TriMesh& test, const DeviationSettings& settings) {
    const auto t0 = std::chrono::steady_clock::now();
    const TriMesh& reference = refTree.mesh();
    if (auto v = validate(reference, "reference mesh"); !v) return v.error();
    if (auto v = validate(test, "test mesh"); !v) return v.error();
    const master::AabbTree testTree(test);
    const auto testPts = samplePoints(test, settings.samplesPerSurface, settings.seed);
    const auto refPts = samplePoints(reference, settings.samplesPerSurface, settings.seed ^ 0x9e3779b97f4a7c15ull);
    std::vector<double> dTest = signedDistances(testPts, refTree);
    std::vector<double> dRef = signedDistances(refPts, testTree);
    // A reference point outside the test surface means the test lies inside the reference there.
    for (double& x : dRef) x = -x;

    DeviationReport r;
    r.diagonal = master::bounds(reference).diagonal();
    r.vertexDeviation.assign(dTest.begin(), dTest.begin() + std::ptrdiff_t(test.positions.size()));
    r.testToReference = summarise(dTest);
    r.referenceToTest = summarise(dRef);
    std::vector<double> all = std::move(dTest);
    all.insert(all.end(), dRef.begin(), dRef.end());
    const OneSidedDeviation pooled = summarise(all);
    r.mean = pooled.mean, r.stddev = pooled.stddev, r.rms = pooled.rms, r.samples = pooled.samples;
    r.hausdorff = std::max(r.testToReference.maxAbs, r.referenceToTest.maxAbs);
    size_t within = 0;
    for (double x : all) within += std::abs(x - r.mean) <= r.stddev ? 1 : 0;
    r.withinOneSigmaPercent = all.empty() ? 0.0 : 100.0 * double(within) / double(all.size());
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

glm::vec4 deviationColour(double d, double range) {
    if (!(range > 0)) range = 1.0;
    const float t = float(std::clamp(d / range, -1.0, 1.0));
    // White at 0, pure blue at -1, pure red at +1 (linear RGB; a symmetric diverging scale).
    if (t < 0) return {1.0f + t, 1.0f + t, 1.0f, 1.0f};
    return {1.0f, 1.0f - t, 1.0f - t, 1.0f};
}

double deviationColourRange(const DeviationReport& report, double rangeMm, double sigmaClamp) {
    if (rangeMm > 0) return rangeMm;
    const double r = sigmaClamp * report.stddev;
    return r > 0 ? r : 1e-3;
}

namespace {

// Colours every vertex of `map` by `sign` x its signed distance to the surface of `tree` (sign -1: the
// distance seen from that surface's side, so that positive still means the test lies outside the
// reference).
TriMesh colouredByDistance(TriMesh map, const master::AabbTree& tree, double sign, double rangeMm) {
    const std::vector<double> d = signedDistances(map.positions, tree);
    map.colors.resize(map.positions.size());
    for (size_t i = 0; i < map.positions.size(); ++i) map.colors[i] = deviationColour(sign * d[i], rangeMm);
    return map;
}

} // namespace

Result<TriMesh> deviationColourMap(const TriMesh& reference, const TriMesh& test, double rangeMm) {
    if (auto v = validate(reference, "reference mesh"); !v) return v.error();
    return deviationColourMap(master::AabbTree(reference), test, rangeMm);
}

Result<TriMesh> deviationColourMap(const master::AabbTree& reference, const TriMesh& test, double rangeMm) {
    if (auto v = validate(reference.mesh(), "reference mesh"); !v) return v.error();
    if (auto v = validate(test, "test mesh"); !v) return v.error();
    constexpr size_t kMaxTriangles = size_t(4) << 20;
    TriMesh map = master::subdivideMidpoints(test);
    while (map.faces.size() * 4 <= std::min(reference.mesh().faces.size(), kMaxTriangles)) map = master::subdivideMidpoints(map);
    return colouredByDistance(std::move(map), reference, 1.0, rangeMm);
}

Result<TriMesh> deviationColourMapOnReference(const TriMesh& reference, const TriMesh& test, double rangeMm) {
    if (auto v = validate(reference, "reference mesh"); !v) return v.error();
    if (auto v = validate(test, "test mesh"); !v) return v.error();
    return colouredByDistance(reference, master::AabbTree(test), -1.0, rangeMm);
}

std::string deviationJson(const DeviationReport& r, int indent) {
    using nlohmann::json;
    auto side = [&](const OneSidedDeviation& s) {
        return json{{"mean_mm", s.mean}, {"stddev_mm", s.stddev}, {"rms_mm", s.rms}, {"max_abs_mm", s.maxAbs}, {"samples", s.samples}};
    };
    json j{{"mean_mm", r.mean},
           {"stddev_mm", r.stddev},
           {"rms_mm", r.rms},
           {"hausdorff_mm", r.hausdorff},
           {"within_one_sigma_percent", r.withinOneSigmaPercent},
           {"diagonal_mm", r.diagonal},
           {"mean_percent_of_diagonal", r.percentOfDiagonal(r.mean)},
           {"stddev_percent_of_diagonal", r.percentOfDiagonal(r.stddev)},
           {"rms_percent_of_diagonal", r.percentOfDiagonal(r.rms)},
           {"hausdorff_percent_of_diagonal", r.percentOfDiagonal(r.hausdorff)},
           {"samples", r.samples},
           {"test_to_reference", side(r.testToReference)},
           {"reference_to_test", side(r.referenceToTest)},
           {"sign", "positive: the test surface lies outside the reference (closest face normal)"},
           {"seconds", r.seconds}};
    return j.dump(indent);
}

} // namespace vitrine::pipeline::derive
