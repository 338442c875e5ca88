// Extraction of the quad-dominant graph from the position field (IM15 §6), see extract.h.
//   - Each input edge (i, j) gets the integer lattice offset between the two vertices' lattice
//     points o_i and o_j: both lattices are brought to the point pair closest to the edge's middle
//     (compatPosition), and the offset is what each vertex needed to get there, in i's frame with j's
//     orientation turned to match (IM15 §6: "edges with zero offset are collapsed, edges with unit
//     offset become edges of the output").
//   - Zero-offset edges are collapsed with union-find; unit-offset edges join the clusters.
//   - Vertices of valence < 2 are removed, and interior vertices of valence 2 are dissolved into an
//     edge between their neighbours, until none is left.
//   - Faces are the orbits of the rotation system: around each vertex the neighbours are sorted by
//     angle about its normal, and a face walk turns to the neighbour just clockwise of the one it came
//     from. Every edge is then used once in each direction, so the faces form an oriented manifold.
#include "extract.h"

#include "field_math.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vitrine::pipeline::quad::detail {
namespace {

struct UnionFind {
    std::vector<std::uint32_t> parent;
    explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(std::uint32_t a, std::uint32_t b) {
        a = find(a), b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

// Splits a closed walk at repeated vertices into simple cycles; pieces of fewer than 3 vertices go.
void splitCycle(const std::vector<std::uint32_t>& walk, std::vector<std::vector<std::uint32_t>>& out) {
    std::vector<std::uint32_t> stack;
    for (std::uint32_t v : walk) {
        auto it = std::find(stack.begin(), stack.end(), v);
        if (it == stack.end()) {
            stack.push_back(v);
            continue;
        }
        if (stack.end() - it >= 3) out.emplace_back(it, stack.end());
        stack.erase(it + 1, stack.end());
    }
    if (stack.size() >= 3) out.push_back(std::move(stack));
}

} // namespace

ExtractedGraph extractGraph(const Level& l, double h, const std::vector<std::uint8_t>& boundary) {
    const size_t n = l.size();
    // 1. Lattice offsets per edge (i < j): 0 = collapse, 1 = output edge, 2 = neither.
    std::vector<std::uint8_t> label(l.adj.size(), 2);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t iv = r.begin(); iv < r.end(); ++iv) {
            const std::uint32_t i = std::uint32_t(iv);
            const glm::dvec3 ti = glm::cross(l.n[i], l.q[i]);
            for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) {
                const std::uint32_t j = l.adj[k];
                if (j <= i) continue;
                const glm::dvec3 qj = matchedDirection(l.q[i], l.q[j], l.n[j]);
                const glm::dvec3 tj = glm::cross(l.n[j], qj);
                const auto [c0, c1] = compatPosition(l.p[i], l.n[i], l.q[i], l.o[i], l.p[j], l.n[j], qj, l.o[j], h);
                if (glm::length(c0 - c1) > 0.5 * h) continue; // the two lattices disagree here (a singularity)
                const long dx = std::lround(glm::dot(c0 - l.o[i], l.q[i]) / h) - std::lround(glm::dot(c1 - l.o[j], qj) / h);
                const long dy = std::lround(glm::dot(c0 - l.o[i], ti) / h) - std::lround(glm::dot(c1 - l.o[j], tj) / h);
                const long d = std::abs(dx) + std::abs(dy);
                label[k] = d == 0 ? 0 : d == 1 ? 1 : 2;
            }
        }
    });
    // 2. Clusters: zero-offset edges, closest lattice points first; two clusters merge only while
    //    their mean lattice points stay within h/2, so that a chain of slightly inconsistent
    //    neighbours (near a singularity) cannot fuse two lattice points.
    std::vector<std::pair<float, std::uint32_t>> collapse; // (|o_i - o_j|, adjacency slot)
    std::vector<std::uint32_t> slotFrom(l.adj.size());
    for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) {
            slotFrom[k] = i;
            if (label[k] == 0) collapse.push_back({float(glm::length(l.o[i] - l.o[l.adj[k]])), k});
        }
    tbb::parallel_sort(collapse.begin(), collapse.end());
    UnionFind uf(n);
    std::vector<glm::dvec3> sum(l.o);
    std::vector<double> count(n, 1.0);
    for (const auto& [d, k] : collapse) {
        const std::uint32_t a = uf.find(slotFrom[k]), b = uf.find(l.adj[k]);
        if (a == b) continue;
        if (glm::length(sum[a] / count[a] - sum[b] / count[b]) > 0.5 * h) continue;
        uf.unite(a, b);
        const std::uint32_t r = uf.find(a), o = r == a ? b : a;
        sum[r] += sum[o], count[r] += count[o];
    }
    std::vector<std::uint32_t> cluster(n, kNone);
    ExtractedGraph g;
    std::vector<double> weight;
    for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t r = uf.find(i);
        if (cluster[r] == kNone) {
            cluster[r] = std::uint32_t(g.positions.size());
            g.positions.push_back(glm::dvec3(0.0)), g.normals.push_back(glm::dvec3(0.0)), g.boundary.push_back(0), weight.push_back(0);
        }
        const std::uint32_t c = cluster[i] = cluster[r];
        const double w = std::max(l.area[i], 1e-12);
        g.positions[c] += l.o[i] * w, g.normals[c] += l.n[i] * w, weight[c] += w;
        g.boundary[c] |= boundary[i];
    }
    const size_t m = g.positions.size();
    for (size_t c = 0; c < m; ++c) {
        g.positions[c] /= weight[c];
        const double len = glm::length(g.normals[c]);
        g.normals[c] = len > 0 ? g.normals[c] / len : glm::dvec3(0, 0, 1);
    }
    // 3. Output edges between clusters.
    std::vector<std::uint64_t> keys;
    for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) {
            if (label[k] != 1) continue;
            const std::uint32_t a = cluster[i], b = cluster[l.adj[k]];
            if (a != b) keys.push_back((std::uint64_t(std::min(a, b)) << 32) | std::max(a, b));
        }
    tbb::parallel_sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<std::vector<std::uint32_t>> nb(m);
    for (std::uint64_t k : keys) {
        const std::uint32_t a = std::uint32_t(k >> 32), b = std::uint32_t(k & 0xffffffffu);
        nb[a].push_back(b), nb[b].push_back(a);
    }
    // 4. Remove dangling vertices; dissolve interior valence-2 vertices.
    std::vector<std::uint8_t> removed(m, 0);
    std::vector<std::uint32_t> queue;
    for (std::uint32_t v = 0; v < m; ++v) queue.push_back(v);
    auto erase = [&](std::uint32_t a, std::uint32_t b) { nb[a].erase(std::remove(nb[a].begin(), nb[a].end(), b), nb[a].end()); };
    while (!queue.empty()) {
        const std::uint32_t v = queue.back();
        queue.pop_back();
        if (removed[v]) continue;
        const size_t deg = nb[v].size();
        if (deg >= 3 || (deg == 2 && g.boundary[v])) continue;
        removed[v] = 1, ++g.removedVertices;
        const std::vector<std::uint32_t> around = nb[v];
        for (std::uint32_t u : around) erase(u, v), queue.push_back(u);
        if (deg == 2 && std::find(nb[around[0]].begin(), nb[around[0]].end(), around[1]) == nb[around[0]].end())
            nb[around[0]].push_back(around[1]), nb[around[1]].push_back(around[0]);
        nb[v].clear();
    }
    // 5. Rotation system: neighbours by angle about the vertex normal.
    tbb::parallel_for(size_t(0), m, [&](size_t v) {
        if (nb[v].size() < 2) return;
        const glm::dvec3 nv = g.normals[v];
        const glm::dvec3 u = std::abs(nv.x) < 0.9 ? glm::normalize(glm::cross(nv, glm::dvec3(1, 0, 0)))
                                                  : glm::normalize(glm::cross(nv, glm::dvec3(0, 1, 0)));
        const glm::dvec3 w = glm::cross(nv, u);
        std::vector<std::pair<double, std::uint32_t>> a;
        for (std::uint32_t x : nb[v]) {
            const glm::dvec3 d = g.positions[x] - g.positions[v];
            a.push_back({std::atan2(glm::dot(d, w), glm::dot(d, u)), x});
        }
        std::sort(a.begin(), a.end());
        for (size_t k = 0; k < a.size(); ++k) nb[v][k] = a[k].second;
    });
    // 6. Faces: orbits of "arrive at u from v, leave towards the neighbour clockwise of v".
    std::vector<std::uint32_t> start(m + 1, 0);
    for (size_t v = 0; v < m; ++v) start[v + 1] = start[v] + std::uint32_t(nb[v].size());
    std::vector<std::uint8_t> used(start[m], 0);
    std::vector<std::uint32_t> walk;
    for (std::uint32_t v = 0; v < m; ++v)
        for (std::uint32_t k = 0; k < nb[v].size(); ++k) {
            if (used[start[v] + k]) continue;
            walk.clear();
            std::uint32_t a = v, ka = k;
            bool ok = true;
            while (!used[start[a] + ka]) {
                used[start[a] + ka] = 1;
                walk.push_back(a);
                const std::uint32_t b = nb[a][ka];
                const auto& nbb = nb[b];
                const auto it = std::find(nbb.begin(), nbb.end(), a);
                if (it == nbb.end()) { // cannot happen: edges are symmetric
                    ok = false;
                    break;
                }
                const size_t idx = size_t(it - nbb.begin());
                a = b, ka = std::uint32_t((idx + nbb.size() - 1) % nbb.size());
            }
            if (ok && !walk.empty()) splitCycle(walk, g.faces);
        }
    return g;
}

} // namespace vitrine::pipeline::quad::detail
