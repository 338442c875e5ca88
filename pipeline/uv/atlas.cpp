// buildAtlas (atlas.h): validation, then charts -> disks -> LSCM (split and redo on flips or stretch)
// -> packing at the chosen texture size -> hardened primitive and the distortion report.
#include "uv_detail.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <string>

namespace vitrine::pipeline::uv {

const char* partitionName(Partition p) {
    switch (p) {
    case Partition::Organic: return "organic";
    case Partition::Geometric: return "geometric";
    default: return "auto";
    }
}

namespace {

using detail::Chart;
using detail::MeshInfo;

Result<void> validate(const master::TriMesh& mesh, const AtlasSettings& s) {
    auto err = [](const std::string& m) { return Result<void>(makeError("uv atlas: " + m)); };
    if (mesh.faces.empty()) return err("the mesh has no triangles");
    if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size())
        return err(std::to_string(mesh.colors.size()) + " colours for " + std::to_string(mesh.positions.size()) + " vertices");
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const auto& p = mesh.positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return err("vertex " + std::to_string(i) + " has a non-finite position");
    }
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
        const auto& t = mesh.faces[f];
        for (auto v : t)
            if (v >= mesh.positions.size())
                return err("face " + std::to_string(f) + " uses vertex " + std::to_string(v) + " of " + std::to_string(mesh.positions.size()));
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return err("face " + std::to_string(f) + " repeats a vertex");
    }
    if (s.size != 0 && (s.size < 16 || s.size > 16384 || (s.size & (s.size - 1)) != 0))
        return err("texture size " + std::to_string(s.size) + " is not a power of two in [16, 16384]");
    if (s.paddingPx < 0 || s.paddingPx > 64) return err("padding " + std::to_string(s.paddingPx) + " px is outside [0, 64]");
    if (!(s.featureAngleDeg > 0 && s.featureAngleDeg < 180)) return err("feature angle must be in (0, 180) degrees");
    if (!(s.creaseAngleDeg > 0 && s.creaseAngleDeg <= 180)) return err("crease angle must be in (0, 180] degrees");
    if (!(s.organicConeDeg > 0 && s.organicConeDeg < 90)) return err("organic cone must be in (0, 90) degrees");
    if (!(s.maxChartStretch >= 1)) return err("maxChartStretch must be >= 1");
    if (!(s.minChartAreaFraction >= 0 && s.minChartAreaFraction < 0.5)) return err("minChartAreaFraction must be in [0, 0.5)");
    if (s.lloydIterations < 0 || s.lloydIterations > 100) return err("lloydIterations must be in [0, 100]");
    if (s.arapIterations < 0 || s.arapIterations > 100) return err("arapIterations must be in [0, 100]");
    return {};
}

} // namespace

Partition choosePartition(const master::TriMesh& mesh, double featureAngleDeg) {
    if (mesh.faces.empty()) return Partition::Organic;
    return detail::edgeStatistics(detail::buildMeshInfo(mesh), featureAngleDeg).partition;
}

Result<Atlas> buildAtlas(const master::TriMesh& mesh, const AtlasSettings& settings, const ProgressFn& progress) {
    const auto start = std::chrono::steady_clock::now();
    if (auto ok = validate(mesh, settings); !ok) return ok.error();
    auto report = [&](double f) {
        if (progress) progress("uv", f);
    };
    const MeshInfo info = detail::buildMeshInfo(mesh);
    if (!(info.totalArea > 0)) return makeError("uv atlas: the mesh has zero surface area");
    Atlas atlas;
    AtlasReport& rep = atlas.report;
    const detail::Partitioning part = detail::partitionCharts(info, settings);
    rep.partition = part.used, rep.sharpEdgeFraction = part.sharpFraction, rep.flatEdgeFraction = part.flatFraction;
    report(0.2);

    // Charts -> disks -> flattened; failures are split and redone.
    std::deque<std::vector<std::uint32_t>> work;
    {
        std::vector<std::vector<std::uint32_t>> byChart(part.charts);
        for (size_t f = 0; f < mesh.faces.size(); ++f) byChart[part.chartOfFace[f]].push_back(std::uint32_t(f));
        for (auto& c : byChart)
            for (auto& piece : detail::connectedPieces(info, c)) work.push_back(std::move(piece)); // smoothing may cut one
    }
    std::vector<Chart> charts;
    size_t doneFaces = 0;
    while (!work.empty()) {
        std::vector<std::uint32_t> faces = std::move(work.front());
        work.pop_front();
        auto split = [&](size_t& counter) {
            ++counter;
            for (auto& p : detail::splitChart(info, faces)) work.push_back(std::move(p));
        };
        if (faces.size() > 1 && !detail::isDisk(info, faces)) {
            split(rep.splitsTopology);
            continue;
        }
        Chart chart = detail::makeChart(info, faces);
        detail::FlattenStats stats;
        const bool solved = detail::flattenLscm(info, chart, stats);
        if (solved && stats.flipped == 0 && detail::refineArap(info, chart, settings.arapIterations, stats)) ++rep.arapCharts;
        if (faces.size() > 1 && (!solved || stats.flipped > 0)) {
            split(rep.splitsFlip);
            continue;
        }
        if (faces.size() > 1 && stats.stretchL2 > settings.maxChartStretch) {
            split(rep.splitsStretch);
            continue;
        }
        // glTF's v points down (atlas.h): mirror so that the texture is not mirrored on the surface.
        for (auto& q : chart.uv) q.y = -q.y;
        detail::orientToMinimalBox(chart);
        doneFaces += faces.size();
        report(0.2 + 0.5 * double(doneFaces) / double(mesh.faces.size()));
        charts.push_back(std::move(chart));
    }
    rep.charts = charts.size();

    // Texture size (atlas.h, step 4) and packing.
    rep.masterTriangles = settings.masterTriangles ? settings.masterTriangles : mesh.faces.size();
    rep.paddingPx = settings.paddingPx;
    const double An = double(rep.masterTriangles);
    detail::Packed packed;
    int size = 0;
    if (settings.size > 0) {
        size = settings.size;
        packed = detail::packToSize(charts, size, settings.paddingPx);
        if (packed.scale <= 0)
            return makeError("uv atlas: " + std::to_string(charts.size()) + " charts do not fit a " + std::to_string(size) + "^2 atlas with " +
                             std::to_string(settings.paddingPx) + " px padding");
        rep.sizeRuleMet = An <= double(size) * size * packed.fillRate;
    } else {
        for (int n = 8; n <= 13; ++n) {
            const int sz = 1 << n;
            if (An > double(sz) * sz && n < 13) continue; // even a full atlas would miss the rule
            // The horizon packer first; the bitmap refinement (slower) only where it could close the gap
            // (it has never gained more than 25 % fill on the test meshes).
            detail::Packed p = detail::packToSize(charts, sz, settings.paddingPx, false);
            if (p.scale <= 0) continue;
            if (An > double(sz) * sz * p.fillRate * 1.3 && n < 13) continue;
            p = detail::packToSize(charts, sz, settings.paddingPx, true);
            packed = std::move(p), size = sz;
            rep.sizeRuleMet = An <= double(sz) * sz * packed.fillRate;
            if (rep.sizeRuleMet) break;
        }
        if (size == 0)
            return makeError("uv atlas: " + std::to_string(charts.size()) + " charts do not fit an 8192^2 atlas with " +
                             std::to_string(settings.paddingPx) + " px padding");
    }
    report(0.9);
    for (size_t c = 0; c < charts.size(); ++c) charts[c].uv = std::move(packed.uv[c]);
    rep.textureSize = size;
    rep.fillRate = packed.fillRate;
    rep.texelSizeMm = 1.0 / packed.scale;
    detail::measureDistortion(mesh, charts, rep);
    detail::buildPrimitive(mesh, charts, settings.creaseAngleDeg, atlas);
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(1.0);
    return atlas;
}

} // namespace vitrine::pipeline::uv
