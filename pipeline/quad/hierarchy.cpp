// Multi-resolution hierarchy of the quad remesher (hierarchy.h): vertex pairing (IM15 §5) and the
// greedy colouring that lets one colour at a time be smoothed in parallel.
#include "hierarchy.h"

#include "field_math.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::quad::detail {
namespace {

// Greedy colouring: each vertex takes the smallest colour none of its earlier neighbours has.
void colour(Level& l) {
    const size_t n = l.size();
    std::vector<std::uint32_t> c(n, kNone);
    std::vector<std::uint32_t> mark; // mark[k] == i: colour k is used around i
    std::uint32_t colours = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) {
            const std::uint32_t cj = c[l.adj[k]];
            if (cj == kNone) continue;
            if (cj >= mark.size()) mark.resize(cj + 1, kNone);
            mark[cj] = i;
        }
        std::uint32_t k = 0;
        while (k < mark.size() && mark[k] == i) ++k;
        c[i] = k;
        colours = std::max(colours, k + 1);
    }
    l.phases.assign(colours, {});
    for (std::uint32_t i = 0; i < n; ++i) l.phases[c[i]].push_back(i);
}

// One coarsening step: pairs of neighbours are merged, best pairs first, the rest carried over.
// The score is IM15 §5's: normal agreement times the ratio of the larger to the smaller dual area, so
// a vertex carried over unpaired (half the area of its neighbours) pairs first on the next level.
// Preferring balanced pairs instead (the ratio inverted) leaves the carried-over vertices unpaired
// again and again: on the 1.1M-triangle bench bunny the levels then shrank by only 12 % at 37k
// vertices, their mean degree fell from 6 to 3.6 and the hierarchy stopped at 8 levels; with this
// order each level halves, the degree stays near 6 and it reaches 56 vertices in 16 levels.
Level coarsen(Level& f) {
    const size_t n = f.size();
    struct Cand {
        float score;
        std::uint32_t i, j;
    };
    std::vector<Cand> cand;
    cand.reserve(f.adj.size() / 2);
    for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t k = f.adjStart[i]; k < f.adjStart[i + 1]; ++k) {
            const std::uint32_t j = f.adj[k];
            if (j <= i) continue;
            const double a = std::min(f.area[i], f.area[j]), b = std::max(f.area[i], f.area[j]);
            cand.push_back({float(glm::dot(f.n[i], f.n[j]) * (a > 0 ? b / a : 1.0)), i, j});
        }
    tbb::parallel_sort(cand.begin(), cand.end(), [](const Cand& x, const Cand& y) {
        return x.score != y.score ? x.score > y.score : (x.i != y.i ? x.i < y.i : x.j < y.j);
    });
    f.parent.assign(n, kNone);
    Level c;
    c.children.reserve(n / 2 + 1);
    std::vector<std::uint8_t> paired(n, 0);
    for (const Cand& e : cand) {
        if (paired[e.i] || paired[e.j]) continue;
        paired[e.i] = paired[e.j] = 1;
        c.children.push_back({e.i, e.j});
    }
    for (std::uint32_t i = 0; i < n; ++i)
        if (!paired[i]) c.children.push_back({i, kNone});
    // Coarse vertices in the order of their first child, not of the pairing: neighbours on the fine
    // level stay near each other in memory on every level (the sweeps read each vertex's neighbours;
    // in score order they are scattered, and every read misses the cache).
    tbb::parallel_sort(c.children.begin(), c.children.end(),
                       [](const auto& x, const auto& y) { return std::min(x[0], x[1]) < std::min(y[0], y[1]); });
    for (std::uint32_t v = 0; v < c.children.size(); ++v) {
        f.parent[c.children[v][0]] = v;
        if (c.children[v][1] != kNone) f.parent[c.children[v][1]] = v;
    }
    const size_t m = c.children.size();
    c.p.resize(m), c.n.resize(m), c.area.resize(m), c.kind.resize(m), c.cPoint.resize(m), c.cDir.resize(m);
    const bool curvature = !f.kDir.empty();
    if (curvature) c.kDir.resize(m), c.kWeight.resize(m);
    tbb::parallel_for(size_t(0), m, [&](size_t v) {
        const auto [a, b] = c.children[v];
        if (curvature) { // the children's directions, matched as 4-RoSy, weighted and projected
            glm::dvec3 d = f.kDir[a] * f.kWeight[a];
            double w = f.kWeight[a];
            if (b != kNone) {
                const auto [x, y] = compatOrientation(f.kDir[a], f.n[a], f.kDir[b], f.n[b]);
                d = x * f.kWeight[a] + y * f.kWeight[b], w = 0.5 * (f.kWeight[a] + f.kWeight[b]);
            }
            glm::dvec3 n = b == kNone ? f.n[a] : glm::normalize(f.n[a] * f.area[a] + f.n[b] * f.area[b] + glm::dvec3(1e-30));
            d -= n * glm::dot(n, d);
            const double len = glm::length(d);
            c.kDir[v] = len > 1e-12 ? d / len : f.kDir[a];
            c.kWeight[v] = len > 1e-12 ? w : 0.0;
        }
        if (b == kNone) {
            c.p[v] = f.p[a], c.n[v] = f.n[a], c.area[v] = f.area[a];
            c.kind[v] = f.kind[a], c.cPoint[v] = f.cPoint[a], c.cDir[v] = f.cDir[a];
            return;
        }
        const double wa = f.area[a], wb = f.area[b], w = wa + wb;
        c.area[v] = w;
        c.p[v] = w > 0 ? (f.p[a] * wa + f.p[b] * wb) / w : 0.5 * (f.p[a] + f.p[b]);
        glm::dvec3 nn = f.n[a] * wa + f.n[b] * wb;
        if (glm::dot(nn, nn) < 1e-30) nn = f.n[a];
        c.n[v] = glm::normalize(nn);
        // The stronger constraint of the two children (a point beats a line).
        const std::uint32_t s = std::uint8_t(f.kind[b]) > std::uint8_t(f.kind[a]) ? b : a;
        c.kind[v] = f.kind[s], c.cPoint[v] = f.cPoint[s], c.cDir[v] = f.cDir[s];
        if (glm::dot(c.cDir[v], c.cDir[v]) == 0) c.cDir[v] = f.cDir[s == a ? b : a];
    });
    // Coarse edges: the fine edges between different parents, deduplicated.
    std::vector<std::uint64_t> keys;
    keys.reserve(f.adj.size());
    for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t k = f.adjStart[i]; k < f.adjStart[i + 1]; ++k) {
            const std::uint32_t a = f.parent[i], b = f.parent[f.adj[k]];
            if (a != b) keys.push_back((std::uint64_t(a) << 32) | b);
        }
    tbb::parallel_sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    c.adjStart.assign(m + 1, 0);
    for (std::uint64_t k : keys) ++c.adjStart[(k >> 32) + 1];
    for (size_t v = 0; v < m; ++v) c.adjStart[v + 1] += c.adjStart[v];
    c.adj.resize(keys.size());
    for (size_t k = 0; k < keys.size(); ++k) c.adj[k] = std::uint32_t(keys[k] & 0xffffffffu); // sorted by source
    return c;
}

} // namespace

void buildHierarchy(std::vector<Level>& levels, size_t minVertices) {
    levels.resize(1);
    colour(levels[0]);
    while (levels.back().size() > minVertices && levels.size() < 30) {
        Level c = coarsen(levels.back());
        if (c.size() * 10 > levels.back().size() * 9) { // less than 10 % fewer: stop (e.g. isolated vertices)
            levels.back().parent.clear();
            break;
        }
        colour(c);
        levels.push_back(std::move(c));
    }
}

} // namespace vitrine::pipeline::quad::detail
