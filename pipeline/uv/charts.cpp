// The semantic chart partition (atlas.h, step 1; uv_detail.h).
//   Statistics (Auto): the share of interior edge length whose dihedral angle exceeds featureAngleDeg
//   (sharp) and the share under 2 degrees (flat). Man-made surfaces are mostly flat with a few sharp
//   creases; scanned organic ones have a continuum of small angles. Geometric when sharp >= 0.5 % and
//   flat >= 50 % (the master stage's classify.h reads shape from simple global measures the same way).
//   Geometric: regions of equal dominant normal direction (the closest of +-X, +-Y, +-Z), never
//   crossing a sharp edge.
//   Organic: variational region growing (Cohen-Steiner, Alliez & Desbrun 2004, "Variational Shape
//   Approximation", Lloyd iterations on normal proxies) with the D-Charts cone bound (Julius, Kraevoy &
//   Sheffer 2005: every face within organicConeDeg of its chart's proxy normal, so that a chart is a
//   height field over it and stays disk-like) and a compactness term in the growth priority.
//   Both: charts under minChartAreaFraction of the area merge into the neighbour they share the
//   longest border with (not across a sharp edge in geometric mode).
#include "uv_detail.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

namespace vitrine::pipeline::uv::detail {

namespace {

double edgeLength(const MeshInfo& info, std::uint32_t f, int k) {
    const auto& t = info.mesh->faces[f];
    return glm::length(info.mesh->positions[t[k]] - info.mesh->positions[t[(k + 1) % 3]]);
}

int dominantAxis(const glm::dvec3& n) {
    const glm::dvec3 a = glm::abs(n);
    const int i = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
    return i * 2 + (n[i] < 0 ? 1 : 0);
}

// Flood fill of faces with the same label, not crossing edges where `barrier` says so.
template <typename Barrier> int floodLabels(const MeshInfo& info, const std::vector<int>& label, std::vector<int>& chart, Barrier barrier) {
    const size_t nf = label.size();
    chart.assign(nf, -1);
    int n = 0;
    std::vector<std::uint32_t> stack;
    for (size_t s = 0; s < nf; ++s) {
        if (chart[s] >= 0) continue;
        chart[s] = n, stack.assign(1, std::uint32_t(s));
        while (!stack.empty()) {
            const auto f = stack.back();
            stack.pop_back();
            for (int k = 0; k < 3; ++k) {
                const int g = info.neighbour[f][k];
                if (g < 0 || chart[g] >= 0 || label[g] != label[f] || barrier(f, k)) continue;
                chart[g] = n, stack.push_back(std::uint32_t(g));
            }
        }
        ++n;
    }
    return n;
}

struct Grow {
    double cost;
    std::uint32_t face;
    int chart;
    bool operator<(const Grow& o) const { return cost > o.cost; } // min-heap
};

// Simultaneous growth from seeds with fixed proxies (VSA's partitioning step). Faces no chart can take
// within the cone start new charts, grown the same way with their own normal as proxy.
void growCharts(const MeshInfo& info, double cosCone, std::vector<std::uint32_t> seeds, std::vector<int>& chart) {
    const size_t nf = info.normal.size();
    chart.assign(nf, -1);
    std::vector<glm::dvec3> proxy, seedCentroid;
    std::vector<double> chartArea;
    std::priority_queue<Grow> pq;
    auto addSeed = [&](std::uint32_t f) {
        const int c = int(proxy.size());
        proxy.push_back(glm::length(info.normal[f]) > 0 ? info.normal[f] : glm::dvec3(0, 0, 1));
        seedCentroid.push_back(info.centroid[f]);
        chartArea.push_back(0);
        pq.push({0, f, c});
    };
    auto run = [&] {
        while (!pq.empty()) {
            const Grow g = pq.top();
            pq.pop();
            if (chart[g.face] >= 0) continue;
            chart[g.face] = g.chart;
            chartArea[g.chart] += info.area[g.face];
            const double radius = std::sqrt(std::max(chartArea[g.chart], 1e-12) / M_PI);
            for (int k = 0; k < 3; ++k) {
                const int h = info.neighbour[g.face][k];
                if (h < 0 || chart[h] >= 0) continue;
                const double d = glm::dot(info.normal[h], proxy[g.chart]);
                if (d < cosCone && info.area[h] > 0) continue;
                const double cost = (1 - d) / (1 - cosCone) + glm::length(info.centroid[h] - seedCentroid[g.chart]) / radius;
                pq.push({cost, std::uint32_t(h), g.chart});
            }
        }
    };
    for (auto s : seeds) addSeed(s);
    run();
    for (size_t f = 0; f < nf; ++f)
        if (chart[f] < 0) addSeed(std::uint32_t(f)), run();
}

// Lloyd step: each chart's proxy normal (area-weighted mean) and its new seed, the face nearest the
// chart's centroid among those within half the cone of the proxy.
std::vector<std::uint32_t> reseed(const MeshInfo& info, const std::vector<int>& chart, int n, double cosHalfCone) {
    std::vector<glm::dvec3> nsum(n, glm::dvec3(0)), csum(n, glm::dvec3(0));
    std::vector<double> asum(n, 0);
    for (size_t f = 0; f < chart.size(); ++f) {
        nsum[chart[f]] += info.normal[f] * info.area[f];
        csum[chart[f]] += info.centroid[f] * info.area[f];
        asum[chart[f]] += info.area[f];
    }
    std::vector<double> best(n, 1e300);
    std::vector<std::uint32_t> seeds(n, 0);
    std::vector<bool> found(n, false);
    for (size_t f = 0; f < chart.size(); ++f) {
        const int c = chart[f];
        const glm::dvec3 N = glm::length(nsum[c]) > 0 ? glm::normalize(nsum[c]) : glm::dvec3(0, 0, 1);
        const glm::dvec3 C = asum[c] > 0 ? csum[c] / asum[c] : info.centroid[f];
        const bool inCone = glm::dot(info.normal[f], N) >= cosHalfCone;
        const double d = glm::length(info.centroid[f] - C) + (inCone ? 0.0 : 1e100);
        if (!found[c] || d < best[c]) best[c] = d, seeds[c] = std::uint32_t(f), found[c] = true;
    }
    return seeds;
}

// Merges charts under minArea into the neighbour sharing the longest border (allowed(f, k) says an
// edge may be crossed). Returns the renumbered chart count.
template <typename Allowed> int mergeSmall(const MeshInfo& info, std::vector<int>& chart, int n, double minArea, Allowed allowed) {
    for (int pass = 0; pass < 3; ++pass) {
        std::vector<double> area(n, 0);
        for (size_t f = 0; f < chart.size(); ++f) area[chart[f]] += info.area[f];
        std::vector<std::map<int, double>> border(n);
        for (size_t f = 0; f < chart.size(); ++f)
            for (int k = 0; k < 3; ++k) {
                const int g = info.neighbour[f][k];
                if (g >= 0 && chart[g] != chart[f] && allowed(std::uint32_t(f), k))
                    border[chart[f]][chart[g]] += edgeLength(info, std::uint32_t(f), k);
            }
        std::vector<int> target(n);
        bool changed = false;
        for (int c = 0; c < n; ++c) {
            target[c] = c;
            if (area[c] >= minArea || border[c].empty()) continue;
            int best = -1;
            double len = -1;
            for (auto [d, l] : border[c])
                if (l > len && (area[d] >= minArea || d < c)) best = d, len = l; // merge into a big one or an earlier one
            if (best >= 0) target[c] = best, changed = true;
        }
        // Resolve chains (c -> d -> e) and renumber.
        for (int c = 0; c < n; ++c) {
            int t = c, guard = 0;
            while (target[t] != t && guard++ < n) t = target[t];
            target[c] = t;
        }
        std::vector<int> id(n, -1);
        int m = 0;
        for (int c = 0; c < n; ++c)
            if (target[c] == c) id[c] = m++;
        for (auto& c : chart) c = id[target[c]];
        n = m;
        if (!changed) break;
    }
    return n;
}

// Boundary smoothing: a face with at least two of its three neighbours in one other chart moves
// there. Greedy growth leaves one-edge "spikes" along chart borders; they cost packing space and
// seam length and carry no shape information.
void smoothBorders(const MeshInfo& info, std::vector<int>& chart, int passes) {
    for (int pass = 0; pass < passes; ++pass) {
        bool changed = false;
        for (size_t f = 0; f < chart.size(); ++f) {
            const auto& nb = info.neighbour[f];
            for (int k = 0; k < 3; ++k) {
                const int g = nb[k], h = nb[(k + 1) % 3];
                if (g < 0 || h < 0) continue;
                if (chart[g] == chart[h] && chart[g] != chart[f]) {
                    chart[f] = chart[g], changed = true;
                    break;
                }
            }
        }
        if (!changed) break;
    }
}

// Renumbers chart ids to 0..n-1 (some may have vanished); returns n.
int renumber(std::vector<int>& chart) {
    std::map<int, int> id;
    for (auto& c : chart) c = id.emplace(c, int(id.size())).first->second;
    return int(id.size());
}

} // namespace

EdgeStatistics edgeStatistics(const MeshInfo& info, double featureAngleDeg) {
    const size_t nf = info.normal.size();
    double total = 0, sharp = 0, flat = 0;
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const int g = info.neighbour[f][k];
            if (g < int(f)) continue; // each interior edge once; borders skipped
            const double l = edgeLength(info, std::uint32_t(f), k);
            total += l;
            if (info.dihedral[f][k] > featureAngleDeg) sharp += l;
            if (info.dihedral[f][k] < 2.0f) flat += l;
        }
    EdgeStatistics e;
    e.sharpFraction = total > 0 ? sharp / total : 0;
    e.flatFraction = total > 0 ? flat / total : 0;
    e.partition = e.sharpFraction >= 0.005 && e.flatFraction >= 0.5 ? Partition::Geometric : Partition::Organic;
    return e;
}

Partitioning partitionCharts(const MeshInfo& info, const AtlasSettings& settings) {
    Partitioning p;
    const size_t nf = info.normal.size();
    const EdgeStatistics e = edgeStatistics(info, settings.featureAngleDeg);
    p.sharpFraction = e.sharpFraction;
    p.flatFraction = e.flatFraction;
    p.used = settings.partition == Partition::Auto ? e.partition : settings.partition;
    const double minArea = settings.minChartAreaFraction * info.totalArea;
    const float feature = float(settings.featureAngleDeg);
    if (p.used == Partition::Geometric) {
        std::vector<int> label(nf);
        for (size_t f = 0; f < nf; ++f) label[f] = dominantAxis(info.normal[f]);
        auto sharpEdge = [&](std::uint32_t f, int k) { return info.dihedral[f][k] > feature; };
        int n = floodLabels(info, label, p.chartOfFace, sharpEdge);
        n = mergeSmall(info, p.chartOfFace, n, minArea, [&](std::uint32_t f, int k) { return !sharpEdge(f, k); });
        p.charts = n;
        return p;
    }
    const double cone = settings.organicConeDeg * M_PI / 180.0;
    growCharts(info, std::cos(cone), {}, p.chartOfFace);
    int n = 1 + *std::max_element(p.chartOfFace.begin(), p.chartOfFace.end());
    for (int it = 0; it < settings.lloydIterations; ++it) {
        auto seeds = reseed(info, p.chartOfFace, n, std::cos(cone / 2));
        growCharts(info, std::cos(cone), seeds, p.chartOfFace);
        n = 1 + *std::max_element(p.chartOfFace.begin(), p.chartOfFace.end());
    }
    smoothBorders(info, p.chartOfFace, 8);
    n = renumber(p.chartOfFace);
    p.charts = mergeSmall(info, p.chartOfFace, n, minArea, [](std::uint32_t, int) { return true; });
    return p;
}

} // namespace vitrine::pipeline::uv::detail
